<?xml version="1.0" encoding="UTF-8"?>
<!-- US-101 corridor: a straight 35 km stretch, long enough for 20 minutes at 25 m/s plus the
     initial column of vehicles. Built into corridor.net.xml by build-net.sh (netconvert). -->
<nodes>
    <node id="start" x="0" y="0" type="priority"/>
    <node id="end" x="35000" y="0" type="priority"/>
</nodes>
