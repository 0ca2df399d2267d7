<!-- Cars, trucks (right-aligned), exit and ramp traffic, given by vehsPerHour, probability and period. -->
<routes>
  <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="4.5" minGap="2.5" tau="1.0" speedDev="0.1" lcStrategic="1" lcSpeedGain="1"/>
  <vType id="truck" vClass="truck" accel="1.2" decel="4.0" sigma="0.5" length="12" minGap="3" tau="1.5" maxSpeed="25" speedDev="0.05" latAlignment="right"/>
  <route id="through" edges="main1 merge main2 diverge main3"/>
  <route id="toexit" edges="main1 merge main2 diverge exit"/>
  <route id="rampthrough" edges="ramp merge main2 diverge main3"/>
  <route id="rampexit" edges="ramp merge main2 diverge exit"/>
  <flow id="fc" type="car" route="through" begin="0" end="900" vehsPerHour="3000" departLane="best" departSpeed="max"/>
  <flow id="ft" type="truck" route="through" begin="0" end="900" vehsPerHour="400" departLane="random" departSpeed="max"/>
  <flow id="fx" type="car" route="toexit" begin="0" end="900" probability="0.12" departLane="random" departSpeed="max"/>
  <flow id="fr" type="car" route="rampthrough" begin="0" end="900" period="6" departSpeed="max"/>
  <flow id="frx" type="car" route="rampexit" begin="0" end="900" vehsPerHour="150" departSpeed="max"/>
</routes>
