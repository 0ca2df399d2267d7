<?xml version="1.0" encoding="UTF-8"?>
<!-- 500 veh/h each way on the main road, 300 and 200 veh/h from the minor road (vType "minor":
     straight on from the south, a left turn onto the main road from the north), SUMO's Krauss
     drivers with their default imperfection and a speed spread, so that gaps come at random. -->
<routes>
    <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" minGap="2.5" maxSpeed="50" speedDev="0.1"/>
    <vType id="minor" accel="2.6" decel="4.5" sigma="0.5" length="5" minGap="2.5" maxSpeed="50" speedDev="0.1"/>
    <flow id="we" type="car" begin="0" end="600" vehsPerHour="500" from="WC" to="CE" departSpeed="max"/>
    <flow id="ew" type="car" begin="0" end="600" vehsPerHour="500" from="EC" to="CW" departSpeed="max"/>
    <flow id="sn" type="minor" begin="0" end="600" vehsPerHour="300" from="SC" to="CN" departSpeed="max"/>
    <flow id="ns" type="minor" begin="0" end="600" vehsPerHour="200" from="NC" to="CW" departSpeed="max"/>
</routes>
