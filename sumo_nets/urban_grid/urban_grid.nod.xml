<?xml version="1.0" encoding="UTF-8"?>
<!-- urban_grid: 4x4 grid of signalised intersections J<col><row> at x=150*col, y=150*row (block 150 m),
     plus 100 m approach stubs ending in fringe nodes W<row>, E<row>, S<col>, N<col>.
     Arterials (2 lanes per direction): row 1 (y=150, W1..E1) and column 2 (x=300, S2..N2). -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="J00" x="0.00" y="0.00" type="traffic_light" tlType="static"/>
    <node id="J10" x="150.00" y="0.00" type="traffic_light" tlType="static"/>
    <node id="J20" x="300.00" y="0.00" type="traffic_light" tlType="static"/>
    <node id="J30" x="450.00" y="0.00" type="traffic_light" tlType="static"/>
    <node id="J01" x="0.00" y="150.00" type="traffic_light" tlType="static"/>
    <node id="J11" x="150.00" y="150.00" type="traffic_light" tlType="static"/>
    <node id="J21" x="300.00" y="150.00" type="traffic_light" tlType="static"/>
    <node id="J31" x="450.00" y="150.00" type="traffic_light" tlType="static"/>
    <node id="J02" x="0.00" y="300.00" type="traffic_light" tlType="static"/>
    <node id="J12" x="150.00" y="300.00" type="traffic_light" tlType="static"/>
    <node id="J22" x="300.00" y="300.00" type="traffic_light" tlType="static"/>
    <node id="J32" x="450.00" y="300.00" type="traffic_light" tlType="static"/>
    <node id="J03" x="0.00" y="450.00" type="traffic_light" tlType="static"/>
    <node id="J13" x="150.00" y="450.00" type="traffic_light" tlType="static"/>
    <node id="J23" x="300.00" y="450.00" type="traffic_light" tlType="static"/>
    <node id="J33" x="450.00" y="450.00" type="traffic_light" tlType="static"/>
    <node id="W0" x="-100.00" y="0.00" type="dead_end"/>
    <node id="E0" x="550.00" y="0.00" type="dead_end"/>
    <node id="W1" x="-100.00" y="150.00" type="dead_end"/>
    <node id="E1" x="550.00" y="150.00" type="dead_end"/>
    <node id="W2" x="-100.00" y="300.00" type="dead_end"/>
    <node id="E2" x="550.00" y="300.00" type="dead_end"/>
    <node id="W3" x="-100.00" y="450.00" type="dead_end"/>
    <node id="E3" x="550.00" y="450.00" type="dead_end"/>
    <node id="S0" x="0.00" y="-100.00" type="dead_end"/>
    <node id="N0" x="0.00" y="550.00" type="dead_end"/>
    <node id="S1" x="150.00" y="-100.00" type="dead_end"/>
    <node id="N1" x="150.00" y="550.00" type="dead_end"/>
    <node id="S2" x="300.00" y="-100.00" type="dead_end"/>
    <node id="N2" x="300.00" y="550.00" type="dead_end"/>
    <node id="S3" x="450.00" y="-100.00" type="dead_end"/>
    <node id="N3" x="450.00" y="550.00" type="dead_end"/>
</nodes>
