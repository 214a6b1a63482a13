<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 11:40:34 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_scenarios/scaled/scaled.nod.xml"/>
        <edge-files value="/work/main/sumo_scenarios/scaled/scaled.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_scenarios/scaled/scaled.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,30000.00,0.00" origBoundary="0.00,0.00,30000.00,0.00" projParameter="!"/>

    <edge id="main" from="start" to="end" priority="-1" spreadType="center">
        <lane id="main_0" index="0" speed="33.33" length="30000.00" width="3.66" shape="0.00,-27.45 30000.00,-27.45"/>
        <lane id="main_1" index="1" speed="33.33" length="30000.00" width="3.66" shape="0.00,-23.79 30000.00,-23.79"/>
        <lane id="main_2" index="2" speed="33.33" length="30000.00" width="3.66" shape="0.00,-20.13 30000.00,-20.13"/>
        <lane id="main_3" index="3" speed="33.33" length="30000.00" width="3.66" shape="0.00,-16.47 30000.00,-16.47"/>
        <lane id="main_4" index="4" speed="33.33" length="30000.00" width="3.66" shape="0.00,-12.81 30000.00,-12.81"/>
        <lane id="main_5" index="5" speed="33.33" length="30000.00" width="3.66" shape="0.00,-9.15 30000.00,-9.15"/>
        <lane id="main_6" index="6" speed="33.33" length="30000.00" width="3.66" shape="0.00,-5.49 30000.00,-5.49"/>
        <lane id="main_7" index="7" speed="33.33" length="30000.00" width="3.66" shape="0.00,-1.83 30000.00,-1.83"/>
        <lane id="main_8" index="8" speed="33.33" length="30000.00" width="3.66" shape="0.00,1.83 30000.00,1.83"/>
        <lane id="main_9" index="9" speed="33.33" length="30000.00" width="3.66" shape="0.00,5.49 30000.00,5.49"/>
        <lane id="main_10" index="10" speed="33.33" length="30000.00" width="3.66" shape="0.00,9.15 30000.00,9.15"/>
        <lane id="main_11" index="11" speed="33.33" length="30000.00" width="3.66" shape="0.00,12.81 30000.00,12.81"/>
        <lane id="main_12" index="12" speed="33.33" length="30000.00" width="3.66" shape="0.00,16.47 30000.00,16.47"/>
        <lane id="main_13" index="13" speed="33.33" length="30000.00" width="3.66" shape="0.00,20.13 30000.00,20.13"/>
        <lane id="main_14" index="14" speed="33.33" length="30000.00" width="3.66" shape="0.00,23.79 30000.00,23.79"/>
        <lane id="main_15" index="15" speed="33.33" length="30000.00" width="3.66" shape="0.00,27.45 30000.00,27.45"/>
    </edge>

    <junction id="end" type="dead_end" x="30000.00" y="0.00" incLanes="main_0 main_1 main_2 main_3 main_4 main_5 main_6 main_7 main_8 main_9 main_10 main_11 main_12 main_13 main_14 main_15" intLanes="" shape="30000.00,-29.28 30000.00,29.28"/>
    <junction id="start" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,29.28 0.00,-29.28"/>

</net>
