<?xml version="1.0" encoding="UTF-8"?>
<!-- Both lanes merge into the one lane: two zipper links. -->
<connections>
    <connection from="up" to="down" fromLane="0" toLane="0"/>
    <connection from="up" to="down" fromLane="1" toLane="0"/>
</connections>
