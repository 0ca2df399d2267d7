<?xml version="1.0" encoding="UTF-8"?>
<!-- "red" (lane 0) meets the red light at j; "end" (lane 1, the run turns its lane changing off)
     meets the end of its lane at j; "fast" (lane 0, after the light has turned green) meets the
     drop of the limit from 15 to 8 m/s at j. Each departs at 15 m/s, 250 m before j. -->
<routes>
    <vType id="auto" carFollowModel="IDM" accel="1.5" decel="2.0" tau="1.0" minGap="2" length="5" maxSpeed="20" speedDev="0"/>
    <route id="ab" edges="a b"/>
    <vehicle id="red" type="auto" route="ab" depart="0" departLane="0" departPos="150" departSpeed="15"/>
    <vehicle id="end" type="auto" route="ab" depart="70" departLane="1" departPos="150" departSpeed="15"/>
    <vehicle id="fast" type="auto" route="ab" depart="100" departLane="0" departPos="150" departSpeed="15"/>
</routes>
