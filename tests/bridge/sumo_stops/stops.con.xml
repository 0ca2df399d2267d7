<?xml version="1.0" encoding="UTF-8"?>
<!-- Only lane 0 of a goes on to b: a vehicle in lane 1 has to change lanes before j. -->
<connections>
    <connection from="a" to="b" fromLane="0" toLane="0"/>
</connections>
