<routes>
  <vType id="car" accel="2.6" decel="4.5" sigma="0.5" length="5" speedDev="0.1"/>
  <vType id="slow" accel="1.0" decel="4" sigma="0.3" length="12" maxSpeed="14" vClass="truck"/>
  <route id="e" edges="ab"/>
  <route id="w" edges="ba"/>
  <flow id="ce" type="car" route="e" begin="0" end="300" vehsPerHour="400" departSpeed="desired"/>
  <flow id="se" type="slow" route="e" begin="0" end="300" vehsPerHour="80" departSpeed="desired"/>
  <flow id="cw" type="car" route="w" begin="0" end="300" vehsPerHour="300" departSpeed="desired"/>
  <flow id="sw" type="slow" route="w" begin="0" end="300" vehsPerHour="60" departSpeed="desired"/>
</routes>
