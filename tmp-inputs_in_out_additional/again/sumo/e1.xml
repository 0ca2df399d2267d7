<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-25 10:52:23 by Eclipse SUMO libsumo Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/tmp-inputs_in_out_additional/again/network/highway.net.xml"/>
        <route-files value="/work/main/tmp-inputs_in_out_additional/again/network/highway.rou.xml"/>
        <additional-files value="/tmp/l2d-run-30337-W4eWWa/additional-2-add.xml"/>
    </input>

    <output>
        <output-prefix value=""/>
        <save-state.prefix value="/work/main/tmp-inputs_in_out_additional/.again.staging-7X1Iw3/sumo/state"/>
    </output>

    <time>
        <begin value="0"/>
        <end value="1"/>
        <step-length value="0.2"/>
    </time>

    <processing>
        <collision.action value="warn"/>
        <collision.mingap-factor value="0"/>
    </processing>

    <report>
        <error-log value="/work/main/tmp-inputs_in_out_additional/.again.staging-7X1Iw3/sumo/warnings.log"/>
        <duration-log.disable value="true"/>
        <no-step-log value="true"/>
    </report>

    <ssm_device>
        <device.ssm.file value="/work/main/tmp-inputs_in_out_additional/.again.staging-7X1Iw3/sumo/ssm.xml"/>
    </ssm_device>

    <random_number>
        <random value="false"/>
        <seed value="0"/>
    </random_number>

</configuration>
-->

<detector xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/det_e1_file.xsd">
    <interval begin="0.00" end="1.20" id="d1" nVehContrib="1" flow="3000.00" occupancy="12.03" speed="34.62" harmonicMeanSpeed="34.62" length="5.00" nVehEntered="1"/>
</detector>
