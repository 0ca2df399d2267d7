<?xml version="1.0" encoding="UTF-8"?>
<!-- Main-road traffic at 1000 veh/h and minor-road vehicles (vType "minor") at 300 veh/h, which
     must find gaps in it to cross. -->
<routes>
    <vType id="car" carFollowModel="IDM" accel="1.5" decel="3" tau="1" minGap="2" length="5" speedDev="0"/>
    <vType id="minor" carFollowModel="IDM" accel="1.5" decel="3" tau="1" minGap="2" length="5" speedDev="0"/>
    <flow id="main" type="car" from="wc" to="ce" begin="0" end="240" vehsPerHour="1000" departSpeed="max"/>
    <flow id="side" type="minor" from="sc" to="cn" begin="0" end="240" vehsPerHour="300" departSpeed="max"/>
</routes>
