<?xml version="1.0" encoding="UTF-8"?>
<!-- multilane connections: the ramp feeds only the acceleration lane (mw_merge_0); the motorway lanes
     shift by one index across B.  At C the acceleration lane drops: it is joined into the right lane
     (mw_merge_0 -> mw_main_0, a minor link that yields to mw_merge_1 -> mw_main_0).  Without that link the
     lane would be a dead end, and sublane (SL2015) vehicles still straddling lanes 0/1 near its end brake
     hard ("emergency braking" warnings in every run). -->
<connections xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/connections_file.xsd">
    <connection from="ramp"     to="mw_merge" fromLane="0" toLane="0"/>
    <connection from="mw_in"    to="mw_merge" fromLane="0" toLane="1"/>
    <connection from="mw_in"    to="mw_merge" fromLane="1" toLane="2"/>
    <connection from="mw_in"    to="mw_merge" fromLane="2" toLane="3"/>
    <connection from="mw_merge" to="mw_main"  fromLane="0" toLane="0"/>
    <connection from="mw_merge" to="mw_main"  fromLane="1" toLane="0"/>
    <connection from="mw_merge" to="mw_main"  fromLane="2" toLane="1"/>
    <connection from="mw_merge" to="mw_main"  fromLane="3" toLane="2"/>
</connections>
