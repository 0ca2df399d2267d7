<?xml version="1.0" encoding="UTF-8"?>
<!-- Cars with a speed spread and slow 15 m trucks on the main road, cars from the ramp. -->
<routes>
    <vType id="car" speedFactor="normc(1,0.1,0.2,2)" carFollowModel="IDM" accel="1.5" decel="3"/>
    <vType id="truck" vClass="truck" length="15" maxSpeed="25" accel="0.8"/>
    <route id="main" edges="m1 m2 m3"/>
    <route id="onr" edges="ramp m2 m3"/>
    <flow id="mc" type="car" route="main" begin="0" end="600" vehsPerHour="3300" departLane="best" departSpeed="max"/>
    <flow id="mt" type="truck" route="main" begin="0" end="600" vehsPerHour="300" departLane="0" departSpeed="desired"/>
    <flow id="rc" type="car" route="onr" begin="0" end="600" vehsPerHour="600" departLane="best" departSpeed="max"/>
</routes>
