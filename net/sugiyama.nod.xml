<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by scripts/make-ring: 10 nodes of a 230.0 m ring. -->
<nodes>
    <node id="n0" x="37.21" y="74.43" type="priority"/>
    <node id="n1" x="59.09" y="67.32" type="priority"/>
    <node id="n2" x="72.61" y="48.71" type="priority"/>
    <node id="n3" x="72.61" y="25.71" type="priority"/>
    <node id="n4" x="59.09" y="7.11" type="priority"/>
    <node id="n5" x="37.21" y="0.00" type="priority"/>
    <node id="n6" x="15.34" y="7.11" type="priority"/>
    <node id="n7" x="1.82" y="25.71" type="priority"/>
    <node id="n8" x="1.82" y="48.71" type="priority"/>
    <node id="n9" x="15.34" y="67.32" type="priority"/>
</nodes>
