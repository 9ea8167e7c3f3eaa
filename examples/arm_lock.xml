<?xml version="1.0"?>
<!-- Lock acquisition of a LIGO-like 4 km arm (finesse about 200) from free
     swinging on seismic noise (docs/optics.md, boxes/arm_cavity.xml).

     Both test masses hang from their suspensions, their suspension points
     moved by independent ground motion (Peterson's low-noise model). The
     cavity starts a quarter wavelength from the carrier's resonance: the
     carrier is dark there, but the sidebands resonate (5.26 W circulating,
     2.6e-5 W transmitted at t = 0, against 6.3e-4 W transmitted at lock),
     and the mirrors' swinging sweeps it through the resonances. The PDH error
     signal pdh_I (about 9e8 W/m) is read by a servo filter whose force
     drives the ETM's coils, limited to ±1 mN; the servo is switched in when
     the transmitted power rises above 2e-4 W (a third of its peak) and out
     when it falls below 3e-5 W. A passage too fast for the servo to stop
     the mirror within the line width (1.3 nm) leaves the cavity again; a
     slow one is caught and held. With these seeds (and run seed 0) the first
     passage comes at 17 s, the arm locks at 31 s, at the eighth try, and
     holds for the rest of the run: the
     transmitted power at its peak, the length held to 1e-11 m RMS.

     The loop, open at the ETM force and linearized about the lock
     (e2esim tf examples/arm_lock.xml - -set offset=0 - -set trigger_on=1e9
     - -set trigger_off=1e9 - -in arm.force_etm - -out servo.out, the loop
     gain being −servo.out; "- -" stands for two dashes, which XML comments
     cannot hold):
     unity gain at 40 Hz with 33.4° of phase margin; the lead (zero 10 Hz,
     pole 160 Hz) against the free mass's −180° and the cavity pole at
     91 Hz; the boost (zero 3 Hz, pole 0.1 Hz) for the microseism.

       e2esim run examples/arm_lock.xml -o arm_lock.h5
       tools/reproduce arm_lock          # the plots of docs/optics.md -->
<diagram name="arm_lock" rate="16384" duration="120">
  <include file="arm_cavity.xml"/>
  <param name="offset" value="1.064e-6/4"/>  <!-- m: start at anti-resonance -->
  <param name="trigger_on" value="2e-4"/>     <!-- W: P_trans that engages the servo -->
  <param name="trigger_off" value="3e-5"/>    <!-- W: and that releases it -->
  <param name="k" value="-0.006"/>            <!-- N/W at DC -->
  <param name="force_limit" value="1e-3"/>    <!-- N -->

  <block name="ground_itm" type="SeismicNoise">
    <param name="model" value="NLNM"/><param name="seed" value="3"/>
  </block>
  <block name="ground_etm" type="SeismicNoise">
    <param name="model" value="NLNM"/><param name="seed" value="4"/>
  </block>
  <block name="arm" type="ArmCavity"><param name="offset" value="offset"/></block>

  <block name="servo" type="FilterBank">
    <param name="design" value='zpk([10;3],[160;0.1],1,"n")'/>
    <param name="gain" value="k"/>
  </block>
  <block name="trigger" type="Threshold">
    <param name="on" value="trigger_on"/><param name="off" value="trigger_off"/>
  </block>
  <block name="off" type="Constant"><param name="value" value="0"/></block>
  <block name="engage" type="Switch"/>
  <block name="drive" type="Saturation"><param name="limit" value="force_limit"/></block>

  <connect from="ground_itm.out" to="arm.ground_itm"/>
  <connect from="ground_etm.out" to="arm.ground_etm"/>
  <connect from="off.out" to="arm.dnu"/>
  <connect from="arm.pdh_I" to="servo.in"/>
  <connect from="arm.P_trans" to="trigger.in"/>
  <connect from="off.out" to="engage.in1"/>
  <connect from="servo.out" to="engage.in2"/>
  <connect from="trigger.out" to="engage.control"/>
  <connect from="engage.out" to="drive.in"/>
  <connect from="drive.out" to="arm.force_etm"/>

  <probe name="length" signal="arm.length" every="16"/>
  <probe name="P_trans" signal="arm.P_trans" every="16"/>
  <probe name="pdh_I" signal="arm.pdh_I" every="16"/>
  <probe name="locked" signal="trigger.out" every="16"/>
  <probe name="force" signal="drive.out" every="16"/>
</diagram>
