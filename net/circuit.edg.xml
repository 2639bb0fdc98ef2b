<?xml version="1.0" encoding="UTF-8"?>
<!-- One-way, single-lane main lane, clockwise; each side exactly 30.00 m so the loop is 120.00 m.
     The speed limit sits above the robots' 2.1 m/s so the road never caps the control law. -->
<edges>
    <edge id="top"    from="NW" to="NE" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="right"  from="NE" to="SE" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="bottom" from="SE" to="SW" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
    <edge id="left"   from="SW" to="NW" numLanes="1" width="1.00" speed="5.00" length="30.00"/>
</edges>
