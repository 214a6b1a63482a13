<?xml version="1.0" encoding="UTF-8"?>
<!-- Scaled benchmark corridor (issue 10): a straight 30 km stretch. Built into
     scaled.net.xml by build-net.sh (netconvert). Only for performance benchmarks
     (tools/bench, configs/bench/): it is not the study's US-101 corridor. -->
<nodes>
    <node id="start" x="0" y="0" type="priority"/>
    <node id="end" x="30000" y="0" type="priority"/>
</nodes>
