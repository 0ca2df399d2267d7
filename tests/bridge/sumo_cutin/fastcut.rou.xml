<?xml version="1.0" encoding="UTF-8"?>
<!-- A close cut-in by a faster vehicle (tests/bridge/road_test.cpp RoadCutIn): the AV ("av", vType
     auto) drives at 20 m/s in lane 0 with "behind" 30 m back; "cutter" departs in lane 1 just behind
     the AV at 30 m/s, passes it and, its lane ending with edge a, changes into lane 0 a few metres
     ahead of the AV while still 10 m/s faster. -->
<routes>
    <vType id="auto" carFollowModel="IDM" accel="1.0" decel="1.5" tau="1.0" minGap="2" length="5" maxSpeed="20" speedDev="0"/>
    <vType id="fast" carFollowModel="IDM" accel="2.0" decel="3.0" tau="1.0" minGap="2" length="5" maxSpeed="30" speedDev="0"/>
    <vType id="human" carFollowModel="IDM" accel="1.0" decel="1.5" tau="1.0" minGap="2" length="5" maxSpeed="20" speedDev="0"/>
    <route id="ab" edges="a b"/>
    <vehicle id="av" type="auto" route="ab" depart="0" departLane="0" departPos="100" departSpeed="20"/>
    <vehicle id="behind" type="human" route="ab" depart="0" departLane="0" departPos="65" departSpeed="20"/>
    <vehicle id="cutter" type="fast" route="ab" depart="0" departLane="1" departPos="85" departSpeed="30"/>
</routes>
