<edges>
  <edge id="main1" from="A" to="B" numLanes="3" speed="33.33"/>
  <edge id="merge" from="B" to="C" numLanes="4" speed="33.33"/>
  <edge id="main2" from="C" to="D" numLanes="3" speed="33.33"/>
  <edge id="diverge" from="D" to="E" numLanes="4" speed="33.33"/>
  <edge id="main3" from="E" to="F" numLanes="3" speed="33.33"/>
  <edge id="ramp" from="R0" to="B" numLanes="1" speed="22.22"/>
  <edge id="exit" from="E" to="X1" numLanes="1" speed="22.22"/>
</edges>
