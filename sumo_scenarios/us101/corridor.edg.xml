<?xml version="1.0" encoding="UTF-8"?>
<!-- Five mainline lanes of 3.66 m, the US-101 (Hollywood Freeway) cross-section recorded by
     NGSIM (FHWA-HRT-07-030; 12 ft lanes). Lane 0 is the rightmost (NGSIM lane 5), lane 4 the
     leftmost (NGSIM lane 1, median). The lane speed limit is above every vehicle's own
     maximum so that the vehicle types, not the road, set the free speed. -->
<edges>
    <edge id="main" from="start" to="end" numLanes="5" speed="33.33" width="3.66"
          spreadType="center"/>
</edges>
