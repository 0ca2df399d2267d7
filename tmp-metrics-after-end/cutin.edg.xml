<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="a" from="n0" to="n1" numLanes="2" speed="30"/>
    <edge id="b" from="n1" to="n2" numLanes="1" speed="30"/>
</edges>
