<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5"/>
    <route id="through" edges="in short on"/>
    <route id="turn" edges="in short right"/>
    <flow id="t" type="car" route="through" begin="0" end="200" vehsPerHour="600" departSpeed="max"/>
    <flow id="r" type="car" route="turn" begin="0" end="200" vehsPerHour="150" departSpeed="max"/>
</routes>
