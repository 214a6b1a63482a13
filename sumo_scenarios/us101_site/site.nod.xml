<?xml version="1.0" encoding="UTF-8"?>
<!-- The NGSIM US-101 study site (southbound Hollywood Freeway, FHWA-HRT-07-030), straight
     along x: x [m] = NGSIM Local_Y [ft] x 0.3048, so x = 0 is the upstream end of the study
     area. y = 0 is the median (left) edge of the carriageway; the lanes lie to its right
     (y < 0, spreadType right), as NGSIM's Local_X grows from the median.

     Site figures (ft from the upstream end, /work/shared/data/ngsim-us101/README.md):
       on-ramp merge 480-560 ft   -> the on-ramp runs beside the mainline from 146.304 m and
                                     becomes the auxiliary lane at node "merge", 170.688 m;
       auxiliary section 560-1426 ft -> edge "aux", 6 lanes, 170.688 .. 434.645 m;
       off-ramp diverge ends 1550 ft -> the off-ramp leaves the auxiliary lane at node "div",
                                     runs beside the mainline to 472.440 m, then turns away;
       mainline about 2150 ft     -> 655.320 m.
     Not part of the site, added so that vehicles are inserted and leave cleanly: a 100 m
     run-in upstream (x from -100 m), 100 m of on-ramp before the parallel part, a 100 m
     run-out after the study area's end (x to 755.32 m) and about 100 m of off-ramp after
     the diverge. Built into site.net.xml by build-net.sh (netconvert). -->
<nodes>
    <node id="in" x="-100" y="0" type="priority"/>
    <node id="merge" x="170.688" y="0" type="priority"/>
    <node id="div" x="434.645" y="0" type="priority"/>
    <node id="out" x="755.32" y="0" type="priority"/>
    <node id="on_in" x="49.304" y="-45" type="priority"/>
    <node id="off_out" x="569.44" y="-45" type="priority"/>
</nodes>
