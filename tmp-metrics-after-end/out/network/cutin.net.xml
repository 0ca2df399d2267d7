<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-25 10:43:19 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/tmp-metrics-after-end/cutin.nod.xml"/>
        <edge-files value="/work/main/tmp-metrics-after-end/cutin.edg.xml"/>
        <connection-files value="/work/main/tmp-metrics-after-end/cutin.con.xml"/>
    </input>

    <output>
        <output-file value="/work/main/tmp-metrics-after-end/cutin.net.xml"/>
    </output>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,1000.00,0.00" origBoundary="0.00,0.00,1000.00,0.00" projParameter="!"/>

    <edge id=":n1_0" function="internal">
        <lane id=":n1_0_0" index="0" speed="30.00" length="8.81" shape="396.00,-4.80 398.46,-4.30 400.00,-3.20 401.54,-2.10 404.00,-1.60"/>
    </edge>

    <edge id="a" from="n0" to="n1" priority="-1">
        <lane id="a_0" index="0" speed="30.00" length="396.00" shape="0.00,-4.80 396.00,-4.80"/>
        <lane id="a_1" index="1" speed="30.00" length="396.00" shape="0.00,-1.60 396.00,-1.60"/>
    </edge>
    <edge id="b" from="n1" to="n2" priority="-1">
        <lane id="b_0" index="0" speed="30.00" length="596.00" shape="404.00,-1.60 1000.00,-1.60"/>
    </edge>

    <junction id="n0" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-6.40"/>
    <junction id="n1" type="priority" x="400.00" y="0.00" incLanes="a_0 a_1" intLanes=":n1_0_0" shape="404.00,0.00 404.00,-3.20 400.97,-4.03 399.03,-5.57 397.79,-6.16 396.00,-6.40 396.00,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="n2" type="dead_end" x="1000.00" y="0.00" incLanes="b_0" intLanes="" shape="1000.00,-3.20 1000.00,0.00"/>

    <connection from="a" to="b" fromLane="0" toLane="0" via=":n1_0_0" dir="s" state="M"/>

    <connection from=":n1_0" to="b" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
