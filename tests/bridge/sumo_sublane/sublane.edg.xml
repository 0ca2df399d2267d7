<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="m1" from="A" to="B" numLanes="3" speed="30"/>
    <edge id="ramp" from="R" to="B" numLanes="1" speed="20"/>
    <edge id="m2" from="B" to="C" numLanes="3" speed="30"/>
    <edge id="m3" from="C" to="D" numLanes="2" speed="30"/>
</edges>
