<?xml version="1.0" encoding="UTF-8"?>
<!-- suburban_main edge types.
     main:  one direction of the main street = 2 lanes: lane 0 = kerb-side parking lane (2.2 m, only the
            vClass custom1 = parked cars may use it, so SUMO traffic never drives in it), lane 1 = driving
            lane (3.5 m).  With spreadType="right" the edge line is the road centre line.
            netconvert joins the parking lanes straight across the junctions (custom1 links); they are
            never used.  Deleting them instead makes netconvert warn "Lane ... is not connected from
            any incoming edge".
     side:  one direction of a residential side street, one 3.25 m lane. -->
<types xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/types_file.xsd">
    <type id="main" priority="3" numLanes="2" speed="13.89" spreadType="right">
        <laneType index="0" allow="custom1" width="2.20"/>
        <laneType index="1" disallow="pedestrian custom1" width="3.50"/>
    </type>
    <type id="side" priority="1" numLanes="1" speed="13.89" width="3.25" disallow="pedestrian custom1" spreadType="right"/>
</types>
