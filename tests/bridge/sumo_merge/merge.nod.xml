<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="A" x="0" y="0"/>
    <node id="R" x="400" y="-60"/>
    <node id="B" x="800" y="0"/>
    <node id="C" x="1050" y="0"/>
    <node id="D" x="1650" y="0"/>
</nodes>
