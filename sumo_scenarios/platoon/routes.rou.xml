<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <route id="track" edges="track"/>
</routes>
