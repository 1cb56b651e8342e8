<?xml version="1.0" encoding="UTF-8"?>
<!-- suburban_main: 600 m main street along +x with two side streets (T-junctions, priority rule:
     main street has right of way).  South side street joins at x=220, north side street at x=400;
     both meet the main street at a slight skew, as real streets do. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="W"  x="0.00"   y="0.00"    type="dead_end"/>
    <node id="J1" x="220.00" y="0.00"    type="priority"/>
    <node id="J2" x="400.00" y="0.00"    type="priority"/>
    <node id="E"  x="600.00" y="0.00"    type="dead_end"/>
    <node id="S1" x="200.00" y="-160.00" type="dead_end"/>
    <node id="N2" x="415.00" y="170.00"  type="dead_end"/>
</nodes>
