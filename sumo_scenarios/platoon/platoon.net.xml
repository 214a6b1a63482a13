<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 11:15:44 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_scenarios/platoon/platoon.nod.xml"/>
        <edge-files value="/work/main/sumo_scenarios/platoon/platoon.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_scenarios/platoon/platoon.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,6000.00,0.00" origBoundary="0.00,0.00,6000.00,0.00" projParameter="!"/>

    <edge id="track" from="start" to="end" priority="-1">
        <lane id="track_0" index="0" speed="33.33" length="6000.00" width="3.66" shape="0.00,-1.83 6000.00,-1.83"/>
    </edge>

    <junction id="end" type="dead_end" x="6000.00" y="0.00" incLanes="track_0" intLanes="" shape="6000.00,-3.66 6000.00,0.00"/>
    <junction id="start" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-3.66"/>

</net>
