<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="ab" from="A" to="B" numLanes="1" speed="25">
        <neigh lane="ba_0"/>
    </edge>
    <edge id="ba" from="B" to="A" numLanes="1" speed="25">
        <neigh lane="ab_0"/>
    </edge>
</edges>
