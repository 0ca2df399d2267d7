<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written test network (tests/bridge/road_test.cpp RoadZipper): a two-lane road that
     narrows to one lane at a zipper node "Z" (x = 800 m), where the two lanes take turns. -->
<nodes>
    <node id="A" x="0" y="0" type="priority"/>
    <node id="Z" x="800" y="0" type="zipper"/>
    <node id="B" x="1800" y="0" type="priority"/>
</nodes>
