<?xml version="1.0" encoding="UTF-8"?>
<!-- A 2-lane road w -> j (400 m, 15 m/s) with a traffic light at j, then 1 lane j -> e (400 m,
     8 m/s): lane 1 of the first edge ends at j, and the limit drops there. -->
<nodes>
    <node id="w" x="0" y="0"/>
    <node id="j" x="400" y="0" type="traffic_light"/>
    <node id="e" x="800" y="0"/>
</nodes>
