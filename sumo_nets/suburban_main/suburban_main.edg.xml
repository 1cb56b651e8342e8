<?xml version="1.0" encoding="UTF-8"?>
<!-- suburban_main edges. eb* = eastbound (ego direction W -> E), wb* = westbound.
     Lane ids: <edge>_0 = parking lane, <edge>_1 = driving lane (see suburban_main.typ.xml).
     Lateral layout of the main street (edge line y=0 = centre line):
       westbound: parking lane centre y=+4.60 (y in [3.5, 5.7]), driving lane centre y=+1.75
       eastbound: driving lane centre y=-1.75, parking lane centre y=-4.60 (y in [-5.7, -3.5]) -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="eb1" from="W"  to="J1" type="main"/>
    <edge id="eb2" from="J1" to="J2" type="main"/>
    <edge id="eb3" from="J2" to="E"  type="main"/>
    <edge id="wb3" from="E"  to="J2" type="main"/>
    <edge id="wb2" from="J2" to="J1" type="main"/>
    <edge id="wb1" from="J1" to="W"  type="main"/>

    <edge id="s_in"  from="S1" to="J1" type="side"/>
    <edge id="s_out" from="J1" to="S1" type="side"/>
    <edge id="n_in"  from="N2" to="J2" type="side"/>
    <edge id="n_out" from="J2" to="N2" type="side"/>
</edges>
