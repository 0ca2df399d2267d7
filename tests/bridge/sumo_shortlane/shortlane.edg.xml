<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="in" from="A" to="B" numLanes="1" speed="13.89"/>
    <edge id="short" from="B" to="C" numLanes="2" speed="13.89"/>
    <edge id="on" from="C" to="D" numLanes="1" speed="13.89"/>
    <edge id="right" from="C" to="E" numLanes="1" speed="13.89"/>
</edges>
