<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp RoadJunction): a priority cross "C",
     the two-way main road W - E (priority 10, 16.67 m/s) over the two-way minor road S - N
     (priority 1, 13.89 m/s), 500 m arms, one lane each way. -->
<nodes>
    <node id="W" x="-500" y="0"/>
    <node id="E" x="500" y="0"/>
    <node id="S" x="0" y="-500"/>
    <node id="N" x="0" y="500"/>
    <node id="C" x="0" y="0" type="priority"/>
</nodes>
