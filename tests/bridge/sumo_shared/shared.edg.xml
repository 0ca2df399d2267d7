<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="a" from="A" to="B" numLanes="1" speed="13.89" allow="all"/>
    <edge id="b" from="B" to="C" numLanes="1" speed="13.89" allow="all"/>
</edges>
