<?xml version="1.0"?>
<!-- An SOS mirror driven at its suspension point by 1 µm of motion at
     0.9 Hz, between the two planar eigen-frequencies, with pitch and yaw
     damped by the local controller. -->
<diagram name="driven_sos" rate="16384" duration="60">
  <include file="suspension.xml"/>
  <param name="f_drive" value="0.9"/>
  <block name="ground" type="Sine">
    <param name="amplitude" value="1e-6"/>
    <param name="frequency" value="f_drive"/>
  </block>
  <block name="sus" type="SuspensionSOS"/>
  <connect from="ground.out" to="sus.x_sp"/>
  <probe name="x_sp" signal="ground.out" every="64"/>
  <probe name="x" signal="sus.x" every="64"/>
  <probe name="pitch" signal="sus.pitch" every="64"/>
</diagram>
