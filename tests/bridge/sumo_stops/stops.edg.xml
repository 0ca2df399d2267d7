<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="a" from="w" to="j" numLanes="2" speed="15"/>
    <edge id="b" from="j" to="e" numLanes="1" speed="8"/>
</edges>
