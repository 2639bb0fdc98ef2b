<?xml version="1.0" encoding="UTF-8"?>
<!-- Plant lanes with their exact lengths (paper IV-A): main lane 30 m a side, one-way
     clockwise; passing lane one-way, 35 m beside the right side, 40 m beside the bottom,
     35 m beside the left; intermediate lanes 5.0 m, two-way (one edge each way). -->
<edges>
    <!-- main lane -->
    <edge id="top"    from="NW" to="NE" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="right"  from="NE" to="SE" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="bottom" from="SE" to="SW" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="left"   from="SW" to="NW" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <!-- passing lane: right 30 + 5, bottom 5 + 30 + 5, left 5 + 30 -->
    <edge id="pass_right"         from="P_NE" to="P_E"  numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="pass_right_corner"  from="P_E"  to="P_SE" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="pass_bottom_corner" from="P_SE" to="P_S1" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="pass_bottom"        from="P_S1" to="P_S2" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="pass_left_corner_a" from="P_S2" to="P_SW" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="pass_left_corner_b" from="P_SW" to="P_W"  numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="pass_left"          from="P_W"  to="P_NW" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <!-- intermediate lanes, both directions; "out" leaves the main lane -->
    <edge id="link_ne_out"        from="NE"   to="P_NE" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_ne_in"         from="P_NE" to="NE"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_e_out"         from="SE"   to="P_E"  numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_e_in"          from="P_E"  to="SE"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_s1_out"        from="SE"   to="P_S1" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_s1_in"         from="P_S1" to="SE"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_s2_out"        from="SW"   to="P_S2" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_s2_in"         from="P_S2" to="SW"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_w_out"         from="SW"   to="P_W"  numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_w_in"          from="P_W"  to="SW"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_nw_out"        from="NW"   to="P_NW" numLanes="1" width="1.00" speed="5.00" length="5.00"/>
    <edge id="link_nw_in"         from="P_NW" to="NW"   numLanes="1" width="1.00" speed="5.00" length="5.00"/>
</edges>
