<?xml version="1.0"?>
<!-- Advanced LIGO's configuration: a dual-recycled Fabry–Perot Michelson
     (the DRFPMI of boxes/interferometers.xml: the PRFPMI with a
     signal-recycling mirror tuned for resonant sideband extraction, and a
     laser modulated at f1 = 9.100 MHz and f2 = 5·f1) built from the box
     library's suspended optics (boxes/optics.xml), held at its operating
     point by its five length loops (docs/optics.md, "The dual-recycled
     interferometer").

     Optics: the two arms (SuspendedArm: an ITM and an ETM on LIGO's
     quadruple suspension, QuadTestMass, top masses damped, 3994.5 m
     apart); PRM and SRM on triples (TripleOptic), the beam splitter on a
     triple (TripleSplitter). Each
     suspension point on its own NLNM ground from where it is at t = 0;
     each optic's static light force held by a constant force (F_*, the
     light's at the operating point: tests/python/test_drfpmi_lock.py).

     Loops:
       DARM  AS_DC − P_as (DC readout, 10 pm offset)  → ETMX +, ETMY −
       CARM  REFL9_I                                   → the laser's frequency
       PRCL, MICH, SRCL  from POP9_I, POP45_I, POP45_Q through the input
             matrix `vertex` (the inverse of their sensing matrix at 10 Hz,
             in metres of PRM, BS and SRM motion)      → PRM, BS, SRM
       e2esim run examples/drfpmi_lock.xml -o drfpmi.csv -->
<diagram name="drfpmi_lock" rate="16384" duration="10">
  <include file="optics.xml"/>
  <param name="k_darm" value="-1.16"/>    <!-- N/W -->
  <param name="k_carm" value="-5.1e7"/>    <!-- Hz/W -->
  <param name="k_prcl" value="-1.86e9"/>    <!-- N/m -->
  <param name="k_mich" value="-1.4e9"/>    <!-- N/m -->
  <param name="k_srcl" value="-0.93e9"/>    <!-- N/m -->
  <!-- The operating point: the light's static force on each optic [N] and
       the dark port's power [W]. -->
  <param name="F_prm" value="3.407193993e-07"/>
  <param name="F_bs" value="2.427017698e-07"/>
  <param name="F_srm" value="3.014045212e-10"/>
  <param name="F_itmx" value="4.587978449e-05"/>
  <param name="F_itmy" value="4.587987172e-05"/>
  <param name="F_etmx" value="4.605236355e-05"/>
  <param name="F_etmy" value="4.605175521e-05"/>
  <param name="P_as" value="0.02432736984"/>
  <!-- The interferometer: the DRFPMI box's parameters. -->
  <param name="power" value="1"/>                 <!-- W -->
  <param name="L_arm" value="3994.5"/>            <!-- m -->
  <param name="l_prm" value="52.8"/>              <!-- m, PRM to BS -->
  <param name="l_srm" value="51.1"/>              <!-- m, BS to SRM -->
  <param name="lx" value="4.89"/>                 <!-- m, BS to ITMX -->
  <param name="ly" value="4.81"/>                 <!-- m, BS to ITMY -->
  <param name="f1" value="242.5*299792458/(2*L_arm)"/>  <!-- Hz -->
  <param name="f2" value="5*f1"/>                 <!-- Hz -->
  <param name="depth1" value="0.2"/> <param name="depth2" value="0.2"/>  <!-- rad -->
  <param name="T_prm" value="0.03"/>
  <param name="T_srm" value="0.35"/>
  <param name="T_itm" value="0.014"/>
  <param name="T_etm" value="5e-6"/>
  <param name="loss" value="3e-5"/>               <!-- per test-mass reflection -->
  <param name="darm_offset" value="1e-11"/>       <!-- m, for the DC readout -->
  <param name="srm_tuning" value="1.064e-6/4"/>   <!-- m -->

  <!-- The light: the laser, its modulators, the photodiodes and the spaces
       at the top level; the optics in their boxes. -->
  <block name="laser" type="Laser"><param name="power" value="power"/> <param name="substeps" value="16"/></block>
  <block name="eom1" type="Modulator">
    <param name="f_mod" value="f1"/> <param name="depth" value="depth1"/> <param name="accuracy" value="1e-4"/>
  </block>
  <block name="eom2" type="Modulator">
    <param name="f_mod" value="f2"/> <param name="depth" value="depth2"/> <param name="accuracy" value="1e-4"/>
  </block>
  <block name="refl45" type="Photodiode"><param name="f_demod" value="f2"/></block>
  <block name="refl9" type="Photodiode"><param name="f_demod" value="f1"/> <param name="phase" value="97.7"/></block>
  <block name="pop9" type="Photodiode"><param name="f_demod" value="f1"/> <param name="phase" value="-82.25"/></block>
  <block name="pop45" type="Photodiode"><param name="f_demod" value="f2"/> <param name="phase" value="-6"/></block>
  <block name="as" type="Photodiode"><param name="f_demod" value="f2"/></block>
  <block name="trx" type="Photodiode"/> <block name="try" type="Photodiode"/>
  <block name="prc" type="Space"><param name="length" value="l_prm"/></block>
  <block name="sx" type="Space"><param name="length" value="lx"/></block>
  <block name="sy" type="Space"><param name="length" value="ly"/></block>
  <block name="src" type="Space"><param name="length" value="l_srm"/></block>
  <connect from="laser.out" to="eom1.in"/> <connect from="eom1.out" to="eom2.in"/>
  <connect from="eom2.out" to="refl45.out"/> <connect from="refl45.in" to="refl9.out"/>
  <connect from="refl9.in" to="prm.back"/>
  <connect from="prm.front" to="pop9.in"/> <connect from="pop9.out" to="pop45.in"/>
  <connect from="pop45.out" to="prc.a"/>
  <connect from="prc.b" to="bs.front1"/>
  <connect from="bs.back1" to="sx.a"/> <connect from="sx.b" to="armx.in"/>
  <connect from="armx.trans" to="trx.in"/>
  <connect from="bs.front2" to="sy.a"/> <connect from="sy.b" to="army.in"/>
  <connect from="army.trans" to="try.in"/>
  <connect from="bs.back2" to="src.a"/> <connect from="src.b" to="srm.front"/>
  <connect from="srm.back" to="as.in"/>

  <!-- Each optic on its ground, its static light force held. -->
  <block name="prm" type="TripleOptic"><param name="T" value="T_prm"/></block>
  <block name="prm_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="prm_hold" type="Constant"><param name="value" value="-F_prm"/></block>
  <block name="prm_force" type="Sum"/>
  <connect from="prm_ground.out" to="prm.x_sp"/>
  <connect from="prm_hold.out" to="prm_force.in2"/> <connect from="prm_force.out" to="prm.F"/>
  <block name="bs" type="TripleSplitter"><param name="T" value="0.5"/></block>
  <block name="bs_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="bs_hold" type="Constant"><param name="value" value="-F_bs"/></block>
  <block name="bs_force" type="Sum"/>
  <connect from="bs_ground.out" to="bs.x_sp"/>
  <connect from="bs_hold.out" to="bs_force.in2"/> <connect from="bs_force.out" to="bs.F"/>
  <block name="srm" type="TripleOptic"><param name="T" value="T_srm"/> <param name="offset" value="srm_tuning"/></block>
  <block name="srm_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="srm_hold" type="Constant"><param name="value" value="-F_srm"/></block>
  <block name="srm_force" type="Sum"/>
  <connect from="srm_ground.out" to="srm.x_sp"/>
  <connect from="srm_hold.out" to="srm_force.in2"/> <connect from="srm_force.out" to="srm.F"/>
  <block name="armx" type="SuspendedArm">
    <param name="length" value="L_arm"/> <param name="T_itm" value="T_itm"/> <param name="T_etm" value="T_etm"/>
    <param name="loss" value="loss"/> <param name="offset_etm" value="darm_offset"/>
  </block>
  <block name="itmx_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="itmx_hold" type="Constant"><param name="value" value="-F_itmx"/></block>
  <connect from="itmx_ground.out" to="armx.ground_itm"/> <connect from="itmx_hold.out" to="armx.F_itm"/>
  <block name="etmx_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="etmx_hold" type="Constant"><param name="value" value="-F_etmx"/></block>
  <block name="etmx_force" type="Sum"/>
  <connect from="etmx_ground.out" to="armx.ground_etm"/>
  <connect from="etmx_hold.out" to="etmx_force.in2"/> <connect from="etmx_force.out" to="armx.F_etm"/>
  <block name="army" type="SuspendedArm">
    <param name="length" value="L_arm"/> <param name="T_itm" value="T_itm"/> <param name="T_etm" value="T_etm"/>
    <param name="loss" value="loss"/> <param name="offset_etm" value="-darm_offset"/>
  </block>
  <block name="itmy_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="itmy_hold" type="Constant"><param name="value" value="-F_itmy"/></block>
  <connect from="itmy_ground.out" to="army.ground_itm"/> <connect from="itmy_hold.out" to="army.F_itm"/>
  <block name="etmy_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="etmy_hold" type="Constant"><param name="value" value="-F_etmy"/></block>
  <block name="etmy_force" type="Sum"/>
  <connect from="etmy_ground.out" to="army.ground_etm"/>
  <connect from="etmy_hold.out" to="etmy_force.in2"/> <connect from="etmy_force.out" to="army.F_etm"/>

  <!-- The servos. -->
  <block name="as_ref" type="Constant"><param name="value" value="-P_as"/></block>
  <block name="as_err" type="Sum"/>
  <block name="darm" type="FilterBank">
    <param name="design" value='zpk([10;3;42;1],[160;0.1;1000;0.01],1,"n")'/>
    <param name="gain" value="k_darm"/>
  </block>
  <block name="minus_darm" type="Gain"><param name="k" value="-1"/></block>
  <block name="carm" type="FilterBank">
    <param name="design" value='zpk([0.5;100],[0.001;1],1,"n")'/>
    <param name="gain" value="k_carm"/>
  </block>
  <block name="dac" type="Delay"/>
  <!-- POP9_I, POP45_I, POP45_Q to PRM, BS and SRM motion [m]. -->
  <block name="vertex" type="Matrix">
    <param name="rows" value="5.6107e-11 -3.299e-10 -2.8684e-10; 1.631e-11 4.6431e-10 4.018e-10; -5.1687e-11 -3.7265e-10 2.9522e-09"/>
  </block>
  <block name="prcl" type="FilterBank">
    <param name="design" value='zpk([10;3;1],[160;0.1;0.01],1,"n")'/>
    <param name="gain" value="k_prcl"/>
  </block>
  <block name="mich" type="FilterBank">
    <param name="design" value='zpk([10;3;1],[160;0.1;0.01],1,"n")'/>
    <param name="gain" value="k_mich"/>
  </block>
  <block name="srcl" type="FilterBank">
    <param name="design" value='zpk([10;3;1],[160;0.1;0.01],1,"n")'/>
    <param name="gain" value="k_srcl"/>
  </block>
  <connect from="as.P" to="as_err.in1"/> <connect from="as_ref.out" to="as_err.in2"/>
  <connect from="as_err.out" to="darm.in"/>
  <connect from="darm.out" to="etmx_force.in1"/>
  <connect from="darm.out" to="minus_darm.in"/> <connect from="minus_darm.out" to="etmy_force.in1"/>
  <connect from="refl9.I" to="carm.in"/>
  <connect from="carm.out" to="dac.in"/> <connect from="dac.out" to="laser.dnu"/>
  <connect from="pop9.I" to="vertex.in1"/> <connect from="pop45.I" to="vertex.in2"/> <connect from="pop45.Q" to="vertex.in3"/>
  <connect from="vertex.out1" to="prcl.in"/> <connect from="prcl.out" to="prm_force.in1"/>
  <connect from="vertex.out2" to="mich.in"/> <connect from="mich.out" to="bs_force.in1"/>
  <connect from="vertex.out3" to="srcl.in"/> <connect from="srcl.out" to="srm_force.in1"/>

  <probe name="AS_DC" signal="as.P" every="16"/>
  <probe name="DARM_ERR" signal="as_err.out" every="16"/>
  <probe name="REFL9_I" signal="refl9.I" every="16"/>
  <probe name="PRCL" signal="vertex.out1" every="16"/>
  <probe name="MICH" signal="vertex.out2" every="16"/>
  <probe name="SRCL" signal="vertex.out3" every="16"/>
  <probe name="POP_DC" signal="pop9.P" every="16"/>
  <probe name="TRX" signal="trx.P" every="16"/>
  <probe name="TRY" signal="try.P" every="16"/>
  <probe name="x_etmx" signal="armx.x_etm" every="16"/>
  <probe name="dnu" signal="dac.out" every="16"/>
</diagram>
