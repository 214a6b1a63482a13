<?xml version="1.0" encoding="UTF-8"?>
<!-- Edges of the US-101 site (geometry in site.nod.xml). Lanes are 3.66 m (12 ft). SUMO lane
     index 0 is the rightmost: on "up" and "down" index 0..4 are NGSIM lanes 5..1; on "aux"
     index 0 is NGSIM lane 6 (the auxiliary lane) and 1..5 are NGSIM lanes 5..1; "on" is
     NGSIM lane 7, "off" NGSIM lane 8. The ramps' shapes put their lane exactly beside the
     rightmost mainline lane (geometry line y = -18.3 m, the mainline's right edge) over the
     parallel parts, so that positions along them map to x. As on the corridor, the speed
     limit is above every vehicle's own maximum so that the vehicle types set the free
     speed (the posted limit, 55 mph, is not in the NGSIM documents). -->
<edges>
    <edge id="up" from="in" to="merge" numLanes="5" speed="33.33" width="3.66"/>
    <edge id="on" from="on_in" to="merge" numLanes="1" speed="33.33" width="3.66"
          shape="49.304,-45 146.304,-18.3 170.688,-18.3"/>
    <edge id="aux" from="merge" to="div" numLanes="6" speed="33.33" width="3.66"/>
    <edge id="off" from="div" to="off_out" numLanes="1" speed="33.33" width="3.66"
          shape="434.645,-18.3 472.44,-18.3 569.44,-45"/>
    <edge id="down" from="div" to="out" numLanes="5" speed="33.33" width="3.66"/>
</edges>
