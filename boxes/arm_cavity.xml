<?xml version="1.0"?>
<!-- An interferometer arm: a Fabry–Perot cavity between two suspended
     mirrors of the suspension library (docs/optics.md).

     The input test mass (ITM) and the end test mass (ETM) are each a
     SuspensionLOS — the Large Optics Suspension of the seed document, its
     pitch and yaw damped by the local controller, and here its position too
     (g_x, velocity damping through the same OSEM chain) — or whichever
     suspension box of the same ports the parameter `suspension` names
     (SuspensionSOS: the small optics). Both mirrors' x and
     the ground inputs are measured along the beam, from the ITM towards the
     ETM, so the cavity lengthens by x_etm − x_itm. The light's radiation
     pressure pushes them apart: F_in drives the ITM, F_end the ETM.

     Inputs   ground_itm, ground_etm  [m]  each suspension point along the beam
              force_etm               [N]  a force on the ETM (its coils:
                                           the length control)
              dnu                     [Hz] the laser's frequency deviation
     Outputs  P_circ, P_trans, P_refl, pdh_I, pdh_Q [W]   the cavity's
              x_itm, x_etm            [m]  the mirrors' positions
              length                  [m]  x_etm − x_itm, the cavity's change
-->
<library name="arm_cavity">
  <include file="suspension.xml"/>

  <box name="ArmCavity">
    <!-- A LIGO-like 4 km arm of finesse about 200 (2π/(T_in + T_end)). -->
    <param name="suspension" value="SuspensionLOS"/>
    <param name="length" value="3994.5"/>
    <param name="power" value="1"/>
    <param name="T_in" value="0.03"/>
    <param name="T_end" value="5e-6"/>
    <param name="loss_in" value="0"/>
    <param name="loss_end" value="0"/>
    <param name="f_mod" value="9.1e6"/>
    <param name="mod_depth" value="0.3"/>
    <param name="demod_phase" value="-90"/>
    <!-- The sidebands' highest order kept: 2·f_mod is 485.0015 free spectral
         ranges, so the second-order sidebands resonate with the carrier. -->
    <param name="order" value="2"/>
    <param name="offset" value="0"/>
    <!-- Local damping of each mirror's position (1/s): about critical for
         the 0.75 Hz pendulum mode at 2·2π·0.75·0.5. -->
    <param name="g_x" value="2*2*pi*0.75*0.5"/>
    <param name="x0_itm" value="0"/>
    <param name="x0_etm" value="0"/>

    <input name="ground_itm"/> <input name="ground_etm"/>
    <input name="force_etm"/> <input name="dnu"/>
    <output name="P_circ"/> <output name="P_trans"/> <output name="P_refl"/>
    <output name="pdh_I"/> <output name="pdh_Q"/>
    <output name="x_itm"/> <output name="x_etm"/> <output name="length"/>

    <block name="itm" type="{suspension}">
      <param name="g_x" value="g_x"/> <param name="x0" value="x0_itm"/>
    </block>
    <block name="etm" type="{suspension}">
      <param name="g_x" value="g_x"/> <param name="x0" value="x0_etm"/>
    </block>
    <block name="cavity" type="FabryPerot">
      <param name="length" value="length"/> <param name="power" value="power"/>
      <param name="T_in" value="T_in"/> <param name="T_end" value="T_end"/>
      <param name="loss_in" value="loss_in"/> <param name="loss_end" value="loss_end"/>
      <param name="f_mod" value="f_mod"/> <param name="mod_depth" value="mod_depth"/>
      <param name="demod_phase" value="demod_phase"/> <param name="offset" value="offset"/>
      <param name="order" value="order"/>
    </block>
    <block name="etm_force" type="Sum"/>
    <!-- yaw of the suspension points and applied torques: none here -->
    <block name="zero" type="Constant"><param name="value" value="0"/></block>
    <block name="change" type="Sum"><param name="signs" value="+-"/></block>

    <connect from="ground_itm" to="itm.x_sp"/>
    <connect from="ground_etm" to="etm.x_sp"/>
    <connect from="zero.out" to="itm.yaw_sp"/>
    <connect from="zero.out" to="itm.tau_pitch"/>
    <connect from="zero.out" to="itm.tau_yaw"/>
    <connect from="zero.out" to="etm.yaw_sp"/>
    <connect from="zero.out" to="etm.tau_pitch"/>
    <connect from="zero.out" to="etm.tau_yaw"/>
    <connect from="itm.x" to="cavity.x_in"/>
    <connect from="etm.x" to="cavity.x_end"/>
    <connect from="dnu" to="cavity.dnu"/>
    <connect from="cavity.F_in" to="itm.F_x"/>
    <connect from="cavity.F_end" to="etm_force.in1"/>
    <connect from="force_etm" to="etm_force.in2"/>
    <connect from="etm_force.out" to="etm.F_x"/>
    <connect from="etm.x" to="change.in1"/>
    <connect from="itm.x" to="change.in2"/>

    <connect from="cavity.P_circ" to="P_circ"/>
    <connect from="cavity.P_trans" to="P_trans"/>
    <connect from="cavity.P_refl" to="P_refl"/>
    <connect from="cavity.pdh_I" to="pdh_I"/>
    <connect from="cavity.pdh_Q" to="pdh_Q"/>
    <connect from="itm.x" to="x_itm"/>
    <connect from="etm.x" to="x_etm"/>
    <connect from="change.out" to="length"/>
  </box>
</library>
