<?xml version="1.0" encoding="UTF-8"?>
<!-- Three edges at 100 km/h: "up" has three lanes, "mid" and "down" two. -->
<edges>
    <edge id="up" from="start" to="merge" numLanes="3" speed="27.78"/>
    <edge id="mid" from="merge" to="mid" numLanes="2" speed="27.78"/>
    <edge id="down" from="mid" to="end" numLanes="2" speed="27.78"/>
</edges>
