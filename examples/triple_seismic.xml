<?xml version="1.0"?>
<!-- A triple suspension (the quadruple's lower three stages), its top mass damped by
     digital OSEM filters, driven at its suspension point by ground motion
     following Peterson's New Low Noise Model (boxes/multistage.xml,
     docs/suspensions.md). The chain of 3 bodies is one continuous system:
       e2esim check examples/triple_seismic.xml         # the continuous group
       e2esim modes examples/triple_seismic.xml         # modes and their Qs
       (each [NAME VALUE] below is the option NAME VALUE with two dashes before it:
       XML comments cannot hold two dashes in a row)
       e2esim tf    examples/triple_seismic.xml [in sus.x_sp, out sus.x_tm, fmin 0.1, fmax 50]
       e2esim run   examples/triple_seismic.xml -o triple.h5
       e2esim asd   triple.h5 -o triple_asd.csv
     Above its modes the test mass is isolated as f^-6 (the tf's slope). -->
<diagram name="triple_seismic" rate="2048" duration="256">
  <include file="multistage.xml"/>
  <block name="ground" type="SeismicNoise">
    <param name="model" value="NLNM"/>
    <param name="seed" value="1"/>
  </block>
  <block name="sus" type="TripleSuspension"/>
  <connect from="ground.out" to="sus.x_sp"/>
  <probe name="ground" signal="ground.out" every="8"/>
  <probe name="x_top" signal="sus.x_top" every="8"/>
  <probe name="x_tm" signal="sus.x_tm" every="8"/>
  <probe name="pitch_tm" signal="sus.pitch_tm" every="8"/>
</diagram>
