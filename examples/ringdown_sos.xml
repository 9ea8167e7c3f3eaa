<?xml version="1.0"?>
<!-- Free ring-down of the Small Optics Suspension mirror from an initial
     offset in position, pitch and yaw (no damping, no control). Position
     and pitch beat at the two planar eigen-frequencies (0.768 and 1.004 Hz);
     yaw rings alone at ω_φ (0.854 Hz). -->
<diagram name="ringdown_sos" rate="16384" duration="60">
  <block name="mirror" type="RigidBody">
    <param name="preset" value="SOS"/>
    <param name="x0" value="1e-6"/>
    <param name="pitch0" value="1e-6"/>
    <param name="yaw0" value="1e-6"/>
  </block>
  <probe name="x" signal="mirror.x" every="64"/>
  <probe name="pitch" signal="mirror.pitch" every="64"/>
  <probe name="yaw" signal="mirror.yaw" every="64"/>
</diagram>
