<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp RoadJunction): a priority junction "c"
     where the main road w -> e (priority 2) crosses the minor road s -> n (priority 1), whose
     vehicles must yield. -->
<nodes>
    <node id="w" x="-400" y="0"/>
    <node id="e" x="400" y="0"/>
    <node id="s" x="0" y="-400"/>
    <node id="n" x="0" y="400"/>
    <node id="c" x="0" y="0" type="priority"/>
</nodes>
