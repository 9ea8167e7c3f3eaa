<?xml version="1.0"?>
<!-- examples/prfpmi_lock.xml built from the box library's suspended optics
     (boxes/optics.xml; docs/optics.md, "Light across box boundaries"):
     the same power-recycled Fabry–Perot Michelson, suspensions, grounds and
     four length loops, but each optic is a box that carries its mirror or
     beam splitter as optical ports — the light runs from the laser at the
     top level through each optic's box — instead of one box of every
     optical component wired to six suspensions by hand.

     PRM and BS: PendulumOptic and PendulumSplitter on the small optics
     suspension (SuspensionSOS); the four test masses: QuadTestMass (LIGO's
     quadruple suspension, its top mass damped). Each suspension point on
     its own NLNM ground from where it is at t = 0; each optic's static
     light force held by a constant force (F_* as in prfpmi_lock.xml).
     tests/python/test_prfpmi_boxes.py: its static fields and the transfer
     functions of its loops equal prfpmi_lock.xml's to 1e-9.
       e2esim run examples/prfpmi_boxes.xml -o prfpmi_boxes.csv -->
<diagram name="prfpmi_boxes" rate="16384" duration="10">
  <include file="optics.xml"/>
  <param name="k_darm" value="-0.18"/>       <!-- N/W -->
  <param name="k_carm" value="-3.583e7"/>    <!-- Hz/W -->
  <param name="k_prcl" value="-3.306e-4"/>   <!-- N/W -->
  <param name="k_mich" value="7.789"/>       <!-- N/W -->
  <param name="F_prm" value="3.4433865e-7"/>
  <param name="F_bs" value="2.4592435e-7"/>
  <param name="F_itm" value="4.3843943e-5"/>
  <param name="F_etm" value="4.4017904e-5"/>
  <param name="P_as" value="0.053053864"/>
  <!-- The interferometer's parameters, those of boxes/interferometers.xml's PRFPMI. -->
  <param name="power" value="1"/>                 <!-- W -->
  <param name="L_arm" value="3994.5"/>            <!-- m -->
  <param name="l_prm" value="52.8"/>              <!-- m, PRM to BS -->
  <param name="lx" value="4.89"/>                 <!-- m, BS to ITMX -->
  <param name="ly" value="4.81"/>                 <!-- m, BS to ITMY -->
  <param name="f_mod" value="242.5*299792458/(2*L_arm)"/>  <!-- Hz, anti-resonant in the arms -->
  <param name="mod_depth" value="0.3"/>           <!-- rad -->
  <param name="T_prm" value="0.03"/>
  <param name="T_itm" value="0.014"/>
  <param name="T_etm" value="5e-6"/>
  <param name="loss" value="3e-5"/>               <!-- per test-mass reflection -->
  <param name="darm_offset" value="1e-11"/>       <!-- m, for the DC readout -->

  <!-- The light: the laser and its modulator, the photodiodes and the
       spaces at the top level; the optics in their boxes. -->
  <block name="laser" type="Laser"><param name="power" value="power"/> <param name="substeps" value="16"/></block>
  <block name="eom" type="Modulator">
    <param name="f_mod" value="f_mod"/> <param name="depth" value="mod_depth"/> <param name="accuracy" value="1e-6"/>
  </block>
  <block name="refl" type="Photodiode"><param name="f_demod" value="f_mod"/> <param name="phase" value="97.47"/></block>
  <block name="pop" type="Photodiode"><param name="f_demod" value="f_mod"/> <param name="phase" value="-76.57"/></block>
  <block name="as" type="Photodiode"><param name="f_demod" value="f_mod"/> <param name="phase" value="129.9"/></block>
  <block name="trx" type="Photodiode"/> <block name="try" type="Photodiode"/>
  <block name="prc" type="Space"><param name="length" value="l_prm"/></block>
  <block name="sx" type="Space"><param name="length" value="lx"/></block>
  <block name="sy" type="Space"><param name="length" value="ly"/></block>
  <block name="armx" type="Space"><param name="length" value="L_arm"/></block>
  <block name="army" type="Space"><param name="length" value="L_arm"/></block>
  <connect from="laser.out" to="eom.in"/>
  <connect from="eom.out" to="refl.out"/>
  <connect from="refl.in" to="prm.back"/>
  <connect from="prm.front" to="pop.in"/>
  <connect from="pop.out" to="prc.a"/>
  <connect from="prc.b" to="bs.front1"/>
  <connect from="bs.back1" to="sx.a"/>
  <connect from="sx.b" to="itmx.back"/>
  <connect from="itmx.front" to="armx.a"/>
  <connect from="armx.b" to="etmx.front"/>
  <connect from="etmx.back" to="trx.in"/>
  <connect from="bs.front2" to="sy.a"/>
  <connect from="sy.b" to="itmy.back"/>
  <connect from="itmy.front" to="army.a"/>
  <connect from="army.b" to="etmy.front"/>
  <connect from="etmy.back" to="try.in"/>
  <connect from="bs.back2" to="as.in"/>

  <!-- Each optic on its ground, its static light force held. -->
  <block name="prm" type="PendulumOptic"><param name="T" value="T_prm"/></block>
  <block name="prm_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="prm_hold" type="Constant"><param name="value" value="-F_prm"/></block>
  <block name="prm_force" type="Sum"/>
  <connect from="prm_ground.out" to="prm.x_sp"/>
  <connect from="prm_hold.out" to="prm_force.in2"/> <connect from="prm_force.out" to="prm.F"/>
  <block name="bs" type="PendulumSplitter"><param name="T" value="0.5"/></block>
  <block name="bs_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="bs_hold" type="Constant"><param name="value" value="-F_bs"/></block>
  <block name="bs_force" type="Sum"/>
  <connect from="bs_ground.out" to="bs.x_sp"/>
  <connect from="bs_hold.out" to="bs_force.in2"/> <connect from="bs_force.out" to="bs.F"/>
  <block name="itmx" type="QuadTestMass"><param name="T" value="T_itm"/> <param name="loss" value="loss"/></block>
  <block name="itmx_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="itmx_hold" type="Constant"><param name="value" value="-F_itm"/></block>
  <block name="itmx_force" type="Sum"/>
  <connect from="itmx_ground.out" to="itmx.x_sp"/>
  <connect from="itmx_hold.out" to="itmx_force.in2"/> <connect from="itmx_force.out" to="itmx.F"/>
  <block name="itmy" type="QuadTestMass"><param name="T" value="T_itm"/> <param name="loss" value="loss"/></block>
  <block name="itmy_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="itmy_hold" type="Constant"><param name="value" value="-F_itm"/></block>
  <block name="itmy_force" type="Sum"/>
  <connect from="itmy_ground.out" to="itmy.x_sp"/>
  <connect from="itmy_hold.out" to="itmy_force.in2"/> <connect from="itmy_force.out" to="itmy.F"/>
  <block name="etmx" type="QuadTestMass"><param name="T" value="T_etm"/> <param name="loss" value="loss"/> <param name="offset" value="darm_offset"/></block>
  <block name="etmx_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="etmx_hold" type="Constant"><param name="value" value="-F_etm"/></block>
  <block name="etmx_force" type="Sum"/>
  <connect from="etmx_ground.out" to="etmx.x_sp"/>
  <connect from="etmx_hold.out" to="etmx_force.in2"/> <connect from="etmx_force.out" to="etmx.F"/>
  <block name="etmy" type="QuadTestMass"><param name="T" value="T_etm"/> <param name="loss" value="loss"/> <param name="offset" value="-darm_offset"/></block>
  <block name="etmy_ground" type="SeismicNoise"><param name="model" value="NLNM"/> <param name="origin" value="start"/></block>
  <block name="etmy_hold" type="Constant"><param name="value" value="-F_etm"/></block>
  <block name="etmy_force" type="Sum"/>
  <connect from="etmy_ground.out" to="etmy.x_sp"/>
  <connect from="etmy_hold.out" to="etmy_force.in2"/> <connect from="etmy_force.out" to="etmy.F"/>

  <!-- The servos, as in prfpmi_lock.xml. -->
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
  <connect from="as.P" to="as_err.in1"/>
  <connect from="as_ref.out" to="as_err.in2"/>
  <connect from="as_err.out" to="darm.in"/>
  <connect from="refl.I" to="carm.in"/>
  <connect from="pop.I" to="prcl.in"/>
  <connect from="refl.Q" to="mich.in"/>
  <connect from="darm.out" to="etmx_force.in1"/>
  <connect from="darm.out" to="minus_darm.in"/>
  <connect from="minus_darm.out" to="etmy_force.in1"/>
  <connect from="carm.out" to="dac.in"/>
  <connect from="dac.out" to="laser.dnu"/>
  <connect from="prcl.out" to="prm_force.in1"/>
  <connect from="mich.out" to="bs_force.in1"/>

  <probe name="AS_DC" signal="as.P" every="16"/>
  <probe name="REFL_I" signal="refl.I" every="16"/>
  <probe name="REFL_Q" signal="refl.Q" every="16"/>
  <probe name="POP_I" signal="pop.I" every="16"/>
  <probe name="POP_DC" signal="pop.P" every="16"/>
  <probe name="TRX" signal="trx.P" every="16"/>
  <probe name="TRY" signal="try.P" every="16"/>
  <probe name="x_etmx" signal="etmx.x" every="16"/>
  <probe name="dnu" signal="dac.out" every="16"/>
</diagram>
