<?xml version="1.0" encoding="UTF-8"?>
<!-- A single-lane main road (1500 cars/h, vType "main": the AVs with the run option av-type main) meets an
     on-ramp (300 cars/h, vType "ramp", always human) on a 250 m two-lane section whose lane 0 ends:
     every ramp car must change into lane 1 in front of a main-road car. -->
<routes>
    <vType id="main" carFollowModel="IDM" accel="1.5" decel="3" tau="1.2" minGap="2" length="4.5" speedDev="0.05"/>
    <vType id="ramp" carFollowModel="IDM" accel="1.5" decel="3" tau="1.2" minGap="2" length="4.5" speedDev="0.05"/>
    <flow id="m" type="main" begin="0" end="300" vehsPerHour="1500" from="main" to="out" departSpeed="max"/>
    <flow id="r" type="ramp" begin="0" end="300" vehsPerHour="300" from="ramp" to="out" departSpeed="max"/>
</routes>
