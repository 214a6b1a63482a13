<?xml version="1.0" encoding="UTF-8"?>
<!-- Sixteen lanes of 3.66 m (the US-101 lane width; cavplatoon's scenario.lanes allows at
     most 16), so that 5000 vehicles fit in columns of about 313 per lane (about 12 km at
     20 m/s) with room for 300 s of driving ahead. The edge id is "main", like the US-101
     corridor's, so ../us101/routes.rou.xml (route "corridor") serves here too. Lane 0 is the
     rightmost. The speed limit is above every vehicle type's own maximum. -->
<edges>
    <edge id="main" from="start" to="end" numLanes="16" speed="33.33" width="3.66"
          spreadType="center"/>
</edges>
