<!-- A road that turns at B: a queue standing at B has its first car's front on B's internal lane. -->
<nodes>
  <node id="A" x="0" y="0"/>
  <node id="B" x="500" y="0"/>
  <node id="C" x="500" y="500"/>
</nodes>
