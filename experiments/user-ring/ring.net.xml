<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17 21:50:38 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="ring.nod.xml"/>
        <edge-files value="ring.edg.xml"/>
    </input>

    <output>
        <output-file value="ring.net.xml"/>
    </output>

    <junctions>
        <junctions.limit-turn-speed value="-1"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,100.00,90.00" origBoundary="0.00,0.00,100.00,90.00" projParameter="!"/>

    <edge id=":a_0" function="internal">
        <lane id=":a_0_0" index="0" speed="13.90" length="2.58" shape="-1.60,0.00 -1.50,-0.70 -1.20,-1.20 -0.70,-1.50 0.00,-1.60"/>
    </edge>
    <edge id=":b_0" function="internal">
        <lane id=":b_0_0" index="0" speed="13.90" length="2.58" shape="100.00,-1.60 100.70,-1.50 101.20,-1.20 101.50,-0.70 101.60,0.00"/>
    </edge>
    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" speed="13.90" length="1.78" shape="101.60,60.00 101.54,60.46 101.38,60.85 101.10,61.18 100.72,61.43"/>
    </edge>
    <edge id=":d_0" function="internal">
        <lane id=":d_0_0" index="0" speed="13.90" length="2.01" shape="40.72,91.43 40.21,91.61 39.74,91.61 39.29,91.46 38.87,91.13"/>
    </edge>
    <edge id=":e_0" function="internal">
        <lane id=":e_0_0" index="0" speed="13.90" length="1.26" shape="-1.13,51.13 -1.34,50.88 -1.48,50.61 -1.57,50.32 -1.60,50.00"/>
    </edge>

    <edge id="ab" from="a" to="b" priority="-1">
        <lane id="ab_0" index="0" speed="13.90" length="100.00" shape="0.00,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="bc" from="b" to="c" priority="-1">
        <lane id="bc_0" index="0" speed="13.90" length="60.00" shape="101.60,0.00 101.60,60.00"/>
    </edge>
    <edge id="cd" from="c" to="d" priority="-1">
        <lane id="cd_0" index="0" speed="13.90" length="67.08" shape="100.72,61.43 40.72,91.43"/>
    </edge>
    <edge id="de" from="d" to="e" priority="-1">
        <lane id="de_0" index="0" speed="13.90" length="56.57" shape="38.87,91.13 -1.13,51.13"/>
    </edge>
    <edge id="ea" from="e" to="a" priority="-1">
        <lane id="ea_0" index="0" speed="13.90" length="50.00" shape="-1.60,50.00 -1.60,0.00"/>
    </edge>

    <junction id="a" type="priority" x="0.00" y="0.00" incLanes="ea_0" intLanes=":a_0_0" shape="-3.20,0.00 0.00,0.00 0.00,-3.20 -1.78,-2.84 -2.40,-2.40 -2.84,-1.78 -3.11,-0.98">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="b" type="priority" x="100.00" y="0.00" incLanes="ab_0" intLanes=":b_0_0" shape="100.00,0.00 103.20,0.00 102.84,-1.78 102.40,-2.40 101.78,-2.84 100.98,-3.11 100.00,-3.20">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="c" type="priority" x="100.00" y="60.00" incLanes="bc_0" intLanes=":c_0_0" shape="103.20,60.00 100.00,60.00 101.43,62.86 102.41,62.15 102.76,61.70 103.00,61.20 103.15,60.63">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="d" type="priority" x="40.00" y="90.00" incLanes="cd_0" intLanes=":d_0_0" shape="41.43,92.86 40.00,90.00 37.74,92.26 38.87,93.05 39.48,93.23 40.10,93.25 40.76,93.13">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="e" type="priority" x="0.00" y="50.00" incLanes="de_0" intLanes=":e_0_0" shape="-2.26,52.26 0.00,50.00 -3.20,50.00 -3.10,50.84 -2.97,51.23 -2.78,51.59 -2.55,51.94">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>

    <connection from="ab" to="bc" fromLane="0" toLane="0" via=":b_0_0" dir="l" state="M"/>
    <connection from="bc" to="cd" fromLane="0" toLane="0" via=":c_0_0" dir="l" state="M"/>
    <connection from="cd" to="de" fromLane="0" toLane="0" via=":d_0_0" dir="l" state="M"/>
    <connection from="de" to="ea" fromLane="0" toLane="0" via=":e_0_0" dir="l" state="M"/>
    <connection from="ea" to="ab" fromLane="0" toLane="0" via=":a_0_0" dir="l" state="M"/>

    <connection from=":a_0" to="ab" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":b_0" to="bc" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":c_0" to="cd" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":d_0" to="de" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":e_0" to="ea" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
