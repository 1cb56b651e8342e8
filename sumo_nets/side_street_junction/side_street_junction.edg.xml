<?xml version="1.0" encoding="UTF-8"?>
<!-- side_street_junction edges; one lane per direction everywhere (main 3.5 m, side 3.25 m), 13.89 m/s.
     spreadType="right": the edge line is the centre line of the two-way road, so the eastbound lane
     centre is y=-1.75 and the westbound lane centre y=+1.75.
     The ego comes north on side_in, turns right into eb_e1 (parked car ~30 m after the corner) and must
     reach eb_e2.  Opposite lanes are paired (<neigh>) by netconvert (opposites.guess) so SUMO vehicles
     can overtake the parked car through the westbound lane. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="eb_w"  from="MW" to="J"  priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="eb_e1" from="J"  to="E1" priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="eb_e2" from="E1" to="ME" priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="wb_e2" from="ME" to="E1" priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="wb_e1" from="E1" to="J"  priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>
    <edge id="wb_w"  from="J"  to="MW" priority="3" numLanes="1" speed="13.89" width="3.50" spreadType="right"/>

    <edge id="side_in"  from="S" to="J" priority="1" numLanes="1" speed="13.89" width="3.25" spreadType="right"/>
    <edge id="side_out" from="J" to="S" priority="1" numLanes="1" speed="13.89" width="3.25" spreadType="right"/>
</edges>
