<?xml version="1.0"?>
<!-- The SOS mirror alone, lightly damped (Q of a few thousand), for the
     analyses that reproduce the seed document:
       (each [NAME VALUE] below is the option NAME VALUE with two dashes before it:
       XML comments cannot hold two dashes in a row)
       e2esim modes examples/mirror_sos.xml [normalize mirror.x]   (Tables 3-4, eq. 54)
       e2esim tf examples/mirror_sos.xml [in mirror.x_sp, out mirror.x]      (Figure 7)
       e2esim tf examples/mirror_sos.xml [in mirror.x_sp, out mirror.pitch]  (Figure 8) -->
<diagram name="mirror_sos" rate="16384" duration="60">
  <block name="mirror" type="RigidBody">
    <param name="preset" value="SOS"/>
    <param name="gamma_x" value="1e-3"/>
    <param name="gamma_pitch" value="1e-3"/>
    <param name="gamma_yaw" value="1e-3"/>
    <param name="pitch0" value="1e-6"/>
  </block>
  <probe name="x" signal="mirror.x" every="64"/>
  <probe name="pitch" signal="mirror.pitch" every="64"/>
</diagram>
