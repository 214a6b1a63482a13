<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-12 11:44:53 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_scenarios/us101_site/site.nod.xml"/>
        <edge-files value="/work/main/sumo_scenarios/us101_site/site.edg.xml"/>
        <connection-files value="/work/main/sumo_scenarios/us101_site/site.con.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_scenarios/us101_site/site.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-100.00,-45.00,755.32,0.00" origBoundary="-100.00,-45.00,755.32,0.00" projParameter="!"/>

    <edge id=":div_0" function="internal">
        <lane id=":div_0_0" index="0" speed="33.33" length="3.00" width="3.66" shape="433.14,-20.13 436.14,-20.13"/>
    </edge>
    <edge id=":div_1" function="internal">
        <lane id=":div_1_0" index="0" speed="33.33" length="3.00" width="3.66" shape="433.14,-16.47 436.14,-16.47"/>
        <lane id=":div_1_1" index="1" speed="33.33" length="3.00" width="3.66" shape="433.14,-12.81 436.14,-12.81"/>
        <lane id=":div_1_2" index="2" speed="33.33" length="3.00" width="3.66" shape="433.14,-9.15 436.14,-9.15"/>
        <lane id=":div_1_3" index="3" speed="33.33" length="3.00" width="3.66" shape="433.14,-5.49 436.14,-5.49"/>
        <lane id=":div_1_4" index="4" speed="33.33" length="3.00" width="3.66" shape="433.14,-1.83 436.14,-1.83"/>
    </edge>
    <edge id=":merge_0" function="internal">
        <lane id=":merge_0_0" index="0" speed="33.33" length="3.00" width="3.66" shape="169.19,-16.47 172.19,-16.47"/>
        <lane id=":merge_0_1" index="1" speed="33.33" length="3.00" width="3.66" shape="169.19,-12.81 172.19,-12.81"/>
        <lane id=":merge_0_2" index="2" speed="33.33" length="3.00" width="3.66" shape="169.19,-9.15 172.19,-9.15"/>
        <lane id=":merge_0_3" index="3" speed="33.33" length="3.00" width="3.66" shape="169.19,-5.49 172.19,-5.49"/>
        <lane id=":merge_0_4" index="4" speed="33.33" length="3.00" width="3.66" shape="169.19,-1.83 172.19,-1.83"/>
    </edge>
    <edge id=":merge_5" function="internal">
        <lane id=":merge_5_0" index="0" speed="33.33" length="3.00" width="3.66" shape="169.19,-20.13 172.19,-20.13"/>
    </edge>

    <edge id="aux" from="merge" to="div" priority="-1">
        <lane id="aux_0" index="0" speed="33.33" length="260.96" width="3.66" acceleration="1" shape="172.19,-20.13 433.14,-20.13"/>
        <lane id="aux_1" index="1" speed="33.33" length="260.96" width="3.66" shape="172.19,-16.47 433.14,-16.47"/>
        <lane id="aux_2" index="2" speed="33.33" length="260.96" width="3.66" shape="172.19,-12.81 433.14,-12.81"/>
        <lane id="aux_3" index="3" speed="33.33" length="260.96" width="3.66" shape="172.19,-9.15 433.14,-9.15"/>
        <lane id="aux_4" index="4" speed="33.33" length="260.96" width="3.66" shape="172.19,-5.49 433.14,-5.49"/>
        <lane id="aux_5" index="5" speed="33.33" length="260.96" width="3.66" shape="172.19,-1.83 433.14,-1.83"/>
    </edge>
    <edge id="down" from="div" to="out" priority="-1">
        <lane id="down_0" index="0" speed="33.33" length="319.18" width="3.66" shape="436.14,-16.47 755.32,-16.47"/>
        <lane id="down_1" index="1" speed="33.33" length="319.18" width="3.66" shape="436.14,-12.81 755.32,-12.81"/>
        <lane id="down_2" index="2" speed="33.33" length="319.18" width="3.66" shape="436.14,-9.15 755.32,-9.15"/>
        <lane id="down_3" index="3" speed="33.33" length="319.18" width="3.66" shape="436.14,-5.49 755.32,-5.49"/>
        <lane id="down_4" index="4" speed="33.33" length="319.18" width="3.66" shape="436.14,-1.83 755.32,-1.83"/>
    </edge>
    <edge id="off" from="div" to="off_out" priority="-1" shape="434.64,-18.30 472.44,-18.30 569.44,-45.00">
        <lane id="off_0" index="0" speed="33.33" length="136.41" width="3.66" shape="436.14,-20.13 472.19,-20.13 568.95,-46.76"/>
    </edge>
    <edge id="on" from="on_in" to="merge" priority="-1" shape="49.30,-45.00 146.30,-18.30 170.69,-18.30">
        <lane id="on_0" index="0" speed="33.33" length="123.00" width="3.66" shape="49.79,-46.76 146.55,-20.13 169.19,-20.13"/>
    </edge>
    <edge id="up" from="in" to="merge" priority="-1">
        <lane id="up_0" index="0" speed="33.33" length="269.19" width="3.66" shape="-100.00,-16.47 169.19,-16.47"/>
        <lane id="up_1" index="1" speed="33.33" length="269.19" width="3.66" shape="-100.00,-12.81 169.19,-12.81"/>
        <lane id="up_2" index="2" speed="33.33" length="269.19" width="3.66" shape="-100.00,-9.15 169.19,-9.15"/>
        <lane id="up_3" index="3" speed="33.33" length="269.19" width="3.66" shape="-100.00,-5.49 169.19,-5.49"/>
        <lane id="up_4" index="4" speed="33.33" length="269.19" width="3.66" shape="-100.00,-1.83 169.19,-1.83"/>
    </edge>

    <junction id="div" type="priority" x="434.64" y="0.00" incLanes="aux_0 aux_1 aux_2 aux_3 aux_4 aux_5" intLanes=":div_0_0 :div_1_0 :div_1_1 :div_1_2 :div_1_3 :div_1_4" shape="436.14,0.00 436.14,-21.96 433.14,-21.96 433.14,0.00">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="in" type="dead_end" x="-100.00" y="0.00" incLanes="" intLanes="" shape="-100.00,0.00 -100.00,-18.30"/>
    <junction id="merge" type="priority" x="170.69" y="0.00" incLanes="up_0 up_1 up_2 up_3 up_4 on_0" intLanes=":merge_0_0 :merge_0_1 :merge_0_2 :merge_0_3 :merge_0_4 :merge_5_0" shape="172.19,0.00 172.19,-21.96 169.19,-21.96 169.19,0.00">
        <request index="0" response="000000" foes="000000" cont="0"/>
        <request index="1" response="000000" foes="000000" cont="0"/>
        <request index="2" response="000000" foes="000000" cont="0"/>
        <request index="3" response="000000" foes="000000" cont="0"/>
        <request index="4" response="000000" foes="000000" cont="0"/>
        <request index="5" response="000000" foes="000000" cont="0"/>
    </junction>
    <junction id="off_out" type="dead_end" x="569.44" y="-45.00" incLanes="off_0" intLanes="" shape="568.47,-48.53 569.44,-45.00"/>
    <junction id="on_in" type="dead_end" x="49.30" y="-45.00" incLanes="" intLanes="" shape="49.30,-45.00 50.28,-48.53"/>
    <junction id="out" type="dead_end" x="755.32" y="0.00" incLanes="down_0 down_1 down_2 down_3 down_4" intLanes="" shape="755.32,-18.30 755.32,0.00"/>

    <connection from="aux" to="off" fromLane="0" toLane="0" via=":div_0_0" dir="s" state="M"/>
    <connection from="aux" to="down" fromLane="1" toLane="0" via=":div_1_0" dir="s" state="M"/>
    <connection from="aux" to="down" fromLane="2" toLane="1" via=":div_1_1" dir="s" state="M"/>
    <connection from="aux" to="down" fromLane="3" toLane="2" via=":div_1_2" dir="s" state="M"/>
    <connection from="aux" to="down" fromLane="4" toLane="3" via=":div_1_3" dir="s" state="M"/>
    <connection from="aux" to="down" fromLane="5" toLane="4" via=":div_1_4" dir="s" state="M"/>
    <connection from="on" to="aux" fromLane="0" toLane="0" via=":merge_5_0" dir="s" state="M"/>
    <connection from="up" to="aux" fromLane="0" toLane="1" via=":merge_0_0" dir="s" state="M"/>
    <connection from="up" to="aux" fromLane="1" toLane="2" via=":merge_0_1" dir="s" state="M"/>
    <connection from="up" to="aux" fromLane="2" toLane="3" via=":merge_0_2" dir="s" state="M"/>
    <connection from="up" to="aux" fromLane="3" toLane="4" via=":merge_0_3" dir="s" state="M"/>
    <connection from="up" to="aux" fromLane="4" toLane="5" via=":merge_0_4" dir="s" state="M"/>

    <connection from=":div_0" to="off" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":div_1" to="down" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":div_1" to="down" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":div_1" to="down" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":div_1" to="down" fromLane="3" toLane="3" dir="s" state="M"/>
    <connection from=":div_1" to="down" fromLane="4" toLane="4" dir="s" state="M"/>
    <connection from=":merge_0" to="aux" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":merge_0" to="aux" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":merge_0" to="aux" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":merge_0" to="aux" fromLane="3" toLane="4" dir="s" state="M"/>
    <connection from=":merge_0" to="aux" fromLane="4" toLane="5" dir="s" state="M"/>
    <connection from=":merge_5" to="aux" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
