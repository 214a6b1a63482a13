<?xml version="1.0" encoding="UTF-8"?>
<!-- The worked example of README "Your own scenario": a straight 2 km road, three lanes that
     narrow to two at "merge" (600 m), then two lanes on to the end over two more edges. -->
<nodes>
    <node id="start" x="0" y="0"/>
    <node id="merge" x="600" y="0"/>
    <node id="mid" x="1300" y="0"/>
    <node id="end" x="2000" y="0"/>
</nodes>
