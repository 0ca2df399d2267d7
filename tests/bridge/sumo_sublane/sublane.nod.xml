<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp, RoadSublane; from a break-it review):
     a three-lane freeway m1 -> m2 with an on-ramp into m2's right lane, m2 narrowing to the two
     lanes of m3, run with SUMO's sublane model (sublane.sumocfg: lateral-resolution 0.8). -->
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="B" x="1500" y="0"/>
    <node id="C" x="1800" y="0"/>
    <node id="D" x="3500" y="0"/>
    <node id="R" x="1000" y="-150"/>
</nodes>
