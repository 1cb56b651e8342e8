<?xml version="1.0" encoding="UTF-8"?>
<!-- side_street_junction: main street along +x (x = -250 .. 300), side street from the south joining at
     J (0,0) with a stop line (junction type priority_stop: the main street has right of way, every vehicle
     on a minor link must come to a full stop before entering).  E1 (x=100) only splits the eastbound main
     street into the edge holding the parked car (eb_e1) and the ego's goal edge (eb_e2). -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="MW" x="-250.00" y="0.00"    type="dead_end"/>
    <node id="J"  x="0.00"    y="0.00"    type="priority_stop"/>
    <node id="E1" x="100.00"  y="0.00"    type="priority"/>
    <node id="ME" x="300.00"  y="0.00"    type="dead_end"/>
    <node id="S"  x="-12.00"  y="-200.00" type="dead_end"/>
</nodes>
