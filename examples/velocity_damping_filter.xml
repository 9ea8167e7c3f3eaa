<?xml version="1.0"?>
<!-- A velocity-damping filter as local suspension dampers use: a
     differentiator (a zero at DC) rolled off by two poles at 30 Hz, so the
     filter acts as G(s) ≈ k·s around the 1 Hz pendulum modes and does not
     inject sensor noise above a few tens of Hz. Driven by a 1 Hz sine, its
     output leads the input by nearly 90°. -->
<diagram name="velocity_damping_filter" rate="16384" duration="5">
  <param name="k" value="1"/>
  <block name="drive" type="Sine">
    <param name="frequency" value="1"/>
  </block>
  <block name="damp" type="Filter">
    <param name="zeros" value="0"/>
    <param name="poles" value="30 30"/>
    <param name="gain" value="k"/>
  </block>
  <connect from="drive.out" to="damp.in"/>
  <probe name="drive" signal="drive.out" every="16"/>
  <probe name="velocity" signal="damp.out" every="16"/>
</diagram>
