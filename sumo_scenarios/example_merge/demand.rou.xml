<?xml version="1.0" encoding="UTF-8"?>
<!-- The worked example's demand, as a SUMO user writes it: their own vTypes (SUMO's default
     Krauss car-following), flows on one route over the three edges. Which vehicles cavplatoon
     automates is said by [vtypes] of configs/example_merge.ini, not here:
       car   = draw  (each car drawn at entry: automated of [cav] functionality with
                      traffic.cav_share, CHV with chv_share, else a human)
       truck = THV   (humans SUMO drives exactly as this vType says)
       auto  = CAVu  (all automated, functionality CAVu)
     Trucks start in the right lane, which ends at the merge: SUMO's own lane changing (their
     vType's) takes them left. cavplatoon's automated vehicles change lanes only by CAVu-LC's
     decisions, never strategically, so the flows that may be automated depart on the best
     lane (one that goes on past the merge). -->
<routes>
    <vType id="car" length="4.5" minGap="2.5" accel="2.6" decel="4.5" sigma="0.5" tau="1.0"
           maxSpeed="36" color="200,200,200"/>
    <vType id="truck" vClass="truck" length="12" minGap="3" accel="1.1" decel="4" sigma="0.5"
           tau="1.5" maxSpeed="25" color="120,120,120"/>
    <vType id="auto" length="4.8" minGap="2.5" accel="2.6" decel="4.5" sigma="0" tau="1.2"
           maxSpeed="36" color="0,90,255"/>
    <route id="main" edges="up mid down"/>
    <flow id="car" type="car" route="main" begin="0" end="200" vehsPerHour="1440"
          departLane="best" departSpeed="max"/>
    <flow id="truck" type="truck" route="main" begin="0" end="200" vehsPerHour="360"
          departLane="0" departSpeed="max"/>
    <flow id="auto" type="auto" route="main" begin="0" end="200" vehsPerHour="540"
          departLane="best" departSpeed="max"/>
</routes>
