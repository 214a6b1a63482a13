<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane connections of the US-101 site, written out so that netconvert does not guess:
     the five mainline lanes continue straight (up lane i -> aux lane i+1 -> down lane i),
     the on-ramp becomes the auxiliary lane (aux lane 0) and the auxiliary lane becomes the
     off-ramp. A vehicle entering from the on-ramp must therefore change left on "aux" to
     stay on the freeway, and one leaving by the off-ramp must change right into lane 0. -->
<connections>
    <connection from="up" to="aux" fromLane="0" toLane="1"/>
    <connection from="up" to="aux" fromLane="1" toLane="2"/>
    <connection from="up" to="aux" fromLane="2" toLane="3"/>
    <connection from="up" to="aux" fromLane="3" toLane="4"/>
    <connection from="up" to="aux" fromLane="4" toLane="5"/>
    <connection from="on" to="aux" fromLane="0" toLane="0"/>
    <connection from="aux" to="off" fromLane="0" toLane="0"/>
    <connection from="aux" to="down" fromLane="1" toLane="0"/>
    <connection from="aux" to="down" fromLane="2" toLane="1"/>
    <connection from="aux" to="down" fromLane="3" toLane="2"/>
    <connection from="aux" to="down" fromLane="4" toLane="3"/>
    <connection from="aux" to="down" fromLane="5" toLane="4"/>
</connections>
