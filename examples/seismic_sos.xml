<?xml version="1.0"?>
<!-- An SOS mirror, pitch and yaw damped by its local controller, driven at
     its suspension point by ground motion following Peterson's New Low
     Noise Model. Compare the spectra with
       e2esim run examples/seismic_sos.xml -o seismic.csv
       (each [NAME VALUE] below is the option NAME VALUE with two dashes before it:
       XML comments cannot hold two dashes in a row)
       e2esim asd seismic.csv -o seismic_asd.csv [segment 65536]
       e2esim plot seismic_asd.csv -o seismic_asd.png
     Below the pendulum modes the mirror follows the ground; above them it
     is isolated as 1/f² (the position transfer function of eq. 59). -->
<diagram name="seismic_sos" rate="1024" duration="1200">
  <include file="suspension.xml"/>
  <block name="ground" type="SeismicNoise">
    <param name="model" value="NLNM"/>
    <param name="seed" value="1"/>
  </block>
  <block name="sus" type="SuspensionSOS"/>
  <connect from="ground.out" to="sus.x_sp"/>
  <probe name="ground" signal="ground.out" every="4"/>
  <probe name="x" signal="sus.x" every="4"/>
  <probe name="pitch" signal="sus.pitch" every="4"/>
</diagram>
