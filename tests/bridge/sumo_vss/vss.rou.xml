<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" speedDev="0.1"/>
    <vType id="truck" vClass="truck" accel="1.0" decel="4" sigma="0.5" length="12" maxSpeed="25"/>
    <route id="r" edges="e0 e1 e2"/>
    <flow id="c" type="car" route="r" begin="0" end="160" vehsPerHour="2200" departLane="best" departSpeed="desired"/>
    <flow id="t" type="truck" route="r" begin="0" end="160" vehsPerHour="300" departLane="best" departSpeed="desired"/>
</routes>
