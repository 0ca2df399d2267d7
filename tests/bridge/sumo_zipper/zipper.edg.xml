<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="up" from="A" to="Z" numLanes="2" speed="27.78"/>
    <edge id="down" from="Z" to="B" numLanes="1" speed="27.78"/>
</edges>
