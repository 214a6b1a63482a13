<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15 08:00:32 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="merge.nod.xml"/>
        <edge-files value="merge.edg.xml"/>
        <connection-files value="merge.con.xml"/>
    </input>

    <output>
        <output-file value="/work/wt/vtypes/sumo_scenarios/example_merge/merge.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,2000.00,0.00" origBoundary="0.00,0.00,2000.00,0.00" projParameter="!"/>

    <edge id=":merge_0" function="internal">
        <lane id=":merge_0_0" index="0" speed="27.78" length="8.00" shape="596.00,-4.80 604.00,-4.80"/>
        <lane id=":merge_0_1" index="1" speed="27.78" length="8.00" shape="596.00,-1.60 604.00,-1.60"/>
    </edge>
    <edge id=":mid_0" function="internal">
        <lane id=":mid_0_0" index="0" speed="27.78" length="0.10" shape="1300.00,-4.80 1300.00,-4.80"/>
        <lane id=":mid_0_1" index="1" speed="27.78" length="0.10" shape="1300.00,-1.60 1300.00,-1.60"/>
    </edge>

    <edge id="down" from="mid" to="end" priority="-1">
        <lane id="down_0" index="0" speed="27.78" length="700.00" shape="1300.00,-4.80 2000.00,-4.80"/>
        <lane id="down_1" index="1" speed="27.78" length="700.00" shape="1300.00,-1.60 2000.00,-1.60"/>
    </edge>
    <edge id="mid" from="merge" to="mid" priority="-1">
        <lane id="mid_0" index="0" speed="27.78" length="696.00" shape="604.00,-4.80 1300.00,-4.80"/>
        <lane id="mid_1" index="1" speed="27.78" length="696.00" shape="604.00,-1.60 1300.00,-1.60"/>
    </edge>
    <edge id="up" from="start" to="merge" priority="-1">
        <lane id="up_0" index="0" speed="27.78" length="596.00" shape="0.00,-8.00 596.00,-8.00"/>
        <lane id="up_1" index="1" speed="27.78" length="596.00" shape="0.00,-4.80 596.00,-4.80"/>
        <lane id="up_2" index="2" speed="27.78" length="596.00" shape="0.00,-1.60 596.00,-1.60"/>
    </edge>

    <junction id="end" type="dead_end" x="2000.00" y="0.00" incLanes="down_0 down_1" intLanes="" shape="2000.00,-6.40 2000.00,0.00"/>
    <junction id="merge" type="priority" x="600.00" y="0.00" incLanes="up_0 up_1 up_2" intLanes=":merge_0_0 :merge_0_1" shape="604.00,0.00 604.00,-6.40 600.97,-7.23 599.03,-8.77 597.79,-9.36 596.00,-9.60 596.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="mid" type="priority" x="1300.00" y="0.00" incLanes="mid_0 mid_1" intLanes=":mid_0_0 :mid_0_1" shape="1300.00,0.00 1300.00,-6.40 1300.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="start" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-9.60"/>

    <connection from="mid" to="down" fromLane="0" toLane="0" via=":mid_0_0" dir="s" state="M"/>
    <connection from="mid" to="down" fromLane="1" toLane="1" via=":mid_0_1" dir="s" state="M"/>
    <connection from="up" to="mid" fromLane="1" toLane="0" via=":merge_0_0" dir="s" state="M"/>
    <connection from="up" to="mid" fromLane="2" toLane="1" via=":merge_0_1" dir="s" state="M"/>

    <connection from=":merge_0" to="mid" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":merge_0" to="mid" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":mid_0" to="down" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":mid_0" to="down" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
