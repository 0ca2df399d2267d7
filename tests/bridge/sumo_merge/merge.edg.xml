<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="main" from="A" to="B" numLanes="1" speed="25"/>
    <edge id="ramp" from="R" to="B" numLanes="1" speed="25"/>
    <edge id="acc" from="B" to="C" numLanes="2" speed="25"/>
    <edge id="out" from="C" to="D" numLanes="1" speed="25"/>
</edges>
