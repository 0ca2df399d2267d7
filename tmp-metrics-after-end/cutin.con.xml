<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="a" to="b" fromLane="0" toLane="0"/>
</connections>
