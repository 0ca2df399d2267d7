<!-- A 3-lane motorway with an on-ramp (a 4-lane merge section) and an exit (a 4-lane diverge section): a break-it review of users' own scenarios. -->
<nodes>
  <node id="A" x="0" y="0"/>
  <node id="B" x="1500" y="0"/>
  <node id="C" x="1800" y="0"/>
  <node id="D" x="2600" y="0"/>
  <node id="E" x="2800" y="0"/>
  <node id="F" x="4000" y="0"/>
  <node id="R0" x="1000" y="-150"/>
  <node id="X1" x="3100" y="-150"/>
</nodes>
