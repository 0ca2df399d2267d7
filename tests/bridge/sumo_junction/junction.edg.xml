<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="wc" from="w" to="c" priority="2" numLanes="1" speed="16.67"/>
    <edge id="ce" from="c" to="e" priority="2" numLanes="1" speed="16.67"/>
    <edge id="sc" from="s" to="c" priority="1" numLanes="1" speed="13.89"/>
    <edge id="cn" from="c" to="n" priority="1" numLanes="1" speed="13.89"/>
</edges>
