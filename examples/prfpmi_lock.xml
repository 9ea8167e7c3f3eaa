<?xml version="1.0"?>
<!-- A power-recycled Fabry–Perot Michelson held at its operating point by its
     four length loops, every optic hanging from its suspension on its own
     seismic ground (docs/optics.md, "The PRFPMI locked";
     boxes/interferometers.xml).

     The optics are the PRFPMI of the box library with DC readout (a 10 pm
     DARM offset). The four test masses hang from LIGO's quadruple
     suspension (QuadSuspension of boxes/multistage.xml: 39.6 kg on silica
     fibres, four stages, damped at the top mass), the recycling mirror and
     the beam splitter from the small optics suspension (SuspensionSOS of
     boxes/suspension.xml, 0.24 kg, 1 Hz). Each suspension's position drives
     the optic's x and takes the light's force on it, along the optic's own
     normal. Each suspension point moves with its own ground, Peterson's
     low-noise model from where it is at t = 0 (SeismicNoise
     origin="start": the optics were hung at rest there). The light's
     static force on each optic is held by a constant force of its actuator
     (F_* below, the light's force at the operating point), so that the
     run starts with the light steady and the optics at rest. The loops:

       DARM  AS_DC − P_as (DC readout)   → ETMX +, ETMY −   unity gain  40 Hz
       CARM  REFL_I                       → laser frequency  unity gain 500 Hz
       PRCL  POP_I                        → PRM              unity gain  37 Hz
       MICH  REFL_Q                       → BS               unity gain  43 Hz

     the demodulation phases rotated so that each signal sees its length
     most. Each servo is a FilterBank. DARM, PRCL, MICH: a boost below
     1–3 Hz and a lead (zero 10 Hz, pole 160 Hz) about unity gain, DARM
     also a zero at its optical pole (42 Hz). CARM: 1/f from 1 mHz to
     0.5 Hz, 1/f² above 1 Hz, 1/f again above 100 Hz. CARM acts on the
     laser's frequency, as detectors do: the recycled arms' common line is
     about 0.5 Hz wide, far too narrow to follow the ground with the ETMs'
     suspensions; its
     actuator has one step of delay (the Delay dac), which also breaks the
     algebraic loop that the light's feedthrough from dnu to REFL_I makes.
     tests/ExamplesTest.cc opens each loop (e2esim loop) and checks its
     unity-gain frequency, its margin and that the whole loop is stable, and
     runs the diagram: the arms' and the recycling cavity's powers stay
     within 2% of the operating point's, DARM within a fifth of its offset.
       e2esim run examples/prfpmi_lock.xml -o prfpmi.csv
       (each [NAME VALUE] below is the option NAME VALUE with two dashes before it:
       XML comments cannot hold two dashes in a row)
       e2esim loop examples/prfpmi_lock.xml [open darm.in] -->
<diagram name="prfpmi_lock" rate="16384" duration="10">
  <include file="interferometers.xml"/>
  <include file="suspension.xml"/>
  <include file="multistage.xml"/>
  <param name="k_darm" value="-0.18"/>       <!-- N/W -->
  <param name="k_carm" value="-3.583e7"/>    <!-- Hz/W -->
  <param name="k_prcl" value="-3.306e-4"/>   <!-- N/W -->
  <param name="k_mich" value="7.789"/>       <!-- N/W -->
  <!-- The operating point (e2esim run with probes on ifo.F_* and ifo.AS_DC
       at t = 0): the light's force on each optic (N) and the DC readout's
       power (W). -->
  <param name="F_prm" value="3.4433865e-7"/>
  <param name="F_bs" value="2.4592435e-7"/>
  <param name="F_itm" value="4.3843943e-5"/>
  <param name="F_etm" value="4.4017904e-5"/>
  <param name="P_as" value="0.053053864"/>

  <!-- An optic's suspension on its ground: the light's force F_light and
       the length loop's force F_drive in, its position x out (along the
       optic's normal). HungOptic: a single pendulum of the box library
       (the box `suspension` names); HungQuad: the quadruple suspension, the
       forces on its test mass. -->
  <box name="HungOptic">
    <param name="suspension" value="SuspensionSOS"/>
    <param name="F_static" value="0"/>
    <input name="F_light"/> <input name="F_drive"/>
    <output name="x"/>
    <block name="ground" type="SeismicNoise">
      <param name="model" value="NLNM"/> <param name="origin" value="start"/>
    </block>
    <block name="sus" type="{suspension}"/>
    <block name="hold" type="Constant"><param name="value" value="-F_static"/></block>
    <block name="force" type="Sum"><param name="signs" value="+++"/></block>
    <block name="zero" type="Constant"><param name="value" value="0"/></block>
    <connect from="ground.out" to="sus.x_sp"/>
    <connect from="zero.out" to="sus.yaw_sp"/>
    <connect from="zero.out" to="sus.tau_pitch"/>
    <connect from="zero.out" to="sus.tau_yaw"/>
    <connect from="F_light" to="force.in1"/>
    <connect from="F_drive" to="force.in2"/>
    <connect from="hold.out" to="force.in3"/>
    <connect from="force.out" to="sus.F_x"/>
    <connect from="sus.x" to="x"/>
  </box>

  <box name="HungQuad">
    <param name="F_static" value="0"/>
    <input name="F_light"/> <input name="F_drive"/>
    <output name="x"/>
    <block name="ground" type="SeismicNoise">
      <param name="model" value="NLNM"/> <param name="origin" value="start"/>
    </block>
    <block name="sus" type="QuadSuspension"/>
    <block name="hold" type="Constant"><param name="value" value="-F_static"/></block>
    <block name="force" type="Sum"><param name="signs" value="+++"/></block>
    <block name="zero" type="Constant"><param name="value" value="0"/></block>
    <connect from="ground.out" to="sus.x_sp"/>
    <connect from="zero.out" to="sus.yaw_sp"/>
    <connect from="zero.out" to="sus.tau_pitch_tm"/>
    <connect from="zero.out" to="sus.tau_yaw_tm"/>
    <connect from="F_light" to="force.in1"/>
    <connect from="F_drive" to="force.in2"/>
    <connect from="hold.out" to="force.in3"/>
    <connect from="force.out" to="sus.F_tm"/>
    <connect from="sus.x_tm" to="x"/>
  </box>

  <block name="ifo" type="PRFPMI">
    <param name="darm_offset" value="1e-11"/>
    <param name="phase_refl" value="97.47"/>   <!-- deg: CARM in REFL_I -->
    <param name="phase_pop" value="-76.57"/>   <!-- deg: PRCL in POP_I -->
    <param name="phase_as" value="129.9"/>
  </block>
  <block name="prm" type="HungOptic"><param name="F_static" value="F_prm"/></block>
  <block name="bs" type="HungOptic"><param name="F_static" value="F_bs"/></block>
  <block name="itmx" type="HungQuad"><param name="F_static" value="F_itm"/></block>
  <block name="itmy" type="HungQuad"><param name="F_static" value="F_itm"/></block>
  <block name="etmx" type="HungQuad"><param name="F_static" value="F_etm"/></block>
  <block name="etmy" type="HungQuad"><param name="F_static" value="F_etm"/></block>
  <connect from="prm.x" to="ifo.x_prm"/>   <connect from="ifo.F_prm" to="prm.F_light"/>
  <connect from="bs.x" to="ifo.x_bs"/>     <connect from="ifo.F_bs" to="bs.F_light"/>
  <connect from="itmx.x" to="ifo.x_itmx"/> <connect from="ifo.F_itmx" to="itmx.F_light"/>
  <connect from="itmy.x" to="ifo.x_itmy"/> <connect from="ifo.F_itmy" to="itmy.F_light"/>
  <connect from="etmx.x" to="ifo.x_etmx"/> <connect from="ifo.F_etmx" to="etmx.F_light"/>
  <connect from="etmy.x" to="ifo.x_etmy"/> <connect from="ifo.F_etmy" to="etmy.F_light"/>

  <!-- The servos. -->
  <block name="as_ref" type="Constant"><param name="value" value="-P_as"/></block>
  <block name="as_err" type="Sum"/>
  <block name="darm" type="FilterBank">
    <param name="design" value='zpk([10;3;42;1],[160;0.1;1000;0.01],1,"n")'/>
    <param name="gain" value="k_darm"/>
  </block>
  <block name="carm" type="FilterBank">
    <param name="design" value='zpk([0.5;100],[0.001;1],1,"n")'/>
    <param name="gain" value="k_carm"/>
  </block>
  <block name="prcl" type="FilterBank">
    <param name="design" value='zpk([10;3;1],[160;0.1;0.01],1,"n")'/>
    <param name="gain" value="k_prcl"/>
  </block>
  <block name="mich" type="FilterBank">
    <param name="design" value='zpk([10;3;1],[160;0.1;0.01],1,"n")'/>
    <param name="gain" value="k_mich"/>
  </block>
  <block name="dac" type="Delay"/>
  <block name="minus_darm" type="Gain"><param name="k" value="-1"/></block>
  <block name="zero" type="Constant"><param name="value" value="0"/></block>
  <connect from="ifo.AS_DC" to="as_err.in1"/>
  <connect from="as_ref.out" to="as_err.in2"/>
  <connect from="as_err.out" to="darm.in"/>
  <connect from="ifo.REFL_I" to="carm.in"/>
  <connect from="ifo.POP_I" to="prcl.in"/>
  <connect from="ifo.REFL_Q" to="mich.in"/>
  <connect from="darm.out" to="etmx.F_drive"/>
  <connect from="darm.out" to="minus_darm.in"/>
  <connect from="minus_darm.out" to="etmy.F_drive"/>
  <connect from="carm.out" to="dac.in"/>
  <connect from="dac.out" to="ifo.dnu"/>
  <connect from="prcl.out" to="prm.F_drive"/>
  <connect from="mich.out" to="bs.F_drive"/>
  <connect from="zero.out" to="itmx.F_drive"/>
  <connect from="zero.out" to="itmy.F_drive"/>

  <probe name="AS_DC" signal="ifo.AS_DC" every="16"/>
  <probe name="REFL_I" signal="ifo.REFL_I" every="16"/>
  <probe name="REFL_Q" signal="ifo.REFL_Q" every="16"/>
  <probe name="POP_I" signal="ifo.POP_I" every="16"/>
  <probe name="POP_DC" signal="ifo.POP_DC" every="16"/>
  <probe name="TRX" signal="ifo.TRX" every="16"/>
  <probe name="TRY" signal="ifo.TRY" every="16"/>
  <probe name="x_etmx" signal="etmx.x" every="16"/>
  <probe name="dnu" signal="dac.out" every="16"/>
</diagram>
