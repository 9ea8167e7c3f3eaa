<?xml version="1.0"?>
<!-- Multi-stage suspensions: pendulum chains of RigidBody stages, each
     hanging from the one above by its wires, stepped as one continuous
     system (engine/model/Continuous.h). docs/suspensions.md has the
     equations, the parameters and their sources.

     Parameters: LIGO's quadruple (test-mass) suspension as in the public
     Matlab model of 2005, quadopt.m ("QUAD file version 14", silica
     fibres, NAR May 2005) with its state-space builder ssmake4pv2eMB2.m and
     M. Barton's matrix elements symbexport4.m (repository
     ANUCentreGravitationalPhysics/Torpedo, matlab/gwincTOBA/bquad/). The
     longitudinal, pitch and yaw equations of that model are those of the
     RigidBody stages below, exactly: wires of length l inclined in the
     transverse plane (cos c), so each stage's pendulum length is c·l and its
     wires' tension T = g·(mass it carries); break-off points d above and
     below the centres of mass; wires clamped ±s apart along the beam, whose
     stretching (stiffness Y·π·r²/l per wire) and tension give the pitch
     coupling k_pitch between neighbours; transverse half-separations n at
     the two ends giving the yaw coupling. In that model the blades do not
     enter longitudinal, pitch or yaw (its blade terms couple vertical and
     roll only), and these boxes model no blades: vertical, transverse and
     roll are not modelled.

     LIGO's small-optic triple (HSTS) has no public builder or parameter
     file; TriplePendulum is the quadruple's lower three stages hung from a
     fixed point, DoublePendulum its lower two, so that each is a published
     parameter set. Give other values to model another suspension.

     Coordinates: x along the beam (m), pitch and yaw (rad), as RigidBody's;
     pitch here is the seed document's sense, the opposite of the Matlab
     model's (whose FFFLP matrix flips it). -->
<library name="multistage">

  <!-- WireStage: one body on its wires (the wires above it). -->
  <box name="WireStage">
    <param name="g" value="9.81" range="(0, inf)"/>
    <param name="m" value="39.6" range="(0, inf)"/>          <!-- kg -->
    <param name="I_pitch" value="0.4" range="(0, inf)"/>     <!-- kg·m² -->
    <param name="I_yaw" value="0.4" range="(0, inf)"/>       <!-- kg·m² -->
    <param name="m_below" value="0" range="[0, inf)"/>       <!-- kg hanging from this body -->
    <param name="d_below" value="0.001"/>   <!-- m: break-off of the wires below it, under its centre -->
    <param name="d_above" value="0.001"/>   <!-- m: break-off of its wires above its centre -->
    <param name="l_wire" value="0.6" range="(0, inf)"/>      <!-- m -->
    <param name="n_top" value="0.1712" range="[0, inf)"/>    <!-- m: transverse half-separation at the suspension point -->
    <param name="n_body" value="0.1712" range="[0, inf)"/>   <!-- m: at this body -->
    <param name="s" value="0.015" range="[0, inf)"/>         <!-- m: longitudinal half-separation (front/back) -->
    <param name="nw" value="4" range="(0, inf)"/>            <!-- wires -->
    <param name="r" value="200e-6" range="(0, inf)"/>        <!-- m: wire radius -->
    <param name="Y" value="7e10" range="(0, inf)"/>          <!-- Pa: Young's modulus -->
    <param name="c" value="sqrt(l_wire^2-(n_top-n_body)^2)/l_wire"/>
    <param name="T" value="g*(m+m_below)"/>
    <param name="k" value="Y*pi*r^2/l_wire*nw/2"/>
    <param name="k_pitch" value="2*c^2*k*s^2-c*T*s^2/l_wire+T*s^2/(c*l_wire)"/>
    <param name="k_yaw" value="T*(n_top*n_body+s^2)/(c*l_wire)+2*k*(n_top-n_body)^2*s^2/l_wire^2-T*(n_top-n_body)^2*s^2/(c*l_wire^3)"/>
    <input name="x_sp"/> <input name="pitch_sp"/> <input name="yaw_sp"/>
    <input name="F_x"/> <input name="tau_pitch"/> <input name="tau_yaw"/>
    <input name="F_load"/> <input name="tau_pitch_load"/> <input name="tau_yaw_load"/>
    <output name="x"/> <output name="pitch"/> <output name="yaw"/> <output name="x_low"/>
    <output name="F_sp"/> <output name="tau_pitch_sp"/> <output name="tau_yaw_sp"/>
    <block name="body" type="RigidBody">
      <param name="m" value="m"/>
      <param name="I_pitch" value="I_pitch"/>
      <param name="I_yaw" value="I_yaw"/>
      <param name="l" value="c*l_wire"/>
      <param name="b" value="d_above"/>
      <param name="R1" value="n_body"/>
      <param name="R2" value="k_yaw*c*l_wire/(T*n_body)"/>
      <param name="g" value="g"/>
      <param name="m_load" value="m_below"/>
      <param name="d_load" value="d_below"/>
      <param name="k_pitch" value="k_pitch"/>
    </block>
    <connect from="x_sp" to="body.x_sp"/> <connect from="pitch_sp" to="body.pitch_sp"/>
    <connect from="yaw_sp" to="body.yaw_sp"/>
    <connect from="F_x" to="body.F_x"/> <connect from="tau_pitch" to="body.tau_pitch"/>
    <connect from="tau_yaw" to="body.tau_yaw"/>
    <connect from="F_load" to="body.F_load"/> <connect from="tau_pitch_load" to="body.tau_pitch_load"/>
    <connect from="tau_yaw_load" to="body.tau_yaw_load"/>
    <connect from="body.x" to="x"/> <connect from="body.pitch" to="pitch"/> <connect from="body.yaw" to="yaw"/>
    <connect from="body.x_low" to="x_low"/> <connect from="body.F_sp" to="F_sp"/>
    <connect from="body.tau_pitch_sp" to="tau_pitch_sp"/> <connect from="body.tau_yaw_sp" to="tau_yaw_sp"/>
  </box>

  <!-- QuadPendulum: top mass (N), upper intermediate (1), penultimate (2)
       and test mass (3), undamped. quadopt.m v14 values. -->
  <box name="QuadPendulum">
    <param name="g" value="9.81" range="(0, inf)"/>
    <param name="mn" value="22.11" range="(0, inf)"/> <param name="Iny" value="0.0712" range="(0, inf)"/> <param name="Inz" value="0.4547" range="(0, inf)"/>
    <param name="m1" value="22.011" range="(0, inf)"/> <param name="I1y" value="0.0598" range="(0, inf)"/> <param name="I1z" value="0.5205" range="(0, inf)"/>
    <param name="ir" value="0.17" range="(0, inf)"/> <param name="ix" value="0.2" range="(0, inf)"/>
    <param name="m2" value="39.6" range="(0, inf)"/> <param name="I2y" value="m2*(ir^2/4+ix^2/12)" range="(0, inf)"/> <param name="I2z" value="I2y" range="(0, inf)"/>
    <param name="tr" value="0.17" range="(0, inf)"/> <param name="tx" value="0.2" range="(0, inf)"/>
    <param name="m3" value="39.6" range="(0, inf)"/> <param name="I3y" value="m3*(tr^2/4+tx^2/12)" range="(0, inf)"/> <param name="I3z" value="I3y" range="(0, inf)"/>
    <param name="ln" value="0.445" range="(0, inf)"/> <param name="l1" value="0.3085" range="(0, inf)"/> <param name="l2" value="0.341" range="(0, inf)"/> <param name="l3" value="0.6" range="(0, inf)"/>
    <param name="nwn" value="2" range="(0, inf)"/> <param name="nw1" value="4" range="(0, inf)"/> <param name="nw2" value="4" range="(0, inf)"/> <param name="nw3" value="4" range="(0, inf)"/>
    <param name="rn" value="540e-6" range="(0, inf)"/> <param name="r1" value="350e-6" range="(0, inf)"/> <param name="r2" value="310e-6" range="(0, inf)"/> <param name="r3" value="200e-6" range="(0, inf)"/>
    <param name="Y1" value="2.2e11" range="(0, inf)"/> <param name="Y2" value="2.2e11" range="(0, inf)"/> <param name="Y3" value="7e10" range="(0, inf)"/>
    <param name="dm" value="0.001"/> <param name="dn" value="0.001"/> <param name="d0" value="0.001"/>
    <param name="d1" value="0.001"/> <param name="d2" value="0.001"/> <param name="d3" value="0.001"/> <param name="d4" value="0.001"/>
    <param name="su" value="0.003" range="[0, inf)"/> <param name="si" value="0.003" range="[0, inf)"/> <param name="sl" value="0.015" range="[0, inf)"/>
    <param name="nn0" value="0.25" range="[0, inf)"/> <param name="nn1" value="0.09" range="[0, inf)"/> <param name="n0" value="0.2" range="[0, inf)"/> <param name="n1" value="0.06" range="[0, inf)"/>
    <param name="n2" value="0.14" range="[0, inf)"/> <param name="n3" value="ir+0.0062" range="[0, inf)"/> <param name="n4" value="tr+0.0012" range="[0, inf)"/> <param name="n5" value="tr+0.0012" range="[0, inf)"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_top"/> <input name="tau_pitch_top"/> <input name="tau_yaw_top"/>
    <input name="F_uim"/> <input name="tau_pitch_uim"/> <input name="tau_yaw_uim"/>
    <input name="F_pum"/> <input name="tau_pitch_pum"/> <input name="tau_yaw_pum"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/> <output name="pitch_top"/> <output name="yaw_top"/>
    <output name="x_uim"/> <output name="x_pum"/>
    <output name="x_tm"/> <output name="pitch_tm"/> <output name="yaw_tm"/>
    <block name="top" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="mn"/> <param name="I_pitch" value="Iny"/> <param name="I_yaw" value="Inz"/>
      <param name="m_below" value="m1+m2+m3"/> <param name="d_above" value="dm"/> <param name="d_below" value="dn"/>
      <param name="l_wire" value="ln"/> <param name="n_top" value="nn0"/> <param name="n_body" value="nn1"/> <param name="s" value="0"/>
      <param name="nw" value="nwn"/> <param name="r" value="rn"/> <param name="Y" value="Y1"/>
    </block>
    <block name="uim" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m1"/> <param name="I_pitch" value="I1y"/> <param name="I_yaw" value="I1z"/>
      <param name="m_below" value="m2+m3"/> <param name="d_above" value="d0"/> <param name="d_below" value="d1"/>
      <param name="l_wire" value="l1"/> <param name="n_top" value="n0"/> <param name="n_body" value="n1"/> <param name="s" value="su"/>
      <param name="nw" value="nw1"/> <param name="r" value="r1"/> <param name="Y" value="Y1"/>
    </block>
    <block name="pum" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m2"/> <param name="I_pitch" value="I2y"/> <param name="I_yaw" value="I2z"/>
      <param name="m_below" value="m3"/> <param name="d_above" value="d2"/> <param name="d_below" value="d3"/>
      <param name="l_wire" value="l2"/> <param name="n_top" value="n2"/> <param name="n_body" value="n3"/> <param name="s" value="si"/>
      <param name="nw" value="nw2"/> <param name="r" value="r2"/> <param name="Y" value="Y2"/>
    </block>
    <block name="tm" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m3"/> <param name="I_pitch" value="I3y"/> <param name="I_yaw" value="I3z"/>
      <param name="m_below" value="0"/> <param name="d_above" value="d4"/> <param name="d_below" value="0"/>
      <param name="l_wire" value="l3"/> <param name="n_top" value="n4"/> <param name="n_body" value="n5"/> <param name="s" value="sl"/>
      <param name="nw" value="nw3"/> <param name="r" value="r3"/> <param name="Y" value="Y3"/>
    </block>
    <connect from="x_sp" to="top.x_sp"/> <connect from="yaw_sp" to="top.yaw_sp"/>
    <connect from="F_top" to="top.F_x"/> <connect from="tau_pitch_top" to="top.tau_pitch"/>
    <connect from="tau_yaw_top" to="top.tau_yaw"/>
    <connect from="F_uim" to="uim.F_x"/> <connect from="tau_pitch_uim" to="uim.tau_pitch"/> <connect from="tau_yaw_uim" to="uim.tau_yaw"/>
    <connect from="F_pum" to="pum.F_x"/> <connect from="tau_pitch_pum" to="pum.tau_pitch"/> <connect from="tau_yaw_pum" to="pum.tau_yaw"/>
    <connect from="F_tm" to="tm.F_x"/> <connect from="tau_pitch_tm" to="tm.tau_pitch"/>
    <connect from="tau_yaw_tm" to="tm.tau_yaw"/>
    <!-- each stage hangs from the one above -->
    <connect from="top.x_low" to="uim.x_sp"/> <connect from="top.pitch" to="uim.pitch_sp"/> <connect from="top.yaw" to="uim.yaw_sp"/>
    <connect from="uim.F_sp" to="top.F_load"/> <connect from="uim.tau_pitch_sp" to="top.tau_pitch_load"/> <connect from="uim.tau_yaw_sp" to="top.tau_yaw_load"/>
    <connect from="uim.x_low" to="pum.x_sp"/> <connect from="uim.pitch" to="pum.pitch_sp"/> <connect from="uim.yaw" to="pum.yaw_sp"/>
    <connect from="pum.F_sp" to="uim.F_load"/> <connect from="pum.tau_pitch_sp" to="uim.tau_pitch_load"/> <connect from="pum.tau_yaw_sp" to="uim.tau_yaw_load"/>
    <connect from="pum.x_low" to="tm.x_sp"/> <connect from="pum.pitch" to="tm.pitch_sp"/> <connect from="pum.yaw" to="tm.yaw_sp"/>
    <connect from="tm.F_sp" to="pum.F_load"/> <connect from="tm.tau_pitch_sp" to="pum.tau_pitch_load"/> <connect from="tm.tau_yaw_sp" to="pum.tau_yaw_load"/>
    <connect from="top.x" to="x_top"/> <connect from="top.pitch" to="pitch_top"/> <connect from="top.yaw" to="yaw_top"/>
    <connect from="uim.x" to="x_uim"/> <connect from="pum.x" to="x_pum"/>
    <connect from="tm.x" to="x_tm"/> <connect from="tm.pitch" to="pitch_tm"/> <connect from="tm.yaw" to="yaw_tm"/>
  </box>

  <!-- TriplePendulum: the quadruple's upper intermediate, penultimate and
       test masses, the first on quadopt's stage-1 wires from a fixed point. -->
  <box name="TriplePendulum">
    <param name="g" value="9.81" range="(0, inf)"/>
    <param name="m1" value="22.011" range="(0, inf)"/> <param name="I1y" value="0.0598" range="(0, inf)"/> <param name="I1z" value="0.5205" range="(0, inf)"/>
    <param name="ir" value="0.17" range="(0, inf)"/> <param name="ix" value="0.2" range="(0, inf)"/>
    <param name="m2" value="39.6" range="(0, inf)"/> <param name="I2y" value="m2*(ir^2/4+ix^2/12)" range="(0, inf)"/> <param name="I2z" value="I2y" range="(0, inf)"/>
    <param name="tr" value="0.17" range="(0, inf)"/> <param name="tx" value="0.2" range="(0, inf)"/>
    <param name="m3" value="39.6" range="(0, inf)"/> <param name="I3y" value="m3*(tr^2/4+tx^2/12)" range="(0, inf)"/> <param name="I3z" value="I3y" range="(0, inf)"/>
    <param name="l1" value="0.3085" range="(0, inf)"/> <param name="l2" value="0.341" range="(0, inf)"/> <param name="l3" value="0.6" range="(0, inf)"/>
    <param name="nw1" value="4" range="(0, inf)"/> <param name="nw2" value="4" range="(0, inf)"/> <param name="nw3" value="4" range="(0, inf)"/>
    <param name="r1" value="350e-6" range="(0, inf)"/> <param name="r2" value="310e-6" range="(0, inf)"/> <param name="r3" value="200e-6" range="(0, inf)"/>
    <param name="Y1" value="2.2e11" range="(0, inf)"/> <param name="Y2" value="2.2e11" range="(0, inf)"/> <param name="Y3" value="7e10" range="(0, inf)"/>
    <param name="d0" value="0.001"/> <param name="d1" value="0.001"/> <param name="d2" value="0.001"/>
    <param name="d3" value="0.001"/> <param name="d4" value="0.001"/>
    <param name="su" value="0.003" range="[0, inf)"/> <param name="si" value="0.003" range="[0, inf)"/> <param name="sl" value="0.015" range="[0, inf)"/>
    <param name="n0" value="0.2" range="[0, inf)"/> <param name="n1" value="0.06" range="[0, inf)"/> <param name="n2" value="0.14" range="[0, inf)"/>
    <param name="n3" value="ir+0.0062" range="[0, inf)"/> <param name="n4" value="tr+0.0012" range="[0, inf)"/> <param name="n5" value="tr+0.0012" range="[0, inf)"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_top"/> <input name="tau_pitch_top"/> <input name="tau_yaw_top"/>
    <input name="F_pum"/> <input name="tau_pitch_pum"/> <input name="tau_yaw_pum"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/> <output name="pitch_top"/> <output name="yaw_top"/> <output name="x_pum"/>
    <output name="x_tm"/> <output name="pitch_tm"/> <output name="yaw_tm"/>
    <block name="top" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m1"/> <param name="I_pitch" value="I1y"/> <param name="I_yaw" value="I1z"/>
      <param name="m_below" value="m2+m3"/> <param name="d_above" value="d0"/> <param name="d_below" value="d1"/>
      <param name="l_wire" value="l1"/> <param name="n_top" value="n0"/> <param name="n_body" value="n1"/> <param name="s" value="su"/>
      <param name="nw" value="nw1"/> <param name="r" value="r1"/> <param name="Y" value="Y1"/>
    </block>
    <block name="pum" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m2"/> <param name="I_pitch" value="I2y"/> <param name="I_yaw" value="I2z"/>
      <param name="m_below" value="m3"/> <param name="d_above" value="d2"/> <param name="d_below" value="d3"/>
      <param name="l_wire" value="l2"/> <param name="n_top" value="n2"/> <param name="n_body" value="n3"/> <param name="s" value="si"/>
      <param name="nw" value="nw2"/> <param name="r" value="r2"/> <param name="Y" value="Y2"/>
    </block>
    <block name="tm" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m3"/> <param name="I_pitch" value="I3y"/> <param name="I_yaw" value="I3z"/>
      <param name="m_below" value="0"/> <param name="d_above" value="d4"/> <param name="d_below" value="0"/>
      <param name="l_wire" value="l3"/> <param name="n_top" value="n4"/> <param name="n_body" value="n5"/> <param name="s" value="sl"/>
      <param name="nw" value="nw3"/> <param name="r" value="r3"/> <param name="Y" value="Y3"/>
    </block>
    <connect from="x_sp" to="top.x_sp"/> <connect from="yaw_sp" to="top.yaw_sp"/>
    <connect from="F_top" to="top.F_x"/> <connect from="tau_pitch_top" to="top.tau_pitch"/>
    <connect from="tau_yaw_top" to="top.tau_yaw"/>
    <connect from="F_pum" to="pum.F_x"/> <connect from="tau_pitch_pum" to="pum.tau_pitch"/> <connect from="tau_yaw_pum" to="pum.tau_yaw"/>
    <connect from="F_tm" to="tm.F_x"/> <connect from="tau_pitch_tm" to="tm.tau_pitch"/>
    <connect from="tau_yaw_tm" to="tm.tau_yaw"/>
    <connect from="top.x_low" to="pum.x_sp"/> <connect from="top.pitch" to="pum.pitch_sp"/> <connect from="top.yaw" to="pum.yaw_sp"/>
    <connect from="pum.F_sp" to="top.F_load"/> <connect from="pum.tau_pitch_sp" to="top.tau_pitch_load"/> <connect from="pum.tau_yaw_sp" to="top.tau_yaw_load"/>
    <connect from="pum.x_low" to="tm.x_sp"/> <connect from="pum.pitch" to="tm.pitch_sp"/> <connect from="pum.yaw" to="tm.yaw_sp"/>
    <connect from="tm.F_sp" to="pum.F_load"/> <connect from="tm.tau_pitch_sp" to="pum.tau_pitch_load"/> <connect from="tm.tau_yaw_sp" to="pum.tau_yaw_load"/>
    <connect from="top.x" to="x_top"/> <connect from="top.pitch" to="pitch_top"/> <connect from="top.yaw" to="yaw_top"/>
    <connect from="pum.x" to="x_pum"/>
    <connect from="tm.x" to="x_tm"/> <connect from="tm.pitch" to="pitch_tm"/> <connect from="tm.yaw" to="yaw_tm"/>
  </box>

  <!-- DoublePendulum: the quadruple's penultimate and test masses, the
       first on quadopt's stage-2 wires from a fixed point. -->
  <box name="DoublePendulum">
    <param name="g" value="9.81" range="(0, inf)"/>
    <param name="ir" value="0.17" range="(0, inf)"/> <param name="ix" value="0.2" range="(0, inf)"/>
    <param name="m2" value="39.6" range="(0, inf)"/> <param name="I2y" value="m2*(ir^2/4+ix^2/12)" range="(0, inf)"/> <param name="I2z" value="I2y" range="(0, inf)"/>
    <param name="tr" value="0.17" range="(0, inf)"/> <param name="tx" value="0.2" range="(0, inf)"/>
    <param name="m3" value="39.6" range="(0, inf)"/> <param name="I3y" value="m3*(tr^2/4+tx^2/12)" range="(0, inf)"/> <param name="I3z" value="I3y" range="(0, inf)"/>
    <param name="l2" value="0.341" range="(0, inf)"/> <param name="l3" value="0.6" range="(0, inf)"/>
    <param name="nw2" value="4" range="(0, inf)"/> <param name="nw3" value="4" range="(0, inf)"/>
    <param name="r2" value="310e-6" range="(0, inf)"/> <param name="r3" value="200e-6" range="(0, inf)"/>
    <param name="Y2" value="2.2e11" range="(0, inf)"/> <param name="Y3" value="7e10" range="(0, inf)"/>
    <param name="d2" value="0.001"/> <param name="d3" value="0.001"/> <param name="d4" value="0.001"/>
    <param name="si" value="0.003" range="[0, inf)"/> <param name="sl" value="0.015" range="[0, inf)"/>
    <param name="n2" value="0.14" range="[0, inf)"/> <param name="n3" value="ir+0.0062" range="[0, inf)"/> <param name="n4" value="tr+0.0012" range="[0, inf)"/> <param name="n5" value="tr+0.0012" range="[0, inf)"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_top"/> <input name="tau_pitch_top"/> <input name="tau_yaw_top"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/> <output name="pitch_top"/> <output name="yaw_top"/>
    <output name="x_tm"/> <output name="pitch_tm"/> <output name="yaw_tm"/>
    <block name="top" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m2"/> <param name="I_pitch" value="I2y"/> <param name="I_yaw" value="I2z"/>
      <param name="m_below" value="m3"/> <param name="d_above" value="d2"/> <param name="d_below" value="d3"/>
      <param name="l_wire" value="l2"/> <param name="n_top" value="n2"/> <param name="n_body" value="n3"/> <param name="s" value="si"/>
      <param name="nw" value="nw2"/> <param name="r" value="r2"/> <param name="Y" value="Y2"/>
    </block>
    <block name="tm" type="WireStage">
      <param name="g" value="g"/> <param name="m" value="m3"/> <param name="I_pitch" value="I3y"/> <param name="I_yaw" value="I3z"/>
      <param name="m_below" value="0"/> <param name="d_above" value="d4"/> <param name="d_below" value="0"/>
      <param name="l_wire" value="l3"/> <param name="n_top" value="n4"/> <param name="n_body" value="n5"/> <param name="s" value="sl"/>
      <param name="nw" value="nw3"/> <param name="r" value="r3"/> <param name="Y" value="Y3"/>
    </block>
    <connect from="x_sp" to="top.x_sp"/> <connect from="yaw_sp" to="top.yaw_sp"/>
    <connect from="F_top" to="top.F_x"/> <connect from="tau_pitch_top" to="top.tau_pitch"/>
    <connect from="tau_yaw_top" to="top.tau_yaw"/>
    <connect from="F_tm" to="tm.F_x"/> <connect from="tau_pitch_tm" to="tm.tau_pitch"/>
    <connect from="tau_yaw_tm" to="tm.tau_yaw"/>
    <connect from="top.x_low" to="tm.x_sp"/> <connect from="top.pitch" to="tm.pitch_sp"/> <connect from="top.yaw" to="tm.yaw_sp"/>
    <connect from="tm.F_sp" to="top.F_load"/> <connect from="tm.tau_pitch_sp" to="top.tau_pitch_load"/> <connect from="tm.tau_yaw_sp" to="top.tau_yaw_load"/>
    <connect from="top.x" to="x_top"/> <connect from="top.pitch" to="pitch_top"/> <connect from="top.yaw" to="yaw_top"/>
    <connect from="tm.x" to="x_tm"/> <connect from="tm.pitch" to="pitch_tm"/> <connect from="tm.yaw" to="yaw_tm"/>
  </box>

  <!-- TopMassDamping: velocity damping of a top mass by its OSEMs, one
       digital filter per degree of freedom at the diagram's rate:
       F = −c·s/(1 + s/ωc)²·x (c in N·s/m, N·m·s/rad), ωc = 2π·f_roll.
       A digital loop: the filters sample the top mass and hold the force. -->
  <box name="TopMassDamping">
    <param name="c_x" value="60"/> <param name="c_pitch" value="1"/> <param name="c_yaw" value="2"/>
    <param name="f_roll" value="30"/>
    <input name="x"/> <input name="pitch"/> <input name="yaw"/>
    <output name="F_x"/> <output name="tau_pitch"/> <output name="tau_yaw"/>
    <block name="x_filter" type="Filter">
      <param name="zeros" value="0"/> <param name="poles" value="f_roll f_roll"/> <param name="plane" value="n"/>
      <param name="gain" value="-2*pi*c_x"/>
    </block>
    <block name="pitch_filter" type="Filter">
      <param name="zeros" value="0"/> <param name="poles" value="f_roll f_roll"/> <param name="plane" value="n"/>
      <param name="gain" value="-2*pi*c_pitch"/>
    </block>
    <block name="yaw_filter" type="Filter">
      <param name="zeros" value="0"/> <param name="poles" value="f_roll f_roll"/> <param name="plane" value="n"/>
      <param name="gain" value="-2*pi*c_yaw"/>
    </block>
    <connect from="x" to="x_filter.in"/> <connect from="pitch" to="pitch_filter.in"/> <connect from="yaw" to="yaw_filter.in"/>
    <connect from="x_filter.out" to="F_x"/> <connect from="pitch_filter.out" to="tau_pitch"/> <connect from="yaw_filter.out" to="tau_yaw"/>
  </box>

  <!-- QuadSuspension, TripleSuspension, DoubleSuspension: the pendulums
       with their top masses damped (TopMassDamping). Inputs: the ground
       (x_sp, yaw_sp) and the test mass's actuators. -->
  <box name="QuadSuspension">
    <param name="c_x" value="200"/> <param name="c_pitch" value="0.5"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/>
    <output name="pitch_top"/>
    <output name="yaw_top"/>
    <output name="x_tm"/>
    <output name="pitch_tm"/>
    <output name="yaw_tm"/>
    <output name="x_uim"/>
    <output name="x_pum"/>
    <block name="sus" type="QuadPendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_tm" to="sus.F_tm"/> <connect from="tau_pitch_tm" to="sus.tau_pitch_tm"/> <connect from="tau_yaw_tm" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="damp.x"/> <connect from="sus.pitch_top" to="damp.pitch"/> <connect from="sus.yaw_top" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_top" to="x_top"/>
    <connect from="sus.pitch_top" to="pitch_top"/>
    <connect from="sus.yaw_top" to="yaw_top"/>
    <connect from="sus.x_tm" to="x_tm"/>
    <connect from="sus.pitch_tm" to="pitch_tm"/>
    <connect from="sus.yaw_tm" to="yaw_tm"/>
    <connect from="sus.x_uim" to="x_uim"/>
    <connect from="sus.x_pum" to="x_pum"/>
  </box>
  <box name="TripleSuspension">
    <param name="c_x" value="100"/> <param name="c_pitch" value="1"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/>
    <output name="pitch_top"/>
    <output name="yaw_top"/>
    <output name="x_tm"/>
    <output name="pitch_tm"/>
    <output name="yaw_tm"/>
    <output name="x_pum"/>
    <block name="sus" type="TriplePendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_tm" to="sus.F_tm"/> <connect from="tau_pitch_tm" to="sus.tau_pitch_tm"/> <connect from="tau_yaw_tm" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="damp.x"/> <connect from="sus.pitch_top" to="damp.pitch"/> <connect from="sus.yaw_top" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_top" to="x_top"/>
    <connect from="sus.pitch_top" to="pitch_top"/>
    <connect from="sus.yaw_top" to="yaw_top"/>
    <connect from="sus.x_tm" to="x_tm"/>
    <connect from="sus.pitch_tm" to="pitch_tm"/>
    <connect from="sus.yaw_tm" to="yaw_tm"/>
    <connect from="sus.x_pum" to="x_pum"/>
  </box>
  <box name="DoubleSuspension">
    <param name="c_x" value="60"/> <param name="c_pitch" value="2"/> <param name="c_yaw" value="4"/>
    <input name="x_sp"/> <input name="yaw_sp"/>
    <input name="F_tm"/> <input name="tau_pitch_tm"/> <input name="tau_yaw_tm"/>
    <output name="x_top"/>
    <output name="pitch_top"/>
    <output name="yaw_top"/>
    <output name="x_tm"/>
    <output name="pitch_tm"/>
    <output name="yaw_tm"/>
    <block name="sus" type="DoublePendulum"/>
    <block name="damp" type="TopMassDamping">
      <param name="c_x" value="c_x"/> <param name="c_pitch" value="c_pitch"/> <param name="c_yaw" value="c_yaw"/>
    </block>
    <connect from="x_sp" to="sus.x_sp"/> <connect from="yaw_sp" to="sus.yaw_sp"/>
    <connect from="F_tm" to="sus.F_tm"/> <connect from="tau_pitch_tm" to="sus.tau_pitch_tm"/> <connect from="tau_yaw_tm" to="sus.tau_yaw_tm"/>
    <connect from="sus.x_top" to="damp.x"/> <connect from="sus.pitch_top" to="damp.pitch"/> <connect from="sus.yaw_top" to="damp.yaw"/>
    <connect from="damp.F_x" to="sus.F_top"/> <connect from="damp.tau_pitch" to="sus.tau_pitch_top"/> <connect from="damp.tau_yaw" to="sus.tau_yaw_top"/>
    <connect from="sus.x_top" to="x_top"/>
    <connect from="sus.pitch_top" to="pitch_top"/>
    <connect from="sus.yaw_top" to="yaw_top"/>
    <connect from="sus.x_tm" to="x_tm"/>
    <connect from="sus.pitch_tm" to="pitch_tm"/>
    <connect from="sus.yaw_tm" to="yaw_tm"/>
  </box>
</library>
