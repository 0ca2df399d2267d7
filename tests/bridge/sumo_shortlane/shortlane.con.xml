<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="in" to="short" fromLane="0" toLane="0"/>
    <connection from="short" to="right" fromLane="0" toLane="0"/>
    <connection from="short" to="on" fromLane="1" toLane="0"/>
</connections>
