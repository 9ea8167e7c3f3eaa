<?xml version="1.0"?>
<!-- The diagram built step by step in docs/guide.md: an SOS mirror released
     1 µrad off in pitch, its pitch velocity-damped through a filter and a
     gain that push back on it with a torque. -->
<diagram name="first" rate="2048" duration="30">
  <param name="Q" value="300"/>
  <param name="f_pitch" value="0.77"/>
  <param name="I" value="0.24*(3*0.038^2 + 0.025^2)/12"/>   <!-- eq. (2), kg·m² -->
  <param name="g_pitch" value="2*2*pi*f_pitch"/>           <!-- 1/s, about critical -->
  <block name="mirror" type="RigidBody">
    <param name="preset" value="SOS"/>
    <param name="pitch0" value="1e-6"/>
    <param name="gamma_pitch" value="2*pi*f_pitch/Q"/>
  </block>
  <block name="damper" type="Filter">
    <!-- G(s) ≈ s below two 30 Hz poles: velocity damping -->
    <param name="design" value='zpk([0],[30;30],6.283185307179586,"n")'/>
  </block>
  <block name="gain" type="Gain"><param name="k" value="-I*g_pitch"/></block>
  <connect from="mirror.pitch" to="damper.in"/>
  <connect from="damper.out" to="gain.in"/>
  <connect from="gain.out" to="mirror.tau_pitch"/>
  <probe name="pitch" signal="mirror.pitch" every="16"/>
  <probe name="x" signal="mirror.x" every="16"/>
</diagram>
