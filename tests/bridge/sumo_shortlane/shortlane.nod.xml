<?xml version="1.0" encoding="UTF-8"?>
<!-- A one-lane road widens to two lanes on an 8 m edge whose right lane only turns right: through
     traffic must change lanes within those 8 m (as on SUMO's game network A10KW). Test RoadShortLane
     (tests/bridge/road_test.cpp). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="300" y="0"/>
    <node id="C" x="308" y="0"/>
    <node id="D" x="608" y="0"/>
    <node id="E" x="308" y="-300"/>
</nodes>
