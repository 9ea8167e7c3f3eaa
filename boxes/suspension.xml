<?xml version="1.0"?>
<!-- The LIGO single-loop suspension: OSEM sensors, the controller's input
     matrix, damping filters and output matrix, and the coil actuators, as in
     Figure 10 of the seed document (§6). Units are SI; see docs/mirror-model.md.

     Signal chain (eqs. 91–96), x' = [x, Rm·θ, Rm·φ, x4]:
       m = U·x'            OsemSensors      (magnet positions, m)
       x' = U·m/4          InputMatrix      (eq. 92)
       C = G·x'            DampingController (eq. 93–94, G4 = 0)
       V = −U·C            OutputMatrix     (eq. 95)
       f = U·V/4           CoilDrivers      (eq. 96) → F_x = m·f1,
                           τ_pitch = I_pitch·f2/Rm, τ_yaw = I_yaw·f3/Rm
     so that the forces are f_x = −G1·x, f_θ = −G2·θ, f_φ = −G3·φ (eqs. 72–74). -->
<library name="suspension">

  <!-- OsemSensors: mirror coordinates → the four magnet positions m1…m4 (m),
       eqs. (75)–(81). Rm (m) is the lever of a magnet, half the distance
       between adjacent magnets (LOS: 0.085 m). -->
  <box name="OsemSensors">
    <param name="Rm" value="0.085"/>
    <input name="x"/>      <!-- m -->
    <input name="pitch"/>  <!-- rad -->
    <input name="yaw"/>    <!-- rad -->
    <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>  <!-- m -->
    <block name="U" type="Matrix">
      <param name="rows" value="1 Rm Rm; 1 Rm -Rm; 1 -Rm -Rm; 1 -Rm Rm"/>
    </block>
    <connect from="x" to="U.in1"/>
    <connect from="pitch" to="U.in2"/>
    <connect from="yaw" to="U.in3"/>
    <connect from="U.out1" to="m1"/>
    <connect from="U.out2" to="m2"/>
    <connect from="U.out3" to="m3"/>
    <connect from="U.out4" to="m4"/>
  </box>

  <!-- InputMatrix: m1…m4 → x1…x4 = U·m/4 (eq. 92): x1 = x, x2 = Rm·θ,
       x3 = Rm·φ (all m), x4 the bending of eq. (86), 0 for a rigid mirror. -->
  <box name="InputMatrix">
    <input name="m1"/> <input name="m2"/> <input name="m3"/> <input name="m4"/>
    <output name="x1"/> <output name="x2"/> <output name="x3"/> <output name="x4"/>
    <block name="U4" type="Matrix">
      <param name="rows" value="1/4 1/4 1/4 1/4; 1/4 1/4 -1/4 -1/4; 1/4 -1/4 -1/4 1/4; 1/4 -1/4 1/4 -1/4"/>
    </block>
    <connect from="m1" to="U4.in1"/>
    <connect from="m2" to="U4.in2"/>
    <connect from="m3" to="U4.in3"/>
    <connect from="m4" to="U4.in4"/>
    <connect from="U4.out1" to="x1"/>
    <connect from="U4.out2" to="x2"/>
    <connect from="U4.out3" to="x3"/>
    <connect from="U4.out4" to="x4"/>
  </box>

  <!-- DampingController: C_i = G_i(x_i) for i = 1…3 and C4 = 0 (eq. 94).
       G_i = g_i·F_i, F_i a foton design string. The default F_i is velocity
       sensing, F(s) ≈ s below its two 30 Hz poles, so g_i (1/s) is the
       velocity-damping rate: g = 2ω gives critical damping of a lone mode
       of angular frequency ω. C_i is in m/s² (a generalized acceleration). -->
  <box name="DampingController">
    <param name="g1" value="0"/>
    <param name="g2" value="0"/>
    <param name="g3" value="0"/>
    <param name="filter1" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter2" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter3" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <input name="x1"/> <input name="x2"/> <input name="x3"/> <input name="x4"/>
    <output name="C1"/> <output name="C2"/> <output name="C3"/> <output name="C4"/>
    <block name="G1" type="FilterBank">
      <param name="design" value="filter1"/><param name="gain" value="g1"/>
    </block>
    <block name="G2" type="FilterBank">
      <param name="design" value="filter2"/><param name="gain" value="g2"/>
    </block>
    <block name="G3" type="FilterBank">
      <param name="design" value="filter3"/><param name="gain" value="g3"/>
    </block>
    <block name="G4" type="Constant"><param name="value" value="0"/></block>
    <connect from="x1" to="G1.in"/>
    <connect from="x2" to="G2.in"/>
    <connect from="x3" to="G3.in"/>
    <connect from="G1.out" to="C1"/>
    <connect from="G2.out" to="C2"/>
    <connect from="G3.out" to="C3"/>
    <connect from="G4.out" to="C4"/>
  </box>

  <!-- OutputMatrix: C1…C4 → the four coil drives V = −U·C (eq. 95). -->
  <box name="OutputMatrix">
    <input name="C1"/> <input name="C2"/> <input name="C3"/> <input name="C4"/>
    <output name="V1"/> <output name="V2"/> <output name="V3"/> <output name="V4"/>
    <block name="mU" type="Matrix">
      <param name="rows" value="-1 -1 -1 -1; -1 -1 1 1; -1 1 1 -1; -1 1 -1 1"/>
    </block>
    <connect from="C1" to="mU.in1"/>
    <connect from="C2" to="mU.in2"/>
    <connect from="C3" to="mU.in3"/>
    <connect from="C4" to="mU.in4"/>
    <connect from="mU.out1" to="V1"/>
    <connect from="mU.out2" to="V2"/>
    <connect from="mU.out3" to="V3"/>
    <connect from="mU.out4" to="V4"/>
  </box>

  <!-- CoilDrivers: V1…V4 → generalized forces f = U·V/4 (eq. 96), given in
       the units RigidBody takes: F_x = m·f1 (N), tau_pitch = I_pitch·f2/Rm
       and tau_yaw = I_yaw·f3/Rm (N·m). The bending force f4 moves nothing. -->
  <box name="CoilDrivers">
    <param name="m" value="10.5"/>          <!-- kg -->
    <param name="I_pitch" value="0.0497656"/>  <!-- kg·m² -->
    <param name="I_yaw" value="0.0497656"/>    <!-- kg·m² -->
    <param name="Rm" value="0.085"/>        <!-- m -->
    <input name="V1"/> <input name="V2"/> <input name="V3"/> <input name="V4"/>
    <output name="F_x"/> <output name="tau_pitch"/> <output name="tau_yaw"/>
    <block name="f" type="Matrix">
      <param name="rows" value="m/4 m/4 m/4 m/4;
                               I_pitch/(4*Rm) I_pitch/(4*Rm) -I_pitch/(4*Rm) -I_pitch/(4*Rm);
                               I_yaw/(4*Rm) -I_yaw/(4*Rm) -I_yaw/(4*Rm) I_yaw/(4*Rm)"/>
    </block>
    <connect from="V1" to="f.in1"/>
    <connect from="V2" to="f.in2"/>
    <connect from="V3" to="f.in3"/>
    <connect from="V4" to="f.in4"/>
    <connect from="f.out1" to="F_x"/>
    <connect from="f.out2" to="tau_pitch"/>
    <connect from="f.out3" to="tau_yaw"/>
  </box>

  <!-- SuspendedMirror: a RigidBody in the damping loop of Figure 10.
       Inputs: x_sp (m), yaw_sp (rad) at the suspension point; F_x (N),
       tau_pitch, tau_yaw (N·m) external forces added to the coils'.
       Outputs: x (m), pitch, yaw (rad); m1…m4 the OSEM signals (m);
       F_x, tau_pitch, tau_yaw the coil forces. Geometry defaults: SOS. -->
  <box name="SuspendedMirror">
    <param name="m" value="0.24"/>
    <param name="R" value="0.038"/>
    <param name="H" value="0.025"/>
    <param name="l" value="0.248"/>
    <param name="b" value="9.85e-4"/>
    <param name="R1" value="7.92e-3"/>
    <param name="R2" value="3.80e-2"/>
    <param name="I" value="m*(3*R^2 + H^2)/12"/>   <!-- eq. (2) -->
    <param name="gamma_x" value="0"/>
    <param name="gamma_pitch" value="0"/>
    <param name="gamma_yaw" value="0"/>
    <param name="x0" value="0"/>
    <param name="pitch0" value="0"/>
    <param name="yaw0" value="0"/>
    <param name="Rm" value="0.026"/>
    <param name="g_x" value="0"/>
    <param name="g_pitch" value="0"/>
    <param name="g_yaw" value="0"/>
    <param name="filter_x" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_pitch" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_yaw" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_x"/> <input name="tau_pitch"/> <input name="tau_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/>
    <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>
    <output name="coil_F_x"/> <output name="coil_tau_pitch"/> <output name="coil_tau_yaw"/>

    <block name="mirror" type="RigidBody">
      <param name="m" value="m"/> <param name="R" value="R"/> <param name="H" value="H"/>
      <param name="l" value="l"/> <param name="b" value="b"/>
      <param name="R1" value="R1"/> <param name="R2" value="R2"/>
      <param name="I_pitch" value="I"/> <param name="I_yaw" value="I"/>
      <param name="gamma_x" value="gamma_x"/>
      <param name="gamma_pitch" value="gamma_pitch"/>
      <param name="gamma_yaw" value="gamma_yaw"/>
      <param name="x0" value="x0"/> <param name="pitch0" value="pitch0"/>
      <param name="yaw0" value="yaw0"/>
    </block>
    <block name="osem" type="OsemSensors"><param name="Rm" value="Rm"/></block>
    <block name="input" type="InputMatrix"/>
    <block name="control" type="DampingController">
      <param name="g1" value="g_x"/> <param name="g2" value="g_pitch"/>
      <param name="g3" value="g_yaw"/>
      <param name="filter1" value="filter_x"/> <param name="filter2" value="filter_pitch"/>
      <param name="filter3" value="filter_yaw"/>
    </block>
    <block name="output" type="OutputMatrix"/>
    <block name="coils" type="CoilDrivers">
      <param name="m" value="m"/> <param name="I_pitch" value="I"/>
      <param name="I_yaw" value="I"/> <param name="Rm" value="Rm"/>
    </block>
    <block name="force" type="Sum"/>
    <block name="torque_pitch" type="Sum"/>
    <block name="torque_yaw" type="Sum"/>

    <connect from="x_sp" to="mirror.x_sp"/>
    <connect from="yaw_sp" to="mirror.yaw_sp"/>
    <connect from="mirror.x" to="osem.x"/>
    <connect from="mirror.pitch" to="osem.pitch"/>
    <connect from="mirror.yaw" to="osem.yaw"/>
    <connect from="osem.m1" to="input.m1"/>
    <connect from="osem.m2" to="input.m2"/>
    <connect from="osem.m3" to="input.m3"/>
    <connect from="osem.m4" to="input.m4"/>
    <connect from="input.x1" to="control.x1"/>
    <connect from="input.x2" to="control.x2"/>
    <connect from="input.x3" to="control.x3"/>
    <connect from="input.x4" to="control.x4"/>
    <connect from="control.C1" to="output.C1"/>
    <connect from="control.C2" to="output.C2"/>
    <connect from="control.C3" to="output.C3"/>
    <connect from="control.C4" to="output.C4"/>
    <connect from="output.V1" to="coils.V1"/>
    <connect from="output.V2" to="coils.V2"/>
    <connect from="output.V3" to="coils.V3"/>
    <connect from="output.V4" to="coils.V4"/>
    <connect from="coils.F_x" to="force.in1"/>
    <connect from="F_x" to="force.in2"/>
    <connect from="coils.tau_pitch" to="torque_pitch.in1"/>
    <connect from="tau_pitch" to="torque_pitch.in2"/>
    <connect from="coils.tau_yaw" to="torque_yaw.in1"/>
    <connect from="tau_yaw" to="torque_yaw.in2"/>
    <connect from="force.out" to="mirror.F_x"/>
    <connect from="torque_pitch.out" to="mirror.tau_pitch"/>
    <connect from="torque_yaw.out" to="mirror.tau_yaw"/>

    <connect from="mirror.x" to="x"/>
    <connect from="mirror.pitch" to="pitch"/>
    <connect from="mirror.yaw" to="yaw"/>
    <connect from="osem.m1" to="m1"/>
    <connect from="osem.m2" to="m2"/>
    <connect from="osem.m3" to="m3"/>
    <connect from="osem.m4" to="m4"/>
    <connect from="coils.F_x" to="coil_F_x"/>
    <connect from="coils.tau_pitch" to="coil_tau_pitch"/>
    <connect from="coils.tau_yaw" to="coil_tau_yaw"/>
  </box>

  <!-- SuspensionSOS: the Small Optics Suspension (Tables 1-2) in its damping loop. Rm = 0.026 m is an assumption (magnets at 45 degrees near the 38 mm rim); the document gives Rm for LOS only. Pitch and yaw damped close to critical by default; position undamped (G1 = 0). -->
  <box name="SuspensionSOS">
    <param name="g_pitch" value="2*2*pi*0.77"/>
    <param name="g_yaw" value="2*2*pi*0.854"/>
    <param name="gamma_x" value="0"/>
    <param name="gamma_pitch" value="0"/>
    <param name="gamma_yaw" value="0"/>
    <param name="x0" value="0"/>
    <param name="pitch0" value="0"/>
    <param name="yaw0" value="0"/>
    <param name="g_x" value="0"/>
    <param name="filter_x" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_pitch" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_yaw" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="Rm" value="0.026"/>
    <input name="x_sp"/> <input name="yaw_sp"/> <input name="F_x"/> <input name="tau_pitch"/> <input name="tau_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/> <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>
    <output name="coil_F_x"/> <output name="coil_tau_pitch"/> <output name="coil_tau_yaw"/>
    <block name="sus" type="SuspendedMirror">
      <param name="m" value="0.24"/>
      <param name="R" value="0.038"/>
      <param name="H" value="0.025"/>
      <param name="l" value="0.248"/>
      <param name="b" value="9.85e-4"/>
      <param name="R1" value="7.92e-3"/>
      <param name="R2" value="3.80e-2"/>
      <param name="gamma_x" value="gamma_x"/>
      <param name="gamma_pitch" value="gamma_pitch"/>
      <param name="gamma_yaw" value="gamma_yaw"/>
      <param name="x0" value="x0"/>
      <param name="pitch0" value="pitch0"/>
      <param name="yaw0" value="yaw0"/>
      <param name="g_x" value="g_x"/>
      <param name="g_pitch" value="g_pitch"/>
      <param name="g_yaw" value="g_yaw"/>
      <param name="filter_x" value="filter_x"/>
      <param name="filter_pitch" value="filter_pitch"/>
      <param name="filter_yaw" value="filter_yaw"/>
      <param name="Rm" value="Rm"/>
    </block>
    <connect from="x_sp" to="sus.x_sp"/>
    <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_x" to="sus.F_x"/>
    <connect from="tau_pitch" to="sus.tau_pitch"/>
    <connect from="tau_yaw" to="sus.tau_yaw"/>
    <connect from="sus.x" to="x"/>
    <connect from="sus.pitch" to="pitch"/>
    <connect from="sus.yaw" to="yaw"/>
    <connect from="sus.m1" to="m1"/>
    <connect from="sus.m2" to="m2"/>
    <connect from="sus.m3" to="m3"/>
    <connect from="sus.m4" to="m4"/>
    <connect from="sus.coil_F_x" to="coil_F_x"/>
    <connect from="sus.coil_tau_pitch" to="coil_tau_pitch"/>
    <connect from="sus.coil_tau_yaw" to="coil_tau_yaw"/>
  </box>

  <!-- SuspensionLOS: the Large Optics Suspension (Tables 1-2) in its damping loop, Rm = 0.085 m (footnote 2). Pitch and yaw damped close to critical by default; position undamped (G1 = 0). -->
  <box name="SuspensionLOS">
    <param name="g_pitch" value="2*2*pi*0.59"/>
    <param name="g_yaw" value="2*2*pi*0.50"/>
    <param name="gamma_x" value="0"/>
    <param name="gamma_pitch" value="0"/>
    <param name="gamma_yaw" value="0"/>
    <param name="x0" value="0"/>
    <param name="pitch0" value="0"/>
    <param name="yaw0" value="0"/>
    <param name="g_x" value="0"/>
    <param name="filter_x" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_pitch" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="filter_yaw" value='zpk([0],[30;30],6.283185307179586,"n")'/>
    <param name="Rm" value="0.085"/>
    <input name="x_sp"/> <input name="yaw_sp"/> <input name="F_x"/> <input name="tau_pitch"/> <input name="tau_yaw"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/> <output name="m1"/> <output name="m2"/> <output name="m3"/> <output name="m4"/>
    <output name="coil_F_x"/> <output name="coil_tau_pitch"/> <output name="coil_tau_yaw"/>
    <block name="sus" type="SuspendedMirror">
      <param name="m" value="10.5"/>
      <param name="R" value="0.125"/>
      <param name="H" value="0.10"/>
      <param name="l" value="0.442"/>
      <param name="b" value="6.83e-3"/>
      <param name="R1" value="1.67e-2"/>
      <param name="R2" value="0.126"/>
      <param name="gamma_x" value="gamma_x"/>
      <param name="gamma_pitch" value="gamma_pitch"/>
      <param name="gamma_yaw" value="gamma_yaw"/>
      <param name="x0" value="x0"/>
      <param name="pitch0" value="pitch0"/>
      <param name="yaw0" value="yaw0"/>
      <param name="g_x" value="g_x"/>
      <param name="g_pitch" value="g_pitch"/>
      <param name="g_yaw" value="g_yaw"/>
      <param name="filter_x" value="filter_x"/>
      <param name="filter_pitch" value="filter_pitch"/>
      <param name="filter_yaw" value="filter_yaw"/>
      <param name="Rm" value="Rm"/>
    </block>
    <connect from="x_sp" to="sus.x_sp"/>
    <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_x" to="sus.F_x"/>
    <connect from="tau_pitch" to="sus.tau_pitch"/>
    <connect from="tau_yaw" to="sus.tau_yaw"/>
    <connect from="sus.x" to="x"/>
    <connect from="sus.pitch" to="pitch"/>
    <connect from="sus.yaw" to="yaw"/>
    <connect from="sus.m1" to="m1"/>
    <connect from="sus.m2" to="m2"/>
    <connect from="sus.m3" to="m3"/>
    <connect from="sus.m4" to="m4"/>
    <connect from="sus.coil_F_x" to="coil_F_x"/>
    <connect from="sus.coil_tau_pitch" to="coil_tau_pitch"/>
    <connect from="sus.coil_tau_yaw" to="coil_tau_yaw"/>
  </box>
</library>
