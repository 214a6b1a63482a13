<?xml version="1.0" encoding="UTF-8"?>
<!-- One 3.66 m lane; the speed limit is above every vehicle type's own maximum. -->
<edges>
    <edge id="track" from="start" to="end" numLanes="1" speed="33.33" width="3.66"/>
</edges>
