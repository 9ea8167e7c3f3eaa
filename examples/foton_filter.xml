<?xml version="1.0"?>
<!-- A CDS filter module read from a foton file: FM1 (1 Hz low-pass) and
     FM2 (velocity: a zero at DC and a pole at 10 Hz) engaged, as in a
     suspension damping bank. Driven by a 0.5 Hz sine. -->
<diagram name="foton_filter" rate="16384" duration="10">
  <block name="drive" type="Sine">
    <param name="frequency" value="0.5"/>
  </block>
  <block name="bank" type="FilterBank">
    <param name="foton" value="filters/SUS_ETMX.txt"/>
    <param name="module" value="SUS_ETMX_PIT"/>
    <param name="sections" value="1 2"/>
    <param name="gain" value="-2"/>
    <param name="limit" value="100"/>
  </block>
  <connect from="drive.out" to="bank.in"/>
  <probe name="drive" signal="drive.out" every="64"/>
  <probe name="damping" signal="bank.out" every="64"/>
</diagram>
