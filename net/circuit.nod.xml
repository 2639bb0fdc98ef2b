<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's circuit (IV-A): a 30 m square, corners clockwise from the north-west. -->
<nodes>
    <node id="NW" x="0.00"  y="30.00" type="priority"/>
    <node id="NE" x="30.00" y="30.00" type="priority"/>
    <node id="SE" x="30.00" y="0.00"  type="priority"/>
    <node id="SW" x="0.00"  y="0.00"  type="priority"/>
</nodes>
