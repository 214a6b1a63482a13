<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane connections written out so that netconvert does not guess: the right lane of "up"
     (up_0) ends at the merge, its vehicles must change left before it; up_1 and up_2 go on
     as mid_0 and mid_1. -->
<connections>
    <connection from="up" to="mid" fromLane="1" toLane="0"/>
    <connection from="up" to="mid" fromLane="2" toLane="1"/>
    <connection from="mid" to="down" fromLane="0" toLane="0"/>
    <connection from="mid" to="down" fromLane="1" toLane="1"/>
</connections>
