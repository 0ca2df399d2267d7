<connections>
  <connection from="ramp" to="merge" fromLane="0" toLane="0"/>
  <connection from="main1" to="merge" fromLane="0" toLane="1"/>
  <connection from="main1" to="merge" fromLane="1" toLane="2"/>
  <connection from="main1" to="merge" fromLane="2" toLane="3"/>
  <connection from="merge" to="main2" fromLane="1" toLane="0"/>
  <connection from="merge" to="main2" fromLane="2" toLane="1"/>
  <connection from="merge" to="main2" fromLane="3" toLane="2"/>
  <connection from="main2" to="diverge" fromLane="0" toLane="0"/>
  <connection from="main2" to="diverge" fromLane="0" toLane="1"/>
  <connection from="main2" to="diverge" fromLane="1" toLane="2"/>
  <connection from="main2" to="diverge" fromLane="2" toLane="3"/>
  <connection from="diverge" to="exit" fromLane="0" toLane="0"/>
  <connection from="diverge" to="main3" fromLane="1" toLane="0"/>
  <connection from="diverge" to="main3" fromLane="2" toLane="1"/>
  <connection from="diverge" to="main3" fromLane="3" toLane="2"/>
</connections>
