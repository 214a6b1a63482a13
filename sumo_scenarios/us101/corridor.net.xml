<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 11:05:50 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_scenarios/us101/corridor.nod.xml"/>
        <edge-files value="/work/main/sumo_scenarios/us101/corridor.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_scenarios/us101/corridor.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,35000.00,0.00" origBoundary="0.00,0.00,35000.00,0.00" projParameter="!"/>

    <edge id="main" from="start" to="end" priority="-1" spreadType="center">
        <lane id="main_0" index="0" speed="33.33" length="35000.00" width="3.66" shape="0.00,-7.32 35000.00,-7.32"/>
        <lane id="main_1" index="1" speed="33.33" length="35000.00" width="3.66" shape="0.00,-3.66 35000.00,-3.66"/>
        <lane id="main_2" index="2" speed="33.33" length="35000.00" width="3.66" shape="0.00,0.00 35000.00,0.00"/>
        <lane id="main_3" index="3" speed="33.33" length="35000.00" width="3.66" shape="0.00,3.66 35000.00,3.66"/>
        <lane id="main_4" index="4" speed="33.33" length="35000.00" width="3.66" shape="0.00,7.32 35000.00,7.32"/>
    </edge>

    <junction id="end" type="dead_end" x="35000.00" y="0.00" incLanes="main_0 main_1 main_2 main_3 main_4" intLanes="" shape="35000.00,-9.15 35000.00,9.15"/>
    <junction id="start" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,9.15 0.00,-9.15"/>

</net>
