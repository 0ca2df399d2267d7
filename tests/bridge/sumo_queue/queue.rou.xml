<!-- "block" stops at the start of e2; "lead" queues behind it with its front on the internal lane
     of B; "third" (the AV in the test) queues behind "lead" on e1. -->
<routes>
  <vType id="car" accel="2.6" decel="4.5" sigma="0" length="4.5" minGap="2.5" tau="1.0"/>
  <route id="r" edges="e1 e2"/>
  <vehicle id="block" type="car" route="r" depart="0" departSpeed="max">
    <stop lane="e2_0" endPos="4.6" duration="200"/>
  </vehicle>
  <vehicle id="lead" type="car" route="r" depart="4" departSpeed="max"/>
  <vehicle id="third" type="car" route="r" depart="8" departSpeed="max"/>
</routes>
