<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 11:05:37 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="plant.nod.xml"/>
        <edge-files value="plant.edg.xml"/>
    </input>

    <output>
        <output-file value="plant.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-internal-links value="true"/>
        <no-turnarounds value="true"/>
        <junctions.corner-detail value="0"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-5.00,-5.00,35.00,30.00" origBoundary="-5.00,-5.00,35.00,30.00" projParameter="!"/>

    <edge id="bottom" from="SE" to="SW" priority="-1" length="30.00">
        <lane id="bottom_0" index="0" speed="5.00" length="30.00" width="1.00" shape="25.00,0.50 5.00,0.50"/>
    </edge>
    <edge id="left" from="SW" to="NW" priority="-1" length="30.00">
        <lane id="left_0" index="0" speed="5.00" length="30.00" width="1.00" shape="0.50,5.00 0.50,25.00"/>
    </edge>
    <edge id="link_e_in" from="P_E" to="SE" priority="-1" length="5.00">
        <lane id="link_e_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="32.65,0.50 32.45,0.50"/>
    </edge>
    <edge id="link_e_out" from="SE" to="P_E" priority="-1" length="5.00">
        <lane id="link_e_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="32.35,-0.50 32.55,-0.50"/>
    </edge>
    <edge id="link_ne_in" from="P_NE" to="NE" priority="-1" length="5.00">
        <lane id="link_ne_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="33.18,30.50 32.98,30.50"/>
    </edge>
    <edge id="link_ne_out" from="NE" to="P_NE" priority="-1" length="5.00">
        <lane id="link_ne_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="32.95,29.50 33.15,29.50"/>
    </edge>
    <edge id="link_nw_in" from="P_NW" to="NW" priority="-1" length="5.00">
        <lane id="link_nw_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-2.15,29.50 -1.95,29.50"/>
    </edge>
    <edge id="link_nw_out" from="NW" to="P_NW" priority="-1" length="5.00">
        <lane id="link_nw_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-1.90,30.50 -2.10,30.50"/>
    </edge>
    <edge id="link_s1_in" from="P_S1" to="SE" priority="-1" length="5.00">
        <lane id="link_s1_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="30.50,-2.65 30.50,-2.45"/>
    </edge>
    <edge id="link_s1_out" from="SE" to="P_S1" priority="-1" length="5.00">
        <lane id="link_s1_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="29.50,-2.35 29.50,-2.55"/>
    </edge>
    <edge id="link_s2_in" from="P_S2" to="SW" priority="-1" length="5.00">
        <lane id="link_s2_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="0.50,-2.65 0.50,-2.45"/>
    </edge>
    <edge id="link_s2_out" from="SW" to="P_S2" priority="-1" length="5.00">
        <lane id="link_s2_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-0.50,-2.35 -0.50,-2.55"/>
    </edge>
    <edge id="link_w_in" from="P_W" to="SW" priority="-1" length="5.00">
        <lane id="link_w_in_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-2.65,-0.50 -2.45,-0.50"/>
    </edge>
    <edge id="link_w_out" from="SW" to="P_W" priority="-1" length="5.00">
        <lane id="link_w_out_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-2.35,0.50 -2.55,0.50"/>
    </edge>
    <edge id="pass_bottom" from="P_S1" to="P_S2" priority="-1" length="30.00">
        <lane id="pass_bottom_0" index="0" speed="5.00" length="30.00" width="1.00" shape="25.00,-4.50 5.00,-4.50"/>
    </edge>
    <edge id="pass_bottom_corner" from="P_SE" to="P_S1" priority="-1" length="5.00">
        <lane id="pass_bottom_corner_0" index="0" speed="5.00" length="5.00" width="1.00" shape="34.60,-4.50 34.40,-4.50"/>
    </edge>
    <edge id="pass_left" from="P_W" to="P_NW" priority="-1" length="30.00">
        <lane id="pass_left_0" index="0" speed="5.00" length="30.00" width="1.00" shape="-4.50,5.00 -4.50,25.00"/>
    </edge>
    <edge id="pass_left_corner_a" from="P_S2" to="P_SW" priority="-1" length="5.00">
        <lane id="pass_left_corner_a_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-4.35,-4.50 -4.55,-4.50"/>
    </edge>
    <edge id="pass_left_corner_b" from="P_SW" to="P_W" priority="-1" length="5.00">
        <lane id="pass_left_corner_b_0" index="0" speed="5.00" length="5.00" width="1.00" shape="-4.50,-4.60 -4.50,-4.40"/>
    </edge>
    <edge id="pass_right" from="P_NE" to="P_E" priority="-1" length="30.00">
        <lane id="pass_right_0" index="0" speed="5.00" length="30.00" width="1.00" shape="34.50,26.00 34.50,5.00"/>
    </edge>
    <edge id="pass_right_corner" from="P_E" to="P_SE" priority="-1" length="5.00">
        <lane id="pass_right_corner_0" index="0" speed="5.00" length="5.00" width="1.00" shape="34.50,-4.35 34.50,-4.55"/>
    </edge>
    <edge id="right" from="NE" to="SE" priority="-1" length="30.00">
        <lane id="right_0" index="0" speed="5.00" length="30.00" width="1.00" shape="29.50,25.00 29.50,5.00"/>
    </edge>
    <edge id="top" from="NW" to="NE" priority="-1" length="30.00">
        <lane id="top_0" index="0" speed="5.00" length="30.00" width="1.00" shape="5.00,29.50 25.00,29.50"/>
    </edge>

    <junction id="NE" type="priority" x="30.00" y="30.00" incLanes="link_ne_in_0 top_0" intLanes="" shape="34.00,31.00 34.00,29.00 30.00,25.00 29.00,25.00 25.00,29.00 25.00,30.00">
        <request index="0" response="110" foes="110"/>
        <request index="1" response="000" foes="001"/>
        <request index="2" response="000" foes="001"/>
    </junction>
    <junction id="NW" type="priority" x="0.00" y="30.00" incLanes="left_0 link_nw_in_0" intLanes="" shape="5.00,30.00 5.00,29.00 1.00,25.00 0.00,25.00 -4.00,29.00 -4.00,31.00">
        <request index="0" response="000" foes="100"/>
        <request index="1" response="000" foes="100"/>
        <request index="2" response="011" foes="011"/>
    </junction>
    <junction id="P_E" type="priority" x="35.00" y="0.00" incLanes="pass_right_0 link_e_out_0" intLanes="" shape="34.00,5.00 35.00,5.00 35.00,-5.00 34.00,-5.00 30.00,-1.00 30.00,1.00">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="100" foes="100"/>
        <request index="2" response="000" foes="010"/>
    </junction>
    <junction id="P_NE" type="priority" x="35.00" y="30.00" incLanes="link_ne_out_0" intLanes="" shape="35.00,26.00 34.00,26.00 30.00,30.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="P_NW" type="priority" x="-5.00" y="30.00" incLanes="link_nw_out_0 pass_left_0" intLanes="" shape="0.00,31.00 0.00,29.00 -4.00,25.00 -5.00,25.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="P_S1" type="priority" x="30.00" y="-5.00" incLanes="link_s1_out_0 pass_bottom_corner_0" intLanes="" shape="29.00,0.00 31.00,0.00 35.00,-4.00 35.00,-5.00 25.00,-5.00 25.00,-4.00">
        <request index="0" response="000" foes="100"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="001" foes="001"/>
    </junction>
    <junction id="P_S2" type="priority" x="0.00" y="-5.00" incLanes="link_s2_out_0 pass_bottom_0" intLanes="" shape="-1.00,0.00 1.00,0.00 5.00,-4.00 5.00,-5.00 -5.00,-5.00 -5.00,-4.00">
        <request index="0" response="000" foes="100"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="001" foes="001"/>
    </junction>
    <junction id="P_SE" type="priority" x="35.00" y="-5.00" incLanes="pass_right_corner_0" intLanes="" shape="34.00,-4.00 35.00,-4.00 34.00,-5.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="P_SW" type="priority" x="-5.00" y="-5.00" incLanes="pass_left_corner_a_0" intLanes="" shape="-5.00,-4.00 -4.00,-4.00 -4.00,-5.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="P_W" type="priority" x="-5.00" y="0.00" incLanes="link_w_out_0 pass_left_corner_b_0" intLanes="" shape="-5.00,5.00 -4.00,5.00 0.00,1.00 0.00,-1.00 -4.00,-5.00 -5.00,-5.00">
        <request index="0" response="000" foes="100"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="001" foes="001"/>
    </junction>
    <junction id="SE" type="priority" x="30.00" y="0.00" incLanes="right_0 link_e_in_0 link_s1_in_0" intLanes="" shape="29.00,5.00 30.00,5.00 35.00,1.00 35.00,-1.00 31.00,-5.00 29.00,-5.00 25.00,0.00 25.00,1.00">
        <request index="0" response="0000000" foes="1001000"/>
        <request index="1" response="0000000" foes="1011000"/>
        <request index="2" response="0100000" foes="0111000"/>
        <request index="3" response="1000111" foes="1000111"/>
        <request index="4" response="1000110" foes="1000110"/>
        <request index="5" response="0000000" foes="0000100"/>
        <request index="6" response="0000011" foes="0011011"/>
    </junction>
    <junction id="SW" type="priority" x="0.00" y="0.00" incLanes="bottom_0 link_s2_in_0 link_w_in_0" intLanes="" shape="0.00,5.00 1.00,5.00 5.00,1.00 5.00,0.00 1.00,-5.00 -1.00,-5.00 -5.00,-1.00 -5.00,1.00">
        <request index="0" response="0000000" foes="1001000"/>
        <request index="1" response="0000000" foes="1011000"/>
        <request index="2" response="0100000" foes="0111000"/>
        <request index="3" response="1000111" foes="1000111"/>
        <request index="4" response="1000110" foes="1000110"/>
        <request index="5" response="0000000" foes="0000100"/>
        <request index="6" response="0000011" foes="0011011"/>
    </junction>

    <connection from="bottom" to="left" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="bottom" to="link_w_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="bottom" to="link_s2_out" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="left" to="top" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="left" to="link_nw_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from="link_e_in" to="bottom" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="link_e_in" to="link_s1_out" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="link_e_out" to="pass_right_corner" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_ne_in" to="right" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="link_ne_out" to="pass_right" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_nw_in" to="top" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="link_s1_in" to="link_e_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_s1_in" to="bottom" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="link_s1_out" to="pass_bottom" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_s2_in" to="left" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="link_s2_in" to="link_w_out" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="link_s2_out" to="pass_left_corner_a" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_w_in" to="link_s2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="link_w_in" to="left" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="link_w_out" to="pass_left" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_bottom" to="link_s2_in" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_bottom" to="pass_left_corner_a" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="pass_bottom_corner" to="link_s1_in" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_bottom_corner" to="pass_bottom" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="pass_left" to="link_nw_in" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_left_corner_a" to="pass_left_corner_b" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_left_corner_b" to="link_w_in" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_left_corner_b" to="pass_left" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="pass_right" to="link_e_in" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="pass_right" to="pass_right_corner" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from="pass_right_corner" to="pass_bottom_corner" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="right" to="bottom" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="right" to="link_s1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="right" to="link_e_out" fromLane="0" toLane="0" dir="l" state="m"/>
    <connection from="top" to="right" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="top" to="link_ne_out" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
