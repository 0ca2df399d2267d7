<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp RoadLaneChange): a two-lane road
     A - B - C - D whose lane 0 is closed to cars between B and C (x = 800-1100 m). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="800" y="0"/>
    <node id="C" x="1100" y="0"/>
    <node id="D" x="2000" y="0"/>
</nodes>
