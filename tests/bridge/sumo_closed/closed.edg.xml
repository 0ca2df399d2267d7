<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="AB" from="A" to="B" numLanes="2" speed="22.22"/>
    <edge id="BC" from="B" to="C" numLanes="2" speed="13.89">
        <lane index="0" allow="bus"/>
    </edge>
    <edge id="CD" from="C" to="D" numLanes="2" speed="22.22"/>
</edges>
