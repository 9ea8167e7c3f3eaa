<?xml version="1.0"?>
<!-- Suspended optics: each box a suspension with its optic (a Mirror) on
     the last stage, the light reaching the optic through the box's optical
     ports front and back (docs/optics.md, "Light across box boundaries").
     The light's push on the optic (the Mirror's F, along its x) is summed
     into the force on that stage; the optic moves with the stage's x.

     QuadTestMass   LIGO's quadruple suspension (multistage.xml's
                    QuadPendulum) with its top mass damped by digital
                    filters (TopMassDamping): actuation at the UIM, the PUM
                    and the test mass (force and pitch and yaw torques), OSEM
                    sensor noise added to the top mass's coordinates before
                    the damping filters read them.
     TripleOptic    the quad's three lower stages (TriplePendulum, damped
                    the same way) for recycling mirrors and beam splitters
                    held by triples: actuation at the PUM and the optic.
     PendulumOptic  the single SOS or LOS pendulum of the seed document in
                    its damping loop (suspension.xml's SuspensionSOS or
                    SuspensionLOS, chosen by `suspension`): actuation at the
                    optic; its OSEM signals.

     TripleSplitter  a BeamSplitter on the triple (as TripleOptic): optical
                    ports front1, front2, back1, back2 — Advanced LIGO's
                    beam splitter hangs from a triple.
     PendulumSplitter  a BeamSplitter on the single pendulum (`suspension`):
                    optical ports front1, front2, back1, back2.
     SuspendedArm   a Fabry–Perot arm of two of the above (`suspension`: any
                    of QuadTestMass, TripleOptic, PendulumOptic), at the end.

     Common to all, so that a box's `{suspension}`-like parameter may name
     any of them: inputs x_sp and yaw_sp (the ground at the suspension
     point, m and rad) and F, tau_pitch, tau_yaw (on the optic: N, N·m);
     outputs x, pitch and yaw (the optic's) and F_light (the light's force
     on it). Optical: front (the reflecting side) and back, or the
     splitter's four. -->
<library name="optics">
  <include file="multistage.xml"/>
  <include file="suspension.xml"/>

  <box name="QuadTestMass">
    <param name="T" value="5e-6"/>        <!-- the optic's power transmissivity -->
    <param name="loss" value="0"/>        <!-- its loss per reflection -->
    <param name="offset" value="0"/>      <!-- m: a static displacement of the optic -->
    <param name="c_x" value="200"/> <param name="c_pitch" value="0.5"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_uim"/> <input name="tau_pitch_uim"/> <input name="tau_yaw_uim"/>
    <input name="F_pum"/> <input name="tau_pitch_pum"/> <input name="tau_yaw_pum"/>
    <input name="F"/> <input name="tau_pitch"/> <input name="tau_yaw"/>  <!-- on the optic: N, N·m -->
    <input name="n_x"/> <input name="n_pitch"/> <input name="n_yaw"/>  <!-- OSEM noise: m, rad -->
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="osem_x"/> <output name="osem_pitch"/> <output name="osem_yaw"/>
    <output name="F_light"/>
    <optical name="front"/> <optical name="back"/>
    <block name="sus" type="QuadPendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <block name="sensed_x" type="Sum"/> <block name="sensed_pitch" type="Sum"/> <block name="sensed_yaw" type="Sum"/>
    <block name="optic" type="Mirror">
      <param name="T" value="T"/> <param name="loss" value="loss"/> <param name="offset" value="offset"/>
    </block>
    <block name="force" type="Sum"/>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_uim" to="sus.F_uim"/> <connect from="tau_pitch_uim" to="sus.tau_pitch_uim"/> <connect from="tau_yaw_uim" to="sus.tau_yaw_uim"/>
    <connect from="F_pum" to="sus.F_pum"/> <connect from="tau_pitch_pum" to="sus.tau_pitch_pum"/> <connect from="tau_yaw_pum" to="sus.tau_yaw_pum"/>
    <connect from="F" to="force.in1"/> <connect from="optic.F" to="force.in2"/>
    <connect from="force.out" to="sus.F_tm"/>
    <connect from="tau_pitch" to="sus.tau_pitch_tm"/> <connect from="tau_yaw" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="sensed_x.in1"/> <connect from="n_x" to="sensed_x.in2"/>
    <connect from="sus.pitch_top" to="sensed_pitch.in1"/> <connect from="n_pitch" to="sensed_pitch.in2"/>
    <connect from="sus.yaw_top" to="sensed_yaw.in1"/> <connect from="n_yaw" to="sensed_yaw.in2"/>
    <connect from="sensed_x.out" to="damp.x"/> <connect from="sensed_pitch.out" to="damp.pitch"/> <connect from="sensed_yaw.out" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_tm" to="optic.x"/>
    <connect from="front" to="optic.front"/> <connect from="optic.back" to="back"/>
    <connect from="sus.x_tm" to="x"/> <connect from="sus.pitch_tm" to="pitch"/> <connect from="sus.yaw_tm" to="yaw"/>
    <connect from="sensed_x.out" to="osem_x"/> <connect from="sensed_pitch.out" to="osem_pitch"/> <connect from="sensed_yaw.out" to="osem_yaw"/>
    <connect from="optic.F" to="F_light"/>
  </box>

  <box name="TripleOptic">
    <param name="T" value="0.03"/>
    <param name="loss" value="0"/>
    <param name="offset" value="0"/>
    <param name="c_x" value="100"/> <param name="c_pitch" value="1"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_pum"/> <input name="tau_pitch_pum"/> <input name="tau_yaw_pum"/>
    <input name="F"/> <input name="tau_pitch"/> <input name="tau_yaw"/>  <!-- on the optic: N, N·m -->
    <input name="n_x"/> <input name="n_pitch"/> <input name="n_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="osem_x"/> <output name="osem_pitch"/> <output name="osem_yaw"/>
    <output name="F_light"/>
    <optical name="front"/> <optical name="back"/>
    <block name="sus" type="TriplePendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <block name="sensed_x" type="Sum"/> <block name="sensed_pitch" type="Sum"/> <block name="sensed_yaw" type="Sum"/>
    <block name="optic" type="Mirror">
      <param name="T" value="T"/> <param name="loss" value="loss"/> <param name="offset" value="offset"/>
    </block>
    <block name="force" type="Sum"/>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_pum" to="sus.F_pum"/> <connect from="tau_pitch_pum" to="sus.tau_pitch_pum"/> <connect from="tau_yaw_pum" to="sus.tau_yaw_pum"/>
    <connect from="F" to="force.in1"/> <connect from="optic.F" to="force.in2"/>
    <connect from="force.out" to="sus.F_tm"/>
    <connect from="tau_pitch" to="sus.tau_pitch_tm"/> <connect from="tau_yaw" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="sensed_x.in1"/> <connect from="n_x" to="sensed_x.in2"/>
    <connect from="sus.pitch_top" to="sensed_pitch.in1"/> <connect from="n_pitch" to="sensed_pitch.in2"/>
    <connect from="sus.yaw_top" to="sensed_yaw.in1"/> <connect from="n_yaw" to="sensed_yaw.in2"/>
    <connect from="sensed_x.out" to="damp.x"/> <connect from="sensed_pitch.out" to="damp.pitch"/> <connect from="sensed_yaw.out" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_tm" to="optic.x"/>
    <connect from="front" to="optic.front"/> <connect from="optic.back" to="back"/>
    <connect from="sus.x_tm" to="x"/> <connect from="sus.pitch_tm" to="pitch"/> <connect from="sus.yaw_tm" to="yaw"/>
    <connect from="sensed_x.out" to="osem_x"/> <connect from="sensed_pitch.out" to="osem_pitch"/> <connect from="sensed_yaw.out" to="osem_yaw"/>
    <connect from="optic.F" to="F_light"/>
  </box>

  <box name="TripleSplitter">
    <param name="T" value="0.5"/>
    <param name="loss" value="0"/>
    <param name="angle" value="45"/>      <!-- deg: of incidence -->
    <param name="offset" value="0"/>
    <param name="c_x" value="100"/> <param name="c_pitch" value="1"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_pum"/> <input name="tau_pitch_pum"/> <input name="tau_yaw_pum"/>
    <input name="F"/> <input name="tau_pitch"/> <input name="tau_yaw"/>  <!-- on the optic: N, N·m -->
    <input name="n_x"/> <input name="n_pitch"/> <input name="n_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="osem_x"/> <output name="osem_pitch"/> <output name="osem_yaw"/>
    <output name="F_light"/>
    <optical name="front1"/> <optical name="front2"/> <optical name="back1"/> <optical name="back2"/>
    <block name="sus" type="TriplePendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <block name="sensed_x" type="Sum"/> <block name="sensed_pitch" type="Sum"/> <block name="sensed_yaw" type="Sum"/>
    <block name="optic" type="BeamSplitter">
      <param name="T" value="T"/> <param name="loss" value="loss"/> <param name="angle" value="angle"/>
      <param name="offset" value="offset"/>
    </block>
    <block name="force" type="Sum"/>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_pum" to="sus.F_pum"/> <connect from="tau_pitch_pum" to="sus.tau_pitch_pum"/> <connect from="tau_yaw_pum" to="sus.tau_yaw_pum"/>
    <connect from="F" to="force.in1"/> <connect from="optic.F" to="force.in2"/>
    <connect from="force.out" to="sus.F_tm"/>
    <connect from="tau_pitch" to="sus.tau_pitch_tm"/> <connect from="tau_yaw" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="sensed_x.in1"/> <connect from="n_x" to="sensed_x.in2"/>
    <connect from="sus.pitch_top" to="sensed_pitch.in1"/> <connect from="n_pitch" to="sensed_pitch.in2"/>
    <connect from="sus.yaw_top" to="sensed_yaw.in1"/> <connect from="n_yaw" to="sensed_yaw.in2"/>
    <connect from="sensed_x.out" to="damp.x"/> <connect from="sensed_pitch.out" to="damp.pitch"/> <connect from="sensed_yaw.out" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_tm" to="optic.x"/>
    <connect from="front1" to="optic.front1"/> <connect from="front2" to="optic.front2"/>
    <connect from="back1" to="optic.back1"/> <connect from="back2" to="optic.back2"/>
    <connect from="sus.x_tm" to="x"/> <connect from="sus.pitch_tm" to="pitch"/> <connect from="sus.yaw_tm" to="yaw"/>
    <connect from="sensed_x.out" to="osem_x"/> <connect from="sensed_pitch.out" to="osem_pitch"/> <connect from="sensed_yaw.out" to="osem_yaw"/>
    <connect from="optic.F" to="F_light"/>
  </box>

  <box name="PendulumOptic">
    <param name="suspension" value="SuspensionSOS"/>  <!-- or SuspensionLOS -->
    <param name="T" value="0.03"/>
    <param name="loss" value="0"/>
    <param name="offset" value="0"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F"/> <input name="tau_pitch"/> <input name="tau_yaw"/>  <!-- on the optic: N, N·m -->
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>  <!-- OSEMs: m -->
    <output name="F_light"/>
    <optical name="front"/> <optical name="back"/>
    <block name="sus" type="{suspension}"/>
    <block name="optic" type="Mirror">
      <param name="T" value="T"/> <param name="loss" value="loss"/> <param name="offset" value="offset"/>
    </block>
    <block name="force" type="Sum"/>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F" to="force.in1"/> <connect from="optic.F" to="force.in2"/>
    <connect from="force.out" to="sus.F_x"/>
    <connect from="tau_pitch" to="sus.tau_pitch"/> <connect from="tau_yaw" to="sus.tau_yaw"/>
    <connect from="sus.x" to="optic.x"/>
    <connect from="front" to="optic.front"/> <connect from="optic.back" to="back"/>
    <connect from="sus.x" to="x"/> <connect from="sus.pitch" to="pitch"/> <connect from="sus.yaw" to="yaw"/>
    <connect from="sus.m1" to="m1"/> <connect from="sus.m2" to="m2"/> <connect from="sus.m3" to="m3"/> <connect from="sus.m4" to="m4"/>
    <connect from="optic.F" to="F_light"/>
  </box>
  <box name="PendulumSplitter">
    <param name="suspension" value="SuspensionSOS"/>  <!-- or SuspensionLOS -->
    <param name="T" value="0.5"/>
    <param name="loss" value="0"/>
    <param name="angle" value="45"/>      <!-- deg: of incidence -->
    <param name="offset" value="0"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F"/> <input name="tau_pitch"/> <input name="tau_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>
    <output name="F_light"/>
    <optical name="front1"/> <optical name="front2"/> <optical name="back1"/> <optical name="back2"/>
    <block name="sus" type="{suspension}"/>
    <block name="optic" type="BeamSplitter">
      <param name="T" value="T"/> <param name="loss" value="loss"/> <param name="angle" value="angle"/>
      <param name="offset" value="offset"/>
    </block>
    <block name="force" type="Sum"/>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F" to="force.in1"/> <connect from="optic.F" to="force.in2"/>
    <connect from="force.out" to="sus.F_x"/>
    <connect from="tau_pitch" to="sus.tau_pitch"/> <connect from="tau_yaw" to="sus.tau_yaw"/>
    <connect from="sus.x" to="optic.x"/>
    <connect from="front1" to="optic.front1"/> <connect from="front2" to="optic.front2"/>
    <connect from="back1" to="optic.back1"/> <connect from="back2" to="optic.back2"/>
    <connect from="sus.x" to="x"/> <connect from="sus.pitch" to="pitch"/> <connect from="sus.yaw" to="yaw"/>
    <connect from="sus.m1" to="m1"/> <connect from="sus.m2" to="m2"/> <connect from="sus.m3" to="m3"/> <connect from="sus.m4" to="m4"/>
    <connect from="optic.F" to="F_light"/>
  </box>
  <!-- SuspendedArm: a Fabry–Perot arm of two suspended optics facing each
       other across `length` — the ITM and the ETM each a box of this library
       that `suspension` names (QuadTestMass, TripleOptic or PendulumOptic:
       any with the common ports above). The light enters at `in` (the
       ITM's back) and leaves at `trans` (the ETM's back). Each optic's x is
       along its normal from its front (facing the arm) into it: the arm
       lengthens by x_itm + x_etm (`length`), and the light pushes each
       optic away from the arm (F_light_itm, F_light_etm).
       Inputs   ground_itm, ground_etm [m]  each suspension point (along
                its optic's normal); F_itm, F_etm [N] on each optic
       Outputs  x_itm, x_etm, length [m]; F_light_itm, F_light_etm [N] -->
  <box name="SuspendedArm">
    <param name="suspension" value="QuadTestMass"/>  <!-- or TripleOptic, PendulumOptic -->
    <param name="length" value="3994.5" range="(0, inf)"/>  <!-- m -->
    <param name="T_itm" value="0.014"/>
    <param name="T_etm" value="5e-6"/>
    <param name="loss" value="0"/>                    <!-- per reflection, each optic -->
    <param name="offset_itm" value="0"/> <param name="offset_etm" value="0"/>  <!-- m -->
    <input name="ground_itm"/> <input name="ground_etm"/>
    <input name="F_itm"/> <input name="F_etm"/>
    <output name="x_itm"/> <output name="x_etm"/> <output name="length"/>
    <output name="F_light_itm"/> <output name="F_light_etm"/>
    <optical name="in"/> <optical name="trans"/>
    <block name="itm" type="{suspension}">
      <param name="T" value="T_itm"/> <param name="loss" value="loss"/> <param name="offset" value="offset_itm"/>
    </block>
    <block name="etm" type="{suspension}">
      <param name="T" value="T_etm"/> <param name="loss" value="loss"/> <param name="offset" value="offset_etm"/>
    </block>
    <block name="arm" type="Space"><param name="length" value="length"/></block>
    <block name="change" type="Sum"/>
    <connect from="in" to="itm.back"/> <connect from="itm.front" to="arm.a"/>
    <connect from="arm.b" to="etm.front"/> <connect from="etm.back" to="trans"/>
    <connect from="ground_itm" to="itm.x_sp"/> <connect from="ground_etm" to="etm.x_sp"/>
    <connect from="F_itm" to="itm.F"/> <connect from="F_etm" to="etm.F"/>
    <connect from="itm.x" to="x_itm"/> <connect from="etm.x" to="x_etm"/>
    <connect from="itm.x" to="change.in1"/> <connect from="etm.x" to="change.in2"/>
    <connect from="change.out" to="length"/>
    <connect from="itm.F_light" to="F_light_itm"/> <connect from="etm.F_light" to="F_light_etm"/>
  </box>
</library>
