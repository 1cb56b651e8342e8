<?xml version="1.0" encoding="UTF-8"?>
<!-- straight_test: 400 m straight road along +x (west -> east), for unit/integration tests. -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="W" x="0.00" y="0.00" type="dead_end"/>
    <node id="E" x="400.00" y="0.00" type="dead_end"/>
</nodes>
