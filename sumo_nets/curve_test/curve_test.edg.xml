<?xml version="1.0" encoding="UTF-8"?>
<!-- curve_test: one edge, one lane (3.5 m, 13.89 m/s). spreadType="center": the lane centre line IS the
     given shape: straight (0,0)-(100,0), circular arc centre (100,30) radius 30 m from -90 to 0 deg
     (points every 3 deg, chord error < 1 cm), straight (130,30)-(130,130).
     Lane length = 100 + 15*pi + 100 = 247.12 m; curvature 1/30 on lane positions [100, 147.12]. -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="curve" from="start" to="end" priority="1" numLanes="1" speed="13.89" width="3.50" spreadType="center"
          shape="0.000,0.000 100.000,0.000 101.570,0.041 103.136,0.164 104.693,0.369 106.237,0.656 107.765,1.022 109.271,1.468 110.751,1.993 112.202,2.594 113.620,3.270 115.000,4.019 116.339,4.840 117.634,5.729 118.880,6.686 120.074,7.706 121.213,8.787 122.294,9.926 123.314,11.120 124.271,12.366 125.160,13.661 125.981,15.000 126.730,16.380 127.406,17.798 128.007,19.249 128.532,20.729 128.978,22.235 129.344,23.763 129.631,25.307 129.836,26.864 129.959,28.430 130.000,30.000 130.000,130.000"/>
</edges>
