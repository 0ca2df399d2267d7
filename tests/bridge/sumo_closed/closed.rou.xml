<?xml version="1.0" encoding="UTF-8"?>
<!-- 2400 cars/h on either lane, which must all leave lane 0 before B, and a bus a minute on lane 0;
     SUMO's Krauss drivers with their default imperfection and a speed spread. -->
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="4.5" minGap="2.5" maxSpeed="40" speedDev="0.1"/>
    <vType id="bus" vClass="bus" accel="1.2" decel="4.0" sigma="0.5" length="12" minGap="3" maxSpeed="20"/>
    <flow id="c" type="car" begin="0" end="400" vehsPerHour="2400" from="AB" to="CD" departLane="random" departSpeed="max"/>
    <flow id="b" type="bus" begin="0" end="400" vehsPerHour="60" from="AB" to="CD" departLane="0" departSpeed="max"/>
</routes>
