<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="e0" from="A" to="B" numLanes="2" speed="25"/>
    <edge id="e1" from="B" to="C" numLanes="2" speed="25"/>
    <edge id="e2" from="C" to="D" numLanes="2" speed="25"/>
</edges>
