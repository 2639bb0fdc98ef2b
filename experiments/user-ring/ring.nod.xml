<?xml version="1.0" encoding="UTF-8"?>
<!-- A user's ring: five unequal one-lane edges (100, 60, 67.08, 56.57, 50 m) built by
     netconvert, internal links on (its default), junction lanes at the edges' speed:
     netconvert -c ring.netccfg (scripts/make-networks) -->
<nodes>
  <node id="a" x="0" y="0"/>
  <node id="b" x="100" y="0"/>
  <node id="c" x="100" y="60"/>
  <node id="d" x="40" y="90"/>
  <node id="e" x="0" y="50"/>
</nodes>
