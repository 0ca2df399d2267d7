<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5"/>
    <route id="r" edges="a b"/>
    <flow id="c" type="car" route="r" begin="0" end="300" vehsPerHour="300" departSpeed="desired"/>
    <personFlow id="p" begin="0" end="300" period="20" departPos="50">
        <walk edges="a b" arrivalPos="400"/>
    </personFlow>
</routes>
