<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="wc" to="ce" fromLane="0" toLane="0"/>
    <connection from="sc" to="cn" fromLane="0" toLane="0"/>
</connections>
