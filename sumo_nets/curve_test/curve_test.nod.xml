<?xml version="1.0" encoding="UTF-8"?>
<!-- curve_test: single-lane one-way road: 100 m east, 90 deg left curve (radius 30 m), 100 m north. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="start" x="0.00" y="0.00" type="dead_end"/>
    <node id="end" x="130.00" y="130.00" type="dead_end"/>
</nodes>
