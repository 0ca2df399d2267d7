<?xml version="1.0" encoding="UTF-8"?>
<!-- 1700 cars/h for 240 s on either lane (departLane "best"), SUMO's Krauss drivers with their
     default imperfection and a speed spread. -->
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" minGap="2.5" maxSpeed="36" speedDev="0.1"/>
    <flow id="f" type="car" begin="0" end="240" vehsPerHour="1700" departLane="best" departSpeed="max" departPos="base">
        <route edges="up down"/>
    </flow>
</routes>
