<?xml version="1.0" encoding="UTF-8"?>
<!-- Scheduled stops (tests/bridge/road_test.cpp RoadStops.AvsDriveUpToTheirScheduledStops): "bus"
     stops 10 s at the bus stop "bs" (lane b_0, 250-270 m), "car" 5 s at a lane position (b_0,
     endPos 400 m); "behind" follows them. -->
<routes>
    <vType id="auto" carFollowModel="IDM" accel="1.0" decel="1.5" tau="1.0" minGap="2" length="5" maxSpeed="20" speedDev="0"/>
    <vType id="human" carFollowModel="IDM" accel="1.0" decel="1.5" tau="1.0" minGap="2" length="5" maxSpeed="20" speedDev="0"/>
    <route id="ab" edges="a b"/>
    <vehicle id="bus" type="auto" route="ab" depart="0" departLane="0" departPos="100" departSpeed="20">
        <stop busStop="bs" duration="10"/>
    </vehicle>
    <vehicle id="car" type="auto" route="ab" depart="0" departLane="1" departPos="150" departSpeed="20">
        <stop lane="b_0" endPos="400" duration="5"/>
    </vehicle>
    <vehicle id="behind" type="human" route="ab" depart="0" departLane="0" departPos="50" departSpeed="20"/>
</routes>
