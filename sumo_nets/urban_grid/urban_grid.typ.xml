<?xml version="1.0" encoding="UTF-8"?>
<!-- urban_grid edge types (13.89 m/s urban limit). -->
<types xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/types_file.xsd">
    <type id="arterial" priority="3" numLanes="2" speed="13.89" width="3.25" disallow="pedestrian" spreadType="right"/>
    <type id="local"    priority="2" numLanes="1" speed="13.89" width="3.25" disallow="pedestrian" spreadType="right"/>
</types>
