<?xml version="1.0" encoding="UTF-8"?>
<!-- multilane: 2 km one-way motorway along +x (A -> D).  The on-ramp starts at R and merges at B into a
     250 m acceleration lane (B -> C).  D1 only splits the last 150 m off as the goal edge. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="A"  x="0.00"    y="0.00"   type="dead_end"/>
    <node id="R"  x="250.00"  y="-70.12" type="dead_end"/>
    <node id="B"  x="600.00"  y="0.00"   type="priority"/>
    <node id="C"  x="850.00"  y="0.00"   type="priority"/>
    <node id="D1" x="1850.00" y="0.00"   type="priority"/>
    <node id="D"  x="2000.00" y="0.00"   type="dead_end"/>
</nodes>
