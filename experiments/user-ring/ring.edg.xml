<?xml version="1.0" encoding="UTF-8"?>
<!-- A user's ring: five unequal one-lane edges (100, 60, 67.08, 56.57, 50 m) built by
     netconvert, internal links on (its default), junction lanes at the edges' speed:
     netconvert -c ring.netccfg (scripts/make-networks) -->
<edges>
  <edge id="ab" from="a" to="b" numLanes="1" speed="13.9"/>
  <edge id="bc" from="b" to="c" numLanes="1" speed="13.9"/>
  <edge id="cd" from="c" to="d" numLanes="1" speed="13.9"/>
  <edge id="de" from="d" to="e" numLanes="1" speed="13.9"/>
  <edge id="ea" from="e" to="a" numLanes="1" speed="13.9"/>
</edges>
