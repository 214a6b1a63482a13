<?xml version="1.0" encoding="UTF-8"?>
<!-- The one route of the corridor; cavplatoon inserts every vehicle on it (Vehicle.add). -->
<routes>
    <route id="corridor" edges="main"/>
</routes>
