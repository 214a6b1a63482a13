<?xml version="1.0" encoding="UTF-8"?>
<!-- Platoon test track: one straight 6 km lane. Built by build-net.sh (netconvert). -->
<nodes>
    <node id="start" x="0" y="0" type="priority"/>
    <node id="end" x="6000" y="0" type="priority"/>
</nodes>
