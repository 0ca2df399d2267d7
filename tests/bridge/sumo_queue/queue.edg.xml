<edges>
  <edge id="e1" from="A" to="B" numLanes="1" speed="15"/>
  <edge id="e2" from="B" to="C" numLanes="1" speed="15"/>
</edges>
