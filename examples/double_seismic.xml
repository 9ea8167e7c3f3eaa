<?xml version="1.0"?>
<!-- A double suspension (the quadruple's lower two stages), its top mass damped by
     digital OSEM filters, driven at its suspension point by ground motion
     following Peterson's New Low Noise Model (boxes/multistage.xml,
     docs/suspensions.md). The chain of 2 bodies is one continuous system:
       e2esim check examples/double_seismic.xml         # the continuous group
       e2esim modes examples/double_seismic.xml         # modes and their Qs
       (each [NAME VALUE] below is the option NAME VALUE with two dashes before it:
       XML comments cannot hold two dashes in a row)
       e2esim tf    examples/double_seismic.xml [in sus.x_sp, out sus.x_tm, fmin 0.1, fmax 50]
       e2esim run   examples/double_seismic.xml -o double.h5
       e2esim asd   double.h5 -o double_asd.csv
     Above its modes the test mass is isolated as f^-4 (the tf's slope). -->
<diagram name="double_seismic" rate="2048" duration="256">
  <include file="multistage.xml"/>
  <block name="ground" type="SeismicNoise">
    <param name="model" value="NLNM"/>
    <param name="seed" value="1"/>
  </block>
  <block name="sus" type="DoubleSuspension"/>
  <connect from="ground.out" to="sus.x_sp"/>
  <probe name="ground" signal="ground.out" every="8"/>
  <probe name="x_top" signal="sus.x_top" every="8"/>
  <probe name="x_tm" signal="sus.x_tm" every="8"/>
  <probe name="pitch_tm" signal="sus.pitch_tm" every="8"/>
</diagram>
