<?xml version="1.0" encoding="UTF-8"?>
<!-- A two-way road, one lane each way, whose lanes are each other's opposite lanes: SUMO's drivers
     overtake slow trucks through the oncoming lane. Test RoadOpposite (tests/bridge/road_test.cpp). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="2500" y="0"/>
</nodes>
