<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2022-07-05 19:54:02 by Eclipse SUMO netconvert Version v1_13_0+1391-e3705e540b5
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="highway.net.xml"/>
    </input>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
        <lefthand value="false"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.corner-detail value="0"/>
        <junctions.limit-turn-speed value="-1"/>
        <rectangular-lane-cut value="false"/>
    </junctions>

    <pedestrian>
        <walkingareas value="false"/>
    </pedestrian>

</configuration>
-->

<net version="1.9" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-498221.06,-5876450.52" convBoundary="272.55,0.00,2986.43,1606.94" origBoundary="8.973461,53.037575,9.019344,53.059235" projParameter="+proj=utm +zone=32 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <edge id=":1285390101_0" function="internal">
        <lane id=":1285390101_0_0" index="0" speed="33.33" length="8.97" shape="602.24,506.30 604.55,504.97 606.17,504.10 607.66,503.06 609.56,501.23"/>
    </edge>
    <edge id=":1285390101_1" function="internal">
        <lane id=":1285390101_1_0" index="0" speed="27.77" length="9.33" shape="604.51,509.06 606.55,507.22 608.19,506.23 609.84,505.25 611.89,503.42"/>
    </edge>
    <edge id=":1658939360_0" function="internal">
        <lane id=":1658939360_0_0" index="0" speed="44.44" length="0.33" shape="2123.42,1334.52 2123.61,1334.63"/>
        <lane id=":1658939360_0_1" index="1" speed="44.44" length="0.33" shape="2121.73,1337.23 2122.01,1337.40"/>
        <lane id=":1658939360_0_2" index="2" speed="44.44" length="0.33" shape="2120.04,1339.95 2120.41,1340.17"/>
    </edge>
    <edge id=":1658939377_0" function="internal">
        <lane id=":1658939377_0_0" index="0" speed="44.44" length="0.33" shape="2134.43,1340.89 2134.63,1341.00"/>
        <lane id=":1658939377_0_1" index="1" speed="44.44" length="0.33" shape="2132.83,1343.66 2133.11,1343.82"/>
        <lane id=":1658939377_0_2" index="2" speed="44.44" length="0.33" shape="2131.23,1346.43 2131.60,1346.64"/>
    </edge>
    <edge id=":1658965289_0" function="internal">
        <lane id=":1658965289_0_0" index="0" speed="33.33" length="6.74" shape="771.15,395.15 769.53,396.29 768.22,396.78 766.93,397.31 765.39,398.52"/>
    </edge>
    <edge id=":1658965289_1" function="internal">
        <lane id=":1658965289_1_0" index="0" speed="33.33" length="7.53" shape="769.44,392.30 767.70,393.65 766.26,394.27 764.84,394.90 763.11,396.27"/>
    </edge>
    <edge id=":1658965296_0" function="internal">
        <lane id=":1658965296_0_0" index="0" speed="33.33" length="0.27" shape="719.00,428.43 718.84,428.59"/>
        <lane id=":1658965296_0_1" index="1" speed="33.33" length="0.27" shape="716.71,426.19 716.50,426.41"/>
    </edge>
    <edge id=":1658965297_0" function="internal">
        <lane id=":1658965297_0_0" index="0" speed="33.33" length="0.30" shape="729.13,435.12 728.93,435.32"/>
        <lane id=":1658965297_0_1" index="1" speed="33.33" length="0.30" shape="726.86,432.87 726.64,433.09"/>
    </edge>
    <edge id=":1658965305_0" function="internal">
        <lane id=":1658965305_0_0" index="0" speed="33.33" length="5.80" shape="778.64,476.39 780.12,477.18 781.26,477.45 782.48,477.41 784.20,477.30"/>
    </edge>
    <edge id=":1658965305_1" function="internal">
        <lane id=":1658965305_1_0" index="0" speed="33.33" length="6.63" shape="776.94,479.10 778.69,479.91 780.06,480.11 781.43,480.31 783.19,481.11"/>
    </edge>
    <edge id=":1658965310_0" function="internal">
        <lane id=":1658965310_0_0" index="0" speed="33.33" length="8.21" shape="656.89,511.56 655.09,513.16 653.61,513.97 652.11,514.77 650.28,516.35"/>
    </edge>
    <edge id=":1658965317_0" function="internal">
        <lane id=":1658965317_0_0" index="0" speed="33.33" length="10.28" shape="1091.04,669.23 1099.11,675.60"/>
    </edge>
    <edge id=":1658965317_1" function="internal">
        <lane id=":1658965317_1_0" index="0" speed="33.33" length="10.36" shape="1089.08,671.98 1091.55,673.67 1093.18,675.02 1094.82,676.42 1097.31,678.25"/>
    </edge>
    <edge id=":1658965318_0" function="internal">
        <lane id=":1658965318_0_0" index="0" speed="38.88" length="42.90" shape="1217.58,755.89 1223.82,760.67 1230.60,766.78 1238.96,773.88 1249.96,781.66"/>
        <lane id=":1658965318_0_1" index="1" speed="38.88" length="42.90" shape="1214.22,757.51 1248.25,784.37"/>
        <lane id=":1658965318_0_2" index="2" speed="38.88" length="42.90" shape="1214.22,757.51 1220.38,762.99 1227.14,770.39 1235.52,778.73 1246.54,787.07"/>
    </edge>
    <edge id=":1658965318_3" function="internal">
        <lane id=":1658965318_3_0" index="0" speed="44.44" length="44.08" shape="1211.68,759.72 1248.25,784.37"/>
        <lane id=":1658965318_3_1" index="1" speed="44.44" length="44.08" shape="1209.98,762.43 1246.54,787.07"/>
        <lane id=":1658965318_3_2" index="2" speed="44.44" length="44.08" shape="1208.29,765.15 1244.83,789.78"/>
    </edge>
    <edge id=":1659040788_0" function="internal">
        <lane id=":1659040788_0_0" index="0" speed="33.33" length="6.57" shape="716.54,389.13 717.77,387.67 718.39,386.49 718.78,385.18 719.34,383.30"/>
    </edge>
    <edge id=":1659040788_1" function="internal">
        <lane id=":1659040788_1_0" index="0" speed="33.33" length="7.17" shape="718.85,391.35 720.12,389.67 720.70,388.31 721.28,386.94 722.57,385.28"/>
    </edge>
    <edge id=":1659040809_0" function="internal">
        <lane id=":1659040809_0_0" index="0" speed="33.33" length="0.30" shape="694.46,412.16 694.67,411.94"/>
        <lane id=":1659040809_0_1" index="1" speed="33.33" length="0.30" shape="696.77,414.38 696.98,414.16"/>
    </edge>
    <edge id=":1659040831_0" function="internal">
        <lane id=":1659040831_0_0" index="0" speed="33.33" length="0.30" shape="704.98,419.10 705.19,418.89"/>
        <lane id=":1659040831_0_1" index="1" speed="33.33" length="0.30" shape="707.27,421.33 707.48,421.12"/>
    </edge>
    <edge id=":1659040835_0" function="internal">
        <lane id=":1659040835_0_0" index="0" speed="33.33" length="6.80" shape="669.04,404.02 670.53,405.35 671.29,406.54 672.07,407.72 673.58,409.01"/>
    </edge>
    <edge id=":1659040835_1" function="internal">
        <lane id=":1659040835_1_0" index="0" speed="33.33" length="7.46" shape="666.66,406.38 668.34,407.78 669.24,409.03 670.15,410.29 671.83,411.69"/>
    </edge>
    <edge id=":2001841184_0" function="internal">
        <lane id=":2001841184_0_0" index="0" speed="44.44" length="0.29" shape="1003.03,627.74 1003.31,627.92"/>
        <lane id=":2001841184_0_1" index="1" speed="44.44" length="0.29" shape="1001.34,630.45 1001.58,630.61"/>
        <lane id=":2001841184_0_2" index="2" speed="44.44" length="0.29" shape="999.64,633.17 999.85,633.30"/>
    </edge>
    <edge id=":2024041878_0" function="internal">
        <lane id=":2024041878_0_0" index="0" speed="44.44" length="8.20" shape="1492.70,935.60 1494.59,937.10 1495.64,938.42 1496.70,939.73 1498.59,941.21"/>
        <lane id=":2024041878_0_1" index="1" speed="44.44" length="8.20" shape="1490.99,938.30 1492.87,939.80 1493.93,941.12 1494.99,942.44 1496.89,943.92"/>
        <lane id=":2024041878_0_2" index="2" speed="44.44" length="8.20" shape="1489.27,941.00 1491.16,942.50 1492.22,943.83 1493.29,945.15 1495.19,946.64"/>
    </edge>
    <edge id=":2112411742_0" function="internal">
        <lane id=":2112411742_0_0" index="0" speed="33.33" length="0.30" shape="651.85,456.54 652.06,456.32"/>
        <lane id=":2112411742_0_1" index="1" speed="33.33" length="0.30" shape="654.17,458.75 654.37,458.54"/>
    </edge>
    <edge id=":2112411743_0" function="internal">
        <lane id=":2112411743_0_0" index="0" speed="33.33" length="0.23" shape="687.47,477.84 687.35,477.97"/>
        <lane id=":2112411743_0_1" index="1" speed="33.33" length="0.23" shape="685.18,475.61 684.98,475.82"/>
    </edge>
    <edge id=":2113031281_0" function="internal">
        <lane id=":2113031281_0_0" index="0" speed="33.33" length="0.30" shape="630.20,479.27 630.41,479.05"/>
        <lane id=":2113031281_0_1" index="1" speed="33.33" length="0.30" shape="632.53,481.46 632.73,481.26"/>
    </edge>
    <edge id=":21721178_0" function="internal">
        <lane id=":21721178_0_0" index="0" speed="33.33" length="0.29" shape="676.90,472.11 676.71,472.30"/>
        <lane id=":21721178_0_1" index="1" speed="33.33" length="0.29" shape="674.60,469.88 674.39,470.11"/>
    </edge>
    <edge id=":30397945_0" function="internal">
        <lane id=":30397945_0_0" index="0" speed="33.33" length="0.30" shape="663.45,462.94 663.65,462.74"/>
        <lane id=":30397945_0_1" index="1" speed="33.33" length="0.30" shape="665.76,465.15 665.98,464.93"/>
    </edge>

    <edge id="145354574" from="1658965281" to="2001841184" priority="13" type="highway.motorway" spreadType="center" shape="535.71,337.09 599.05,377.18 750.89,473.31 876.19,552.22 1001.46,630.53">
        <lane id="145354574_0" index="0" speed="44.44" length="550.34" shape="537.42,334.39 600.76,374.48 752.60,470.60 877.89,549.51 1003.03,627.74"/>
        <lane id="145354574_1" index="1" speed="44.44" length="550.34" shape="535.71,337.09 599.05,377.18 750.89,473.31 876.19,552.22 1001.34,630.45"/>
        <lane id="145354574_2" index="2" speed="44.44" length="550.34" shape="534.00,339.79 597.34,379.88 749.18,476.02 874.49,554.93 999.64,633.17"/>
    </edge>
    <edge id="145354802" from="1658965271" to="1658965289" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="145354802_0" index="0" speed="33.33" length="353.04" shape="1020.87,144.46 769.44,392.30"/>
    </edge>
    <edge id="145354804" from="1659040839" to="1285389396" priority="12" type="highway.motorway_link" spreadType="center" shape="599.99,412.07 550.12,381.92 272.55,199.05">
        <lane id="145354804_0" index="0" speed="33.33" length="379.18" shape="590.16,406.13 550.12,381.92 272.55,199.05"/>
    </edge>
    <edge id="153177809" from="1658939360" to="1658939377" priority="13" type="highway.motorway" spreadType="center">
        <lane id="153177809_0" index="0" speed="44.44" length="12.49" shape="2123.61,1334.63 2134.43,1340.89"/>
        <lane id="153177809_1" index="1" speed="44.44" length="12.49" shape="2122.01,1337.40 2132.83,1343.66"/>
        <lane id="153177809_2" index="2" speed="44.44" length="12.49" shape="2120.41,1340.17 2131.23,1346.43"/>
    </edge>
    <edge id="153177820" from="1658939377" to="2055321499" priority="13" type="highway.motorway" spreadType="center" shape="2132.97,1343.74 2209.03,1384.59 2271.89,1416.10 2339.86,1446.94 2408.36,1475.43 2481.49,1501.95 2542.83,1522.08 2604.11,1540.19 2650.55,1552.62 2675.69,1558.85 2756.06,1576.34 2845.85,1591.79 2933.16,1602.29 2966.77,1605.57 2986.43,1606.94">
        <lane id="153177820_0" index="0" speed="44.44" length="900.32" shape="2134.63,1341.00 2210.50,1381.75 2273.27,1413.21 2341.14,1444.00 2409.52,1472.45 2482.53,1498.92 2543.78,1519.02 2604.98,1537.11 2651.35,1549.52 2676.42,1555.73 2756.67,1573.20 2846.31,1588.62 2933.51,1599.11 2967.04,1602.38 2986.65,1603.75"/>
        <lane id="153177820_1" index="1" speed="44.44" length="900.32" shape="2133.11,1343.82 2209.03,1384.59 2271.89,1416.10 2339.86,1446.94 2408.36,1475.43 2481.49,1501.95 2542.83,1522.08 2604.11,1540.19 2650.55,1552.62 2675.69,1558.85 2756.06,1576.34 2845.85,1591.79 2933.16,1602.29 2966.77,1605.57 2986.43,1606.94"/>
        <lane id="153177820_2" index="2" speed="44.44" length="900.32" shape="2131.60,1346.64 2207.56,1387.43 2270.51,1418.99 2338.58,1449.88 2407.20,1478.41 2480.45,1504.98 2541.88,1525.14 2603.24,1543.27 2649.75,1555.72 2674.96,1561.97 2755.45,1579.48 2845.39,1594.96 2932.81,1605.47 2966.50,1608.76 2986.21,1610.13"/>
    </edge>
    <edge id="153180750" from="1658965247" to="1658965296" priority="13" type="highway.motorway" spreadType="center" shape="1142.81,12.65 1097.11,53.59 1013.34,133.82 863.17,279.10 717.76,427.40">
        <lane id="153180750_0" index="0" speed="33.33" length="593.85" shape="1143.88,13.84 1098.20,54.76 1014.45,134.97 864.30,280.24 719.00,428.43"/>
        <lane id="153180750_1" index="1" speed="33.33" length="593.85" shape="1141.74,11.46 1096.02,52.42 1012.23,132.67 862.04,277.96 716.71,426.19"/>
    </edge>
    <edge id="153180751" from="1658965271" to="1658965317" priority="12" type="highway.motorway_link" spreadType="center" shape="1037.46,128.11 965.03,224.17 941.35,263.90 925.74,298.96 910.98,349.55 910.07,392.27 916.75,455.63 946.82,534.64 977.38,573.14 1016.15,608.50 1112.35,686.51">
        <lane id="153180751_0" index="0" speed="33.33" length="623.36" shape="1023.43,146.71 965.03,224.17 941.35,263.90 925.74,298.96 910.98,349.55 910.07,392.27 916.75,455.63 946.82,534.64 977.38,573.14 1016.15,608.50 1091.04,669.23"/>
    </edge>
    <edge id="153180753" from="1658965305" to="1658965317" priority="12" type="highway.motorway_link" spreadType="center" shape="777.49,477.56 830.38,510.46 1112.35,686.51">
        <lane id="153180753_0" index="0" speed="33.33" length="360.55" shape="783.19,481.11 830.38,510.46 1089.08,671.98"/>
    </edge>
    <edge id="153180754" from="1658965297" to="2112411743" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="153180754_0" index="0" speed="33.33" length="59.39" shape="728.93,435.32 687.47,477.84"/>
        <lane id="153180754_1" index="1" speed="33.33" length="59.39" shape="726.64,433.09 685.18,475.61"/>
    </edge>
    <edge id="153180756" from="1659040835" to="1658965305" priority="12" type="highway.motorway_link" spreadType="center" shape="674.11,411.27 725.33,444.85 777.49,477.56">
        <lane id="153180756_0" index="0" speed="33.33" length="124.85" acceleration="1" shape="673.58,409.01 726.19,443.50 778.64,476.39"/>
        <lane id="153180756_1" index="1" speed="33.33" length="124.85" shape="671.83,411.69 724.47,446.20 776.94,479.10"/>
    </edge>
    <edge id="153180757" from="1658965305" to="1658965289" priority="12" type="highway.motorway_link" spreadType="center" shape="777.49,477.56 784.65,477.28 805.00,487.24 825.60,493.27 840.03,493.92 852.42,491.35 865.54,486.48 875.27,479.23 883.42,471.24 889.33,463.14 893.21,454.53 897.55,439.76 898.53,424.41 896.34,411.07 891.73,398.56 884.86,386.61 874.23,375.80 863.01,369.20 847.75,364.88 833.34,362.62 821.02,364.20 808.48,368.83 790.06,378.08 770.03,396.16 763.50,398.15">
        <lane id="153180757_0" index="0" speed="33.33" length="330.59" shape="784.20,477.30 784.65,477.28 805.00,487.24 825.60,493.27 840.03,493.92 852.42,491.35 865.54,486.48 875.27,479.23 883.42,471.24 889.33,463.14 893.21,454.53 897.55,439.76 898.53,424.41 896.34,411.07 891.73,398.56 884.86,386.61 874.23,375.80 863.01,369.20 847.75,364.88 833.34,362.62 821.02,364.20 808.48,368.83 790.06,378.08 771.15,395.15"/>
    </edge>
    <edge id="153189949" from="1659040831" to="1659040645" priority="13" type="highway.motorway" spreadType="center" shape="706.23,420.11 849.92,272.10 999.52,126.84 1133.59,0.00">
        <lane id="153189949_0" index="0" speed="33.33" length="599.22" shape="705.19,418.89 848.79,270.97 998.41,125.68 1132.49,-1.16"/>
        <lane id="153189949_1" index="1" speed="33.33" length="599.22" shape="707.48,421.12 851.05,273.23 1000.63,128.00 1134.69,1.16"/>
    </edge>
    <edge id="153189955" from="1659040788" to="1659040835" priority="12" type="highway.motorway_link" spreadType="center" shape="716.62,391.36 719.68,382.29 736.57,360.51 742.86,340.27 744.52,328.52 741.75,312.00 736.27,298.58 727.15,285.61 718.18,276.80 707.28,270.16 690.45,264.40 678.23,263.38 666.24,264.03 653.76,267.32 640.86,273.91 628.10,284.69 620.89,295.76 614.77,309.84 612.42,321.20 613.13,339.60 620.20,358.62 634.27,377.22 646.77,388.59 669.89,404.61 674.11,411.27">
        <lane id="153189955_0" index="0" speed="33.33" length="366.47" shape="719.34,383.30 719.68,382.29 736.57,360.51 742.86,340.27 744.52,328.52 741.75,312.00 736.27,298.58 727.15,285.61 718.18,276.80 707.28,270.16 690.45,264.40 678.23,263.38 666.24,264.03 653.76,267.32 640.86,273.91 628.10,284.69 620.89,295.76 614.77,309.84 612.42,321.20 613.13,339.60 620.20,358.62 634.27,377.22 646.77,388.59 669.04,404.02"/>
    </edge>
    <edge id="153189975" from="1659041103" to="1285390101" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="153189975_0" index="0" speed="22.22" length="368.83" shape="353.52,779.32 604.51,509.06"/>
    </edge>
    <edge id="153189984" from="1659040809" to="1659040788" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="153189984_0" index="0" speed="33.33" length="31.60" shape="694.67,411.94 716.54,389.13"/>
        <lane id="153189984_1" index="1" speed="33.33" length="31.60" shape="696.98,414.16 718.85,391.35"/>
    </edge>
    <edge id="153189987" from="1285390101" to="2113031281" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="153189987_0" index="0" speed="33.33" length="30.14" acceleration="1" shape="609.56,501.23 630.20,479.27"/>
        <lane id="153189987_1" index="1" speed="33.33" length="30.14" shape="611.89,503.42 632.53,481.46"/>
    </edge>
    <edge id="153190012" from="1659040839" to="1285390101" priority="12" type="highway.motorway_link" spreadType="center" shape="599.99,412.07 588.25,409.37 569.72,400.75 553.71,397.45 544.07,397.48 532.71,399.73 518.95,404.81 507.65,412.27 501.68,417.89 495.49,425.60 491.95,431.43 489.11,437.81 486.63,443.91 485.10,449.68 483.43,461.99 484.22,472.92 486.78,483.18 490.19,491.90 495.45,500.62 501.07,507.54 505.76,512.45 511.45,516.92 517.21,521.03 523.63,524.34 530.07,526.55 537.39,528.40 544.21,529.60 551.57,529.61 560.77,528.60 570.43,526.19 580.03,522.15 589.13,516.58 600.35,507.48 613.69,499.17">
        <lane id="153190012_0" index="0" speed="33.33" length="307.57" shape="588.80,409.50 588.25,409.37 569.72,400.75 553.71,397.45 544.07,397.48 532.71,399.73 518.95,404.81 507.65,412.27 501.68,417.89 495.49,425.60 491.95,431.43 489.11,437.81 486.63,443.91 485.10,449.68 483.43,461.99 484.22,472.92 486.78,483.18 490.19,491.90 495.45,500.62 501.07,507.54 505.76,512.45 511.45,516.92 517.21,521.03 523.63,524.34 530.07,526.55 537.39,528.40 544.21,529.60 551.57,529.61 560.77,528.60 570.43,526.19 580.03,522.15 589.13,516.58 600.35,507.48 602.24,506.30"/>
    </edge>
    <edge id="153190017" from="1659040662" to="1659040835" priority="12" type="highway.motorway_link" spreadType="center" shape="299.74,166.29 383.37,219.07 400.91,230.83 524.86,313.30 674.11,411.27">
        <lane id="153190017_0" index="0" speed="33.33" length="438.51" shape="299.74,166.29 383.37,219.07 400.91,230.83 524.86,313.30 666.66,406.38"/>
    </edge>
    <edge id="153190025" from="1659040788" to="1659040654" priority="12" type="highway.motorway_link" spreadType="center" shape="716.62,391.36 759.74,347.30 772.13,332.11 838.62,265.67 998.92,110.56">
        <lane id="153190025_0" index="0" speed="33.33" length="389.80" shape="722.57,385.28 759.74,347.30 772.13,332.11 838.62,265.67 998.92,110.56"/>
    </edge>
    <edge id="153190030" from="1658965310" to="1659041102" priority="12" type="highway.motorway_link" spreadType="center" shape="653.02,513.44 632.39,535.37 623.15,545.30 589.07,582.39 494.82,685.24 403.13,783.73">
        <lane id="153190030_0" index="0" speed="33.33" length="364.12" shape="650.28,516.35 632.39,535.37 623.15,545.30 589.07,582.39 494.82,685.24 403.13,783.73"/>
    </edge>
    <edge id="17098081" from="30397945" to="1659040831" priority="13" type="highway.motorway" spreadType="center" shape="664.71,463.94 698.14,428.42 706.23,420.11">
        <lane id="17098081_0" index="0" speed="33.33" length="60.08" shape="663.65,462.74 696.98,427.31 704.98,419.10"/>
        <lane id="17098081_1" index="1" speed="33.33" length="60.08" shape="665.98,464.93 699.30,429.53 707.27,421.33"/>
    </edge>
    <edge id="189597495" from="2001841184" to="1658965318" priority="13" type="highway.motorway" spreadType="center" shape="1001.46,630.53 1067.28,672.77 1158.30,730.24 1249.25,786.89">
        <lane id="189597495_0" index="0" speed="44.44" length="246.60" shape="1003.31,627.92 1069.00,670.07 1160.00,727.53 1211.68,759.72"/>
        <lane id="189597495_1" index="1" speed="44.44" length="246.60" shape="1001.58,630.61 1067.28,672.77 1158.30,730.24 1209.98,762.43"/>
        <lane id="189597495_2" index="2" speed="44.44" length="246.60" shape="999.85,633.30 1065.56,675.47 1156.60,732.95 1208.29,765.15"/>
    </edge>
    <edge id="189604289" from="1658965318" to="2024041878" priority="13" type="highway.motorway" spreadType="center" shape="1249.25,786.89 1371.59,864.21 1493.50,941.80">
        <lane id="189604289_0" index="0" speed="44.44" length="287.43" shape="1249.96,781.66 1374.16,860.16 1492.70,935.60"/>
        <lane id="189604289_1" index="1" speed="44.44" length="287.43" shape="1248.25,784.37 1372.45,862.86 1490.99,938.30"/>
        <lane id="189604289_2" index="2" speed="44.44" length="287.43" shape="1246.54,787.07 1370.73,865.56 1489.27,941.00"/>
        <lane id="189604289_3" index="3" speed="44.44" length="287.43" shape="1244.83,789.78 1369.02,868.26 1487.55,943.70"/>
    </edge>
    <edge id="191842213" from="2024041878" to="1658939360" priority="13" type="highway.motorway" spreadType="center" shape="1493.50,941.80 1661.41,1047.05 1848.14,1161.33 2012.58,1269.41 2121.87,1337.32">
        <lane id="191842213_0" index="0" speed="44.44" length="738.38" shape="1498.59,941.21 1663.10,1044.33 1849.85,1158.63 2014.30,1266.71 2123.42,1334.52"/>
        <lane id="191842213_1" index="1" speed="44.44" length="738.38" shape="1496.89,943.92 1661.41,1047.05 1848.14,1161.33 2012.58,1269.41 2121.73,1337.23"/>
        <lane id="191842213_2" index="2" speed="44.44" length="738.38" shape="1495.19,946.64 1659.72,1049.77 1846.43,1164.03 2010.86,1272.11 2120.04,1339.95"/>
    </edge>
    <edge id="201283198" from="1658965317" to="1658965318" priority="12" type="highway.motorway_link" spreadType="center" shape="1112.35,686.51 1216.00,756.78 1243.89,774.48 1249.25,786.89">
        <lane id="201283198_0" index="0" speed="33.33" length="142.18" acceleration="1" shape="1099.11,675.60 1216.88,755.44 1217.58,755.89"/>
        <lane id="201283198_1" index="1" speed="33.33" length="142.18" shape="1097.31,678.25 1214.22,757.51"/>
    </edge>
    <edge id="201285010" from="2112411743" to="1658965310" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="201285010_0" index="0" speed="33.33" length="45.34" shape="687.35,477.97 656.89,511.56"/>
        <lane id="201285010_1" index="1" speed="33.33" length="45.34" shape="684.98,475.82 654.52,509.41"/>
    </edge>
    <edge id="201285011" from="2112411742" to="1659040809" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="201285011_0" index="0" speed="33.33" length="61.22" shape="652.06,456.32 694.46,412.16"/>
        <lane id="201285011_1" index="1" speed="33.33" length="61.22" shape="654.37,458.54 696.77,414.38"/>
    </edge>
    <edge id="201963249" from="1658965289" to="1658965297" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="201963249_0" index="0" speed="33.33" length="51.52" acceleration="1" shape="765.39,398.52 729.13,435.12"/>
        <lane id="201963249_1" index="1" speed="33.33" length="51.52" shape="763.11,396.27 726.86,432.87"/>
    </edge>
    <edge id="201967353" from="2113031281" to="2112411742" priority="12" type="highway.motorway_link" spreadType="center">
        <lane id="201967353_0" index="0" speed="33.33" length="31.08" shape="630.41,479.05 651.85,456.54"/>
        <lane id="201967353_1" index="1" speed="33.33" length="31.08" shape="632.73,481.26 654.17,458.75"/>
    </edge>
    <edge id="35136848" from="1659040550" to="30397945" priority="13" type="highway.motorway" spreadType="center" shape="280.05,878.87 324.64,833.13 467.33,670.12 664.71,463.94">
        <lane id="35136848_0" index="0" speed="33.33" length="565.80" shape="278.90,877.75 323.46,832.04 466.15,669.04 663.45,462.94"/>
        <lane id="35136848_1" index="1" speed="33.33" length="565.80" shape="281.20,879.99 325.82,834.22 468.51,671.20 665.76,465.15"/>
    </edge>
    <edge id="4086683" from="21721178" to="1659041110" priority="13" type="highway.motorway" spreadType="center" shape="675.65,471.10 620.83,529.21 405.15,762.61 296.74,890.50">
        <lane id="4086683_0" index="0" speed="33.33" length="565.19" shape="676.71,472.30 622.00,530.30 406.35,763.67 297.96,891.53"/>
        <lane id="4086683_1" index="1" speed="33.33" length="565.19" shape="674.39,470.11 619.66,528.12 403.95,761.55 295.52,889.47"/>
    </edge>
    <edge id="4086685" from="1658965296" to="21721178" priority="13" type="highway.motorway" spreadType="center" shape="717.76,427.40 709.75,436.01 675.65,471.10">
        <lane id="4086685_0" index="0" speed="33.33" length="60.41" shape="718.84,428.59 710.91,437.11 676.90,472.11"/>
        <lane id="4086685_1" index="1" speed="33.33" length="60.41" shape="716.50,426.41 708.59,434.91 674.60,469.88"/>
    </edge>

    <tlLogic id="1658965318" type="static" programID="0" offset="0">
        <phase duration="2"  state="yyy"/>
        <phase duration="10000" state="rrr"/>
        <phase duration="2"  state="yyy"/>
        <phase duration="10000" state="ggg"/>
    </tlLogic>

    <junction id="1285389396" type="dead_end" x="272.55" y="199.05" incLanes="145354804_0" intLanes="" shape="271.67,200.39 273.43,197.71"/>
    <junction id="1285390101" type="priority" x="613.69" y="499.17" incLanes="153190012_0 153189975_0" intLanes=":1285390101_0_0 :1285390101_1_0" shape="613.06,504.52 608.39,500.13 601.39,504.95 603.08,507.66 603.34,507.97 605.68,510.15">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658939360" type="priority" x="2121.87" y="1337.32" incLanes="191842213_0 191842213_1 191842213_2" intLanes=":1658939360_0_0 :1658939360_0_1 :1658939360_0_2" shape="2119.61,1341.56 2124.42,1333.25 2124.26,1333.16 2119.20,1341.31">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="1658939377" type="priority" x="2132.97" y="1343.74" incLanes="153177809_0 153177809_1 153177809_2" intLanes=":1658939377_0_0 :1658939377_0_1 :1658939377_0_2" shape="2130.84,1348.05 2135.39,1339.59 2135.23,1339.50 2130.42,1347.81">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="1658965247" type="dead_end" x="1142.81" y="12.65" incLanes="" intLanes="" shape="1140.67,10.27 1144.95,15.03"/>
    <junction id="1658965271" type="dead_end" x="1037.46" y="128.11" incLanes="" intLanes="" shape="1019.74,143.33 1021.99,145.60 1022.16,145.75 1024.71,147.68"/>
    <junction id="1658965281" type="dead_end" x="535.71" y="337.09" incLanes="" intLanes="" shape="533.14,341.15 538.28,333.03"/>
    <junction id="1658965289" type="priority" x="763.50" y="398.15" incLanes="153180757_0 145354802_0" intLanes=":1658965289_0_0 :1658965289_1_0" shape="771.69,396.81 770.61,393.48 768.32,391.16 761.98,395.14 766.52,399.65">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658965296" type="priority" x="717.76" y="427.40" incLanes="153180750_0 153180750_1" intLanes=":1658965296_0_0 :1658965296_0_1" shape="720.14,429.55 715.57,425.06 715.33,425.32 720.01,429.68">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658965297" type="priority" x="727.89" y="434.10" incLanes="201963249_0 201963249_1" intLanes=":1658965297_0_0 :1658965297_0_1" shape="730.27,436.25 725.72,431.74 725.50,431.97 730.08,436.44">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658965305" type="priority" x="777.49" y="477.56" incLanes="153180756_0 153180756_1" intLanes=":1658965305_0_0 :1658965305_1_0" shape="782.35,482.46 784.04,479.75 784.26,478.90 784.14,475.70 779.49,475.03 776.09,480.46">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658965310" type="priority" x="653.02" y="513.44" incLanes="201285010_0 201285010_1" intLanes=":1658965310_0_0" shape="658.07,512.63 653.33,508.33 649.12,515.25 651.45,517.44">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="1658965317" type="priority" x="1112.35" y="686.51" incLanes="153180751_0 153180753_0" intLanes=":1658965317_0_0 :1658965317_1_0" shape="1096.42,679.57 1100.01,674.28 1092.05,667.99 1090.03,670.47 1089.92,670.62 1088.23,673.34">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1658965318" type="traffic_light" x="1249.25" y="786.89" incLanes="201283198_0 201283198_1 189597495_0 189597495_1 189597495_2" intLanes=":1658965318_0_0 :1658965318_0_1 :1658965318_0_2 :1658965318_3_0 :1658965318_3_1 :1658965318_3_2" shape="1243.98,791.13 1250.81,780.31 1219.28,755.07 1212.55,758.31 1207.45,766.51">
        <request index="0" response="000000" foes="111000" cont="0"/>
        <request index="1" response="000000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="111000" cont="0"/>
        <request index="3" response="000111" foes="000111" cont="0"/>
        <request index="4" response="000111" foes="000111" cont="0"/>
        <request index="5" response="000111" foes="000111" cont="0"/>
    </junction>
    <junction id="1659040550" type="dead_end" x="280.05" y="878.87" incLanes="" intLanes="" shape="282.34,881.10 277.76,876.64"/>
    <junction id="1659040645" type="dead_end" x="1133.59" y="0.00" incLanes="153189949_0 153189949_1" intLanes="" shape="1131.39,-2.32 1135.79,2.32"/>
    <junction id="1659040654" type="dead_end" x="998.92" y="110.56" incLanes="153190025_0" intLanes="" shape="997.81,109.41 1000.03,111.71"/>
    <junction id="1659040662" type="dead_end" x="299.74" y="166.29" incLanes="" intLanes="" shape="298.89,167.64 300.59,164.94"/>
    <junction id="1659040788" type="priority" x="716.62" y="391.36" incLanes="153189984_0 153189984_1" intLanes=":1659040788_0_0 :1659040788_1_0" shape="723.71,386.40 721.42,384.16 720.85,383.81 717.82,382.79 715.38,388.03 720.00,392.45">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1659040809" type="priority" x="695.72" y="413.16" incLanes="201285011_0 201285011_1" intLanes=":1659040809_0_0 :1659040809_0_1" shape="698.13,415.27 693.51,410.84 693.31,411.05 697.92,415.48">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1659040831" type="priority" x="706.23" y="420.11" incLanes="17098081_0 17098081_1" intLanes=":1659040831_0_0 :1659040831_0_1" shape="708.63,422.23 704.04,417.77 703.83,417.99 708.42,422.45">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1659040835" type="priority" x="674.11" y="411.27" incLanes="153189955_0 153190017_0" intLanes=":1659040835_0_0 :1659040835_1_0" shape="670.95,413.02 674.46,407.67 670.49,403.08 667.60,404.97 665.78,407.72">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="1659040839" type="dead_end" x="599.99" y="412.07" incLanes="" intLanes="" shape="590.99,404.76 589.33,407.50 589.15,407.94 588.44,411.05"/>
    <junction id="1659041102" type="dead_end" x="403.13" y="783.73" incLanes="153190030_0" intLanes="" shape="404.30,784.82 401.96,782.64"/>
    <junction id="1659041103" type="dead_end" x="353.52" y="779.32" incLanes="" intLanes="" shape="354.69,780.41 352.35,778.23"/>
    <junction id="1659041110" type="dead_end" x="296.74" y="890.50" incLanes="4086683_0 4086683_1" intLanes="" shape="299.18,892.57 294.30,888.43"/>
    <junction id="2001841184" type="priority" x="1001.46" y="630.53" incLanes="145354574_0 145354574_1 145354574_2" intLanes=":2001841184_0_0 :2001841184_0_1 :2001841184_0_2" shape="998.99,634.65 1004.18,626.57 1003.88,626.38 998.79,634.52">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="2024041878" type="priority" x="1493.50" y="941.80" incLanes="189604289_0 189604289_1 189604289_2 189604289_3" intLanes=":2024041878_0_0 :2024041878_0_1 :2024041878_0_2" shape="1494.34,947.99 1499.44,939.86 1493.56,934.25 1486.69,945.05">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="2055321499" type="dead_end" x="2986.43" y="1606.94" incLanes="153177820_0 153177820_1 153177820_2" intLanes="" shape="2986.76,1602.15 2986.10,1611.73"/>
    <junction id="2112411742" type="priority" x="653.11" y="457.54" incLanes="201967353_0 201967353_1" intLanes=":2112411742_0_0 :2112411742_0_1" shape="655.52,459.65 650.91,455.22 650.69,455.44 655.32,459.86">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="2112411743" type="priority" x="686.24" y="476.81" incLanes="153180754_0 153180754_1" intLanes=":2112411743_0_0 :2112411743_0_1" shape="688.61,478.96 684.03,474.49 683.79,474.75 688.53,479.05">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="2113031281" type="priority" x="631.47" y="480.26" incLanes="153189987_0 153189987_1" intLanes=":2113031281_0_0 :2113031281_0_1" shape="633.89,482.36 629.26,477.95 629.04,478.18 633.70,482.56">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="21721178" type="priority" x="675.65" y="471.10" incLanes="4086685_0 4086685_1" intLanes=":21721178_0_0 :21721178_0_1" shape="678.05,473.23 673.46,468.77 673.22,469.01 677.88,473.40">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="30397945" type="priority" x="664.71" y="463.94" incLanes="35136848_0 35136848_1" intLanes=":30397945_0_0 :30397945_0_1" shape="667.14,466.03 662.48,461.64 662.30,461.83 666.92,466.26">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>

    <connection from="145354574" to="189597495" fromLane="0" toLane="0" via=":2001841184_0_0" dir="s" state="M"/>
    <connection from="145354574" to="189597495" fromLane="1" toLane="1" via=":2001841184_0_1" dir="s" state="M"/>
    <connection from="145354574" to="189597495" fromLane="2" toLane="2" via=":2001841184_0_2" dir="s" state="M"/>
    <connection from="145354802" to="201963249" fromLane="0" toLane="1" pass="1" via=":1658965289_1_0" dir="s" state="M"/>
    <connection from="153177809" to="153177820" fromLane="0" toLane="0" via=":1658939377_0_0" dir="s" state="M"/>
    <connection from="153177809" to="153177820" fromLane="1" toLane="1" via=":1658939377_0_1" dir="s" state="M"/>
    <connection from="153177809" to="153177820" fromLane="2" toLane="2" via=":1658939377_0_2" dir="s" state="M"/>
    <connection from="153180750" to="4086685" fromLane="0" toLane="0" via=":1658965296_0_0" dir="s" state="M"/>
    <connection from="153180750" to="4086685" fromLane="1" toLane="1" via=":1658965296_0_1" dir="s" state="M"/>
    <connection from="153180751" to="201283198" fromLane="0" toLane="0" pass="1" via=":1658965317_0_0" dir="s" state="M"/>
    <connection from="153180753" to="201283198" fromLane="0" toLane="1" pass="1" via=":1658965317_1_0" dir="s" state="M"/>
    <connection from="153180754" to="201285010" fromLane="0" toLane="0" via=":2112411743_0_0" dir="s" state="M"/>
    <connection from="153180754" to="201285010" fromLane="1" toLane="1" via=":2112411743_0_1" dir="s" state="M"/>
    <connection from="153180756" to="153180757" fromLane="0" toLane="0" pass="1" via=":1658965305_0_0" dir="R" state="M"/>
    <connection from="153180756" to="153180753" fromLane="1" toLane="0" pass="1" via=":1658965305_1_0" dir="s" state="M"/>
    <connection from="153180757" to="201963249" fromLane="0" toLane="0" pass="1" via=":1658965289_0_0" dir="s" state="M"/>
    <connection from="153189955" to="153180756" fromLane="0" toLane="0" pass="1" via=":1659040835_0_0" dir="s" state="M"/>
    <connection from="153189975" to="153189987" fromLane="0" toLane="1" pass="1" via=":1285390101_1_0" dir="s" state="M"/>
    <connection from="153189984" to="153189955" fromLane="0" toLane="0" pass="1" via=":1659040788_0_0" dir="R" state="M"/>
    <connection from="153189984" to="153190025" fromLane="1" toLane="0" pass="1" via=":1659040788_1_0" dir="s" state="M"/>
    <connection from="153189987" to="201967353" fromLane="0" toLane="0" via=":2113031281_0_0" dir="s" state="M"/>
    <connection from="153189987" to="201967353" fromLane="1" toLane="1" via=":2113031281_0_1" dir="s" state="M"/>
    <connection from="153190012" to="153189987" fromLane="0" toLane="0" pass="1" via=":1285390101_0_0" dir="s" state="M"/>
    <connection from="153190017" to="153180756" fromLane="0" toLane="1" pass="1" via=":1659040835_1_0" dir="s" state="M"/>
    <connection from="17098081" to="153189949" fromLane="0" toLane="0" via=":1659040831_0_0" dir="s" state="M"/>
    <connection from="17098081" to="153189949" fromLane="1" toLane="1" via=":1659040831_0_1" dir="s" state="M"/>
    <connection from="189597495" to="189604289" fromLane="0" toLane="1" uncontrolled="1" via=":1658965318_3_0" dir="s" state="m"/>
    <connection from="189597495" to="189604289" fromLane="1" toLane="2" uncontrolled="1" via=":1658965318_3_1" dir="s" state="m"/>
    <connection from="189597495" to="189604289" fromLane="2" toLane="3" uncontrolled="1" via=":1658965318_3_2" dir="s" state="m"/>
    <connection from="189604289" to="191842213" fromLane="0" toLane="0" via=":2024041878_0_0" dir="s" state="M"/>
    <connection from="189604289" to="191842213" fromLane="1" toLane="1" via=":2024041878_0_1" dir="s" state="M"/>
    <connection from="189604289" to="191842213" fromLane="2" toLane="2" via=":2024041878_0_2" dir="s" state="M"/>
    <connection from="191842213" to="153177809" fromLane="0" toLane="0" via=":1658939360_0_0" dir="s" state="M"/>
    <connection from="191842213" to="153177809" fromLane="1" toLane="1" via=":1658939360_0_1" dir="s" state="M"/>
    <connection from="191842213" to="153177809" fromLane="2" toLane="2" via=":1658939360_0_2" dir="s" state="M"/>
    <connection from="201283198" to="189604289" fromLane="0" toLane="0" via=":1658965318_0_0" tl="1658965318" linkIndex="0" dir="s" state="O"/>
    <connection from="201283198" to="189604289" fromLane="1" toLane="1" via=":1658965318_0_1" tl="1658965318" linkIndex="1" dir="s" state="O"/>
    <connection from="201283198" to="189604289" fromLane="1" toLane="2" via=":1658965318_0_2" tl="1658965318" linkIndex="2" dir="s" state="O"/>
    <connection from="201285010" to="153190030" fromLane="0" toLane="0" via=":1658965310_0_0" dir="s" state="M"/>
    <connection from="201285011" to="153189984" fromLane="0" toLane="0" via=":1659040809_0_0" dir="s" state="M"/>
    <connection from="201285011" to="153189984" fromLane="1" toLane="1" via=":1659040809_0_1" dir="s" state="M"/>
    <connection from="201963249" to="153180754" fromLane="0" toLane="0" via=":1658965297_0_0" dir="s" state="M"/>
    <connection from="201963249" to="153180754" fromLane="1" toLane="1" via=":1658965297_0_1" dir="s" state="M"/>
    <connection from="201967353" to="201285011" fromLane="0" toLane="0" via=":2112411742_0_0" dir="s" state="M"/>
    <connection from="201967353" to="201285011" fromLane="1" toLane="1" via=":2112411742_0_1" dir="s" state="M"/>
    <connection from="35136848" to="17098081" fromLane="0" toLane="0" via=":30397945_0_0" dir="s" state="M"/>
    <connection from="35136848" to="17098081" fromLane="1" toLane="1" via=":30397945_0_1" dir="s" state="M"/>
    <connection from="4086685" to="4086683" fromLane="0" toLane="0" via=":21721178_0_0" dir="s" state="M"/>
    <connection from="4086685" to="4086683" fromLane="1" toLane="1" via=":21721178_0_1" dir="s" state="M"/>

    <connection from=":1285390101_0" to="153189987" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1285390101_1" to="153189987" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1658939360_0" to="153177809" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658939360_0" to="153177809" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1658939360_0" to="153177809" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1658939377_0" to="153177820" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658939377_0" to="153177820" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1658939377_0" to="153177820" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1658965289_0" to="201963249" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965289_1" to="201963249" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1658965296_0" to="4086685" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965296_0" to="4086685" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1658965297_0" to="153180754" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965297_0" to="153180754" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1658965305_0" to="153180757" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":1658965305_1" to="153180753" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965310_0" to="153190030" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965317_0" to="201283198" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965317_1" to="201283198" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1658965318_0" to="189604289" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1658965318_0" to="189604289" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1658965318_0" to="189604289" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":1658965318_3" to="189604289" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":1658965318_3" to="189604289" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":1658965318_3" to="189604289" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":1659040788_0" to="153189955" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":1659040788_1" to="153190025" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1659040809_0" to="153189984" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1659040809_0" to="153189984" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1659040831_0" to="153189949" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1659040831_0" to="153189949" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":1659040835_0" to="153180756" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":1659040835_1" to="153180756" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":2001841184_0" to="189597495" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2001841184_0" to="189597495" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2001841184_0" to="189597495" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":2024041878_0" to="191842213" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2024041878_0" to="191842213" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2024041878_0" to="191842213" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":2112411742_0" to="201285011" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2112411742_0" to="201285011" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2112411743_0" to="201285010" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2112411743_0" to="201285010" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2113031281_0" to="201967353" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2113031281_0" to="201967353" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":21721178_0" to="4086683" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":21721178_0" to="4086683" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":30397945_0" to="17098081" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":30397945_0" to="17098081" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
