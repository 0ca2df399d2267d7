<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="ramp" to="acc" fromLane="0" toLane="0"/>
    <connection from="main" to="acc" fromLane="0" toLane="1"/>
    <connection from="acc" to="out" fromLane="1" toLane="0"/>
</connections>
