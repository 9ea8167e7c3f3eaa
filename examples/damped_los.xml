<?xml version="1.0"?>
<!-- The damped motion of §7.2 (Figure 12 of the seed document): a Large
     Optics Suspension mirror released away from equilibrium, with pitch and
     yaw damped close to critical by velocity damping through the OSEM
     sensors, input matrix, controller, output matrix and coils, and the
     position left undamped (G1 = 0). Yaw dies out in a second; pitch is
     damped but stays excited through the position–pitch coupling, and the
     position itself decays slowly, damped only through that coupling. -->
<diagram name="damped_los" rate="16384" duration="60">
  <include file="suspension.xml"/>
  <block name="sus" type="SuspensionLOS">
    <param name="x0" value="1e-5"/>
    <param name="pitch0" value="2e-5"/>
    <param name="yaw0" value="2e-5"/>
  </block>
  <probe name="x" signal="sus.x" every="128"/>
  <probe name="pitch" signal="sus.pitch" every="128"/>
  <probe name="yaw" signal="sus.yaw" every="128"/>
  <probe name="m1" signal="sus.m1" every="128"/>
  <probe name="m2" signal="sus.m2" every="128"/>
  <probe name="m3" signal="sus.m3" every="128"/>
  <probe name="m4" signal="sus.m4" every="128"/>
</diagram>
