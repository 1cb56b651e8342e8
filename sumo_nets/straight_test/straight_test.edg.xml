<?xml version="1.0" encoding="UTF-8"?>
<!-- straight_test: 2 lanes eastbound (ego direction, lane 0 = right, y centres -5.25 / -1.75),
     1 lane westbound (y centre +1.75); all lanes 3.5 m, 13.89 m/s. The edge line y=0 is the road centre line
     (spreadType="right": lanes are laid out to the right of the given geometry). -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="east" from="W" to="E" priority="1" numLanes="2" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="west" from="E" to="W" priority="1" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
</edges>
