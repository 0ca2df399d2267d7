<?xml version="1.0" encoding="UTF-8"?>
<!-- A two-lane road whose middle edge gets a variable speed sign. Test RoadSpeedSign
     (tests/bridge/road_test.cpp). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="1000" y="0"/>
    <node id="C" x="2000" y="0"/>
    <node id="D" x="3000" y="0"/>
</nodes>
