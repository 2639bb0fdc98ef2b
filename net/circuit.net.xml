<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 11:05:37 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="circuit.nod.xml"/>
        <edge-files value="circuit.edg.xml"/>
    </input>

    <output>
        <output-file value="circuit.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,30.00,30.00" origBoundary="0.00,0.00,30.00,30.00" projParameter="!"/>

    <edge id="bottom" from="SE" to="SW" priority="-1" length="30.00">
        <lane id="bottom_0" index="0" speed="5.00" length="30.00" width="1.00" shape="29.00,0.50 1.00,0.50"/>
    </edge>
    <edge id="left" from="SW" to="NW" priority="-1" length="30.00">
        <lane id="left_0" index="0" speed="5.00" length="30.00" width="1.00" shape="0.50,1.00 0.50,29.00"/>
    </edge>
    <edge id="right" from="NE" to="SE" priority="-1" length="30.00">
        <lane id="right_0" index="0" speed="5.00" length="30.00" width="1.00" shape="29.50,29.00 29.50,1.00"/>
    </edge>
    <edge id="top" from="NW" to="NE" priority="-1" length="30.00">
        <lane id="top_0" index="0" speed="5.00" length="30.00" width="1.00" shape="1.00,29.50 29.00,29.50"/>
    </edge>

    <junction id="NE" type="priority" x="30.00" y="30.00" incLanes="top_0" intLanes="" shape="30.00,29.00 29.00,29.00 29.00,30.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="NW" type="priority" x="0.00" y="30.00" incLanes="left_0" intLanes="" shape="1.00,30.00 1.00,29.00 0.00,29.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="SE" type="priority" x="30.00" y="0.00" incLanes="right_0" intLanes="" shape="29.00,1.00 30.00,1.00 29.00,0.00">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="SW" type="priority" x="0.00" y="0.00" incLanes="bottom_0" intLanes="" shape="0.00,1.00 1.00,1.00 1.00,0.00">
        <request index="0" response="0" foes="0"/>
    </junction>

    <connection from="bottom" to="left" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="left" to="top" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="right" to="bottom" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from="top" to="right" fromLane="0" toLane="0" dir="r" state="M"/>

</net>
