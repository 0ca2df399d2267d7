<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp): a two-lane edge "a" (400 m) that
     narrows to the one-lane edge "b" (600 m); only lane 0 of a continues, so a vehicle in lane 1
     must change into lane 0 before the end of a. -->
<nodes>
    <node id="n0" x="0" y="0"/>
    <node id="n1" x="400" y="0" type="priority"/>
    <node id="n2" x="1000" y="0"/>
</nodes>
