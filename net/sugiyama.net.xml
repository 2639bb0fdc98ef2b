<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 12:28:14 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="sugiyama.nod.xml"/>
        <edge-files value="sugiyama.edg.xml"/>
    </input>

    <output>
        <output-file value="sugiyama.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="1.82,0.00,72.61,74.43" origBoundary="1.82,0.00,72.61,74.43" projParameter="!"/>

    <edge id="e0" from="n0" to="n1" priority="-1" length="23.00">
        <lane id="e0_0" index="0" speed="15.00" length="23.00" width="1.00" shape="37.36,73.85 58.63,66.94"/>
    </edge>
    <edge id="e1" from="n1" to="n2" priority="-1" length="23.00">
        <lane id="e1_0" index="0" speed="15.00" length="23.00" width="1.00" shape="58.88,66.76 72.01,48.68"/>
    </edge>
    <edge id="e2" from="n2" to="n3" priority="-1" length="23.00">
        <lane id="e2_0" index="0" speed="15.00" length="23.00" width="1.00" shape="72.11,48.39 72.11,26.04"/>
    </edge>
    <edge id="e3" from="n3" to="n4" priority="-1" length="23.00">
        <lane id="e3_0" index="0" speed="15.00" length="23.00" width="1.00" shape="72.01,25.74 58.88,7.67"/>
    </edge>
    <edge id="e4" from="n4" to="n5" priority="-1" length="23.00">
        <lane id="e4_0" index="0" speed="15.00" length="23.00" width="1.00" shape="58.63,7.49 37.36,0.58"/>
    </edge>
    <edge id="e5" from="n5" to="n6" priority="-1" length="23.00">
        <lane id="e5_0" index="0" speed="15.00" length="23.00" width="1.00" shape="37.06,0.58 15.80,7.49"/>
    </edge>
    <edge id="e6" from="n6" to="n7" priority="-1" length="23.00">
        <lane id="e6_0" index="0" speed="15.00" length="23.00" width="1.00" shape="15.55,7.67 2.42,25.74"/>
    </edge>
    <edge id="e7" from="n7" to="n8" priority="-1" length="23.00">
        <lane id="e7_0" index="0" speed="15.00" length="23.00" width="1.00" shape="2.32,26.04 2.32,48.39"/>
    </edge>
    <edge id="e8" from="n8" to="n9" priority="-1" length="23.00">
        <lane id="e8_0" index="0" speed="15.00" length="23.00" width="1.00" shape="2.42,48.68 15.55,66.76"/>
    </edge>
    <edge id="e9" from="n9" to="n0" priority="-1" length="23.00">
        <lane id="e9_0" index="0" speed="15.00" length="23.00" width="1.00" shape="15.80,66.94 37.06,73.85"/>
    </edge>

    <junction id="n0" type="priority" x="37.21" y="74.43" incLanes="e9_0" intLanes="" shape="37.52,74.33 37.21,73.38 36.90,74.33">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n1" type="priority" x="59.09" y="67.32" incLanes="e0_0" intLanes="" shape="59.28,67.06 58.47,66.47 58.78,67.42">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n2" type="priority" x="72.61" y="48.71" incLanes="e1_0" intLanes="" shape="72.61,48.39 71.61,48.39 72.42,48.97">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n3" type="priority" x="72.61" y="25.71" incLanes="e2_0" intLanes="" shape="71.61,26.04 72.61,26.04 72.42,25.45">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n4" type="priority" x="59.09" y="7.11" incLanes="e3_0" intLanes="" shape="58.47,7.96 59.28,7.37 58.78,7.01">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n5" type="priority" x="37.21" y="0.00" incLanes="e4_0" intLanes="" shape="37.21,1.05 37.52,0.10 36.90,0.10">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n6" type="priority" x="15.34" y="7.11" incLanes="e5_0" intLanes="" shape="15.96,7.96 15.65,7.01 15.15,7.37">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n7" type="priority" x="1.82" y="25.71" incLanes="e6_0" intLanes="" shape="1.82,26.04 2.82,26.04 2.01,25.45">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n8" type="priority" x="1.82" y="48.71" incLanes="e7_0" intLanes="" shape="2.01,48.97 2.82,48.39 1.82,48.39">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="n9" type="priority" x="15.34" y="67.32" incLanes="e8_0" intLanes="" shape="15.65,67.42 15.96,66.47 15.15,67.06">
        <request index="0" response="0" foes="0"/>
    </junction>

    <connection from="e0" to="e1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e1" to="e2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e2" to="e3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e3" to="e4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e4" to="e5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e5" to="e6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e6" to="e7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e7" to="e8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e8" to="e9" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="e9" to="e0" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
