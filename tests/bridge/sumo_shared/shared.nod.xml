<?xml version="1.0" encoding="UTF-8"?>
<!-- A road of one lane open to every class and no sidewalk: persons walk on the lane the cars
     drive on. Test RoadShared (tests/bridge/road_test.cpp). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="750" y="0"/>
    <node id="C" x="1500" y="0"/>
</nodes>
