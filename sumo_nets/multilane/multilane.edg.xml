<?xml version="1.0" encoding="UTF-8"?>
<!-- multilane edges.  Motorway lanes 3.75 m, 27.8 m/s.  spreadType="right": the edge line y=0 is the
     left (median-side) border, lanes are laid out to its right, so the 4-lane merge section lines up with
     the 3-lane sections (lane centres y = -1.875 (left), -5.625, -9.375 (right), -13.125 (acceleration lane)).
     Trucks (vClass truck) are banned from the leftmost lane of every motorway section.
     The ramp (22.22 m/s, one 3.75 m lane, spreadType="center") is a parabola whose end point and tangent
     match the acceleration lane centre at B, so the merge is smooth. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="mw_in" from="A" to="B" priority="10" numLanes="3" speed="27.80" width="3.75" spreadType="right">
        <lane index="2" disallow="truck pedestrian bicycle"/>
    </edge>
    <edge id="mw_merge" from="B" to="C" priority="10" numLanes="4" speed="27.80" width="3.75" spreadType="right">
        <lane index="3" disallow="truck pedestrian bicycle"/>
    </edge>
    <edge id="mw_main" from="C" to="D1" priority="10" numLanes="3" speed="27.80" width="3.75" spreadType="right">
        <lane index="2" disallow="truck pedestrian bicycle"/>
    </edge>
    <edge id="mw_exit" from="D1" to="D" priority="10" numLanes="3" speed="27.80" width="3.75" spreadType="right">
        <lane index="2" disallow="truck pedestrian bicycle"/>
    </edge>
    <edge id="ramp" from="R" to="B" priority="5" numLanes="1" speed="22.22" width="3.75" spreadType="center"
          shape="250.00,-70.12 275.00,-62.27 300.00,-55.00 325.00,-48.31 350.00,-42.21 375.00,-36.68 400.00,-31.74 425.00,-27.38 450.00,-23.59 475.00,-20.40 500.00,-17.78 525.00,-15.74 550.00,-14.29 575.00,-13.42 600.00,-13.12"/>
</edges>
