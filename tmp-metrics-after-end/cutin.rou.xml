<?xml version="1.0" encoding="UTF-8"?>
<!-- "lead0" drives 45 m ahead of the AV ("av", vType auto) in lane 0, both at their top speed 12 m/s; "cutter" departs in lane 1 between
     them and has to change into lane 0 (its route continues on the one-lane edge b), cutting in
     ahead of the AV. "late" departs later and everyone arrives at the end of b. -->
<routes>
    <vType id="slow" carFollowModel="IDM" accel="1.0" decel="1.5" tau="1.0" minGap="2" length="5" maxSpeed="12" speedDev="0"/>
    <vType id="human" carFollowModel="IDM" accel="1.5" decel="2.0" tau="1.0" minGap="2" length="5" maxSpeed="16" speedDev="0"/>
    <vType id="merger" carFollowModel="IDM" accel="1.5" decel="2.0" tau="1.0" minGap="2" length="5" maxSpeed="12" speedDev="0"/>
    <vType id="auto" carFollowModel="IDM" accel="1.5" decel="2.0" tau="1.0" minGap="2" length="5" maxSpeed="12" speedDev="0"/>
    <route id="ab" edges="a b"/>
    <vehicle id="lead0" type="slow" route="ab" depart="0" departLane="0" departPos="90" departSpeed="12"/>
    <vehicle id="av" type="auto" route="ab" depart="0" departLane="0" departPos="40" departSpeed="12"/>
    <vehicle id="cutter" type="merger" route="ab" depart="2" departLane="1" departPos="88" departSpeed="12"/>
    <vehicle id="late" type="human" route="ab" depart="20" departLane="0" departPos="0" departSpeed="10"/>
</routes>
