<?xml version="1.0"?>
<!-- Interferometers built from optical components (docs/optics.md,
     "Interferometers from components"): Michelson (below), PRFPMI and
     DRFPMI (Advanced LIGO's dual-recycled configuration, at the end).

     PRFPMI: a power-recycled Fabry–Perot Michelson, LIGO-like. The laser's
     light, phase-modulated at f_mod, passes the power-recycling mirror (PRM)
     to the beam splitter (BS), which sends it through to the X arm and
     reflects it to the Y arm; each arm is a Fabry–Perot cavity between an
     input (ITM) and an end test mass (ETM). The arms' carrier resonates;
     the recycling cavity (PRM to the ITMs, 57.65 m) resonates for the
     carrier and for the sidebands, which the arms reflect (f_mod is an odd
     multiple of half the arms' free spectral range). The Schnupp asymmetry
     lx − ly lets the sidebands out of the dark port (AS). A static DARM
     offset (ETMX +darm_offset, ETMY −darm_offset along their normals) lets
     a little carrier out too: the DC readout of DARM.

     Every mirror's x is along its normal from its front (reflecting) face
     into it. The ITMs and ETMs face their arms, so each arm lengthens by
     x_itm + x_etm: CARM = (Lx + Ly)/2, DARM = Lx − Ly. The PRM faces the BS
     (+x lengthens the recycling cavity, PRCL); the BS's front faces the
     PRM, and its x lengthens the round trip of the Y path, which it
     reflects, by 2·x·cos 45° (MICH = lx − ly). The forces F are along the same normals: the light pushes each test mass
     away from its arm.

     Inputs   x_prm, x_bs, x_itmx, x_itmy, x_etmx, x_etmy  [m]
              dnu [Hz]   the laser's frequency deviation
     Outputs  REFL_I, REFL_Q, REFL_DC   the light reflected to the laser, at f_mod
              POP_I, POP_Q, POP_DC      the recycling cavity's light (a pick-off)
              AS_I, AS_Q, AS_DC         the dark port
              TRX, TRY                  the power transmitted by each ETM  [W]
              F_prm, F_bs, F_itmx, F_itmy, F_etmx, F_etmy  [N]
-->
<library name="interferometers">
  <!-- Michelson: a laser, phase-modulated at f_mod, split by a beam splitter
       (transmitted to the X arm, reflected to the Y arm) between two end
       mirrors; lx − ly is the Schnupp asymmetry that lets the sidebands out
       of the dark port (AS). The mirrors' x is along their normals (away
       from the splitter: +x lengthens the arm).
       Inputs   x_bs, x_mx, x_my [m], dnu [Hz]
       Outputs  AS_DC, AS_I, AS_Q     the dark port, at f_mod and phase
                REFL_DC               the light back to the laser
                F_bs, F_mx, F_my [N] -->
  <box name="Michelson">
    <param name="power" value="1"/>           <!-- W -->
    <param name="lx" value="5.05"/>           <!-- m -->
    <param name="ly" value="4.95"/>           <!-- m -->
    <param name="f_mod" value="45e6"/>        <!-- Hz -->
    <param name="mod_depth" value="0.3"/>     <!-- rad -->
    <param name="T_bs" value="0.5"/>
    <param name="T_mirror" value="1e-5"/>
    <param name="phase" value="0"/>           <!-- deg, of AS_I and AS_Q -->

    <input name="x_bs"/> <input name="x_mx"/> <input name="x_my"/> <input name="dnu"/>
    <output name="AS_DC"/> <output name="AS_I"/> <output name="AS_Q"/> <output name="REFL_DC"/>
    <output name="F_bs"/> <output name="F_mx"/> <output name="F_my"/>

    <block name="laser" type="Laser"><param name="power" value="power"/></block>
    <block name="eom" type="Modulator">
      <param name="f_mod" value="f_mod"/> <param name="depth" value="mod_depth"/>
    </block>
    <block name="refl" type="Photodiode"/>
    <block name="bs" type="BeamSplitter"><param name="T" value="T_bs"/></block>
    <block name="sx" type="Space"><param name="length" value="lx"/></block>
    <block name="sy" type="Space"><param name="length" value="ly"/></block>
    <block name="mx" type="Mirror"><param name="T" value="T_mirror"/></block>
    <block name="my" type="Mirror"><param name="T" value="T_mirror"/></block>
    <block name="as" type="Photodiode">
      <param name="f_demod" value="f_mod"/> <param name="phase" value="phase"/>
    </block>

    <connect from="laser.out" to="eom.in"/>
    <connect from="eom.out" to="refl.out"/>
    <connect from="refl.in" to="bs.front1"/>
    <connect from="bs.back1" to="sx.a"/>
    <connect from="sx.b" to="mx.front"/>
    <connect from="bs.front2" to="sy.a"/>
    <connect from="sy.b" to="my.front"/>
    <connect from="bs.back2" to="as.in"/>

    <connect from="x_bs" to="bs.x"/> <connect from="x_mx" to="mx.x"/>
    <connect from="x_my" to="my.x"/> <connect from="dnu" to="laser.dnu"/>
    <connect from="as.P" to="AS_DC"/> <connect from="as.I" to="AS_I"/>
    <connect from="as.Q" to="AS_Q"/> <connect from="refl.P" to="REFL_DC"/>
    <connect from="bs.F" to="F_bs"/> <connect from="mx.F" to="F_mx"/> <connect from="my.F" to="F_my"/>
  </box>

  <box name="PRFPMI">
    <param name="power" value="1"/>                 <!-- W -->
    <param name="L_arm" value="3994.5"/>            <!-- m -->
    <param name="l_prm" value="52.8"/>              <!-- m, PRM to BS -->
    <param name="lx" value="4.89"/>                 <!-- m, BS to ITMX -->
    <param name="ly" value="4.81"/>                 <!-- m, BS to ITMY -->
    <param name="f_mod" value="242.5*299792458/(2*L_arm)"/>  <!-- Hz, anti-resonant in the arms -->
    <param name="mod_depth" value="0.3"/>           <!-- rad -->
    <param name="mod_accuracy" value="1e-6"/>       <!-- the power left in the orders dropped -->
    <param name="T_prm" value="0.03"/>
    <param name="T_itm" value="0.014"/>
    <param name="T_etm" value="5e-6"/>
    <param name="loss" value="3e-5"/>               <!-- per test-mass reflection -->
    <param name="darm_offset" value="1e-11"/>       <!-- m, for the DC readout -->
    <!-- Static displacements added to each optic's x (m): the operating
         point moved (a static DOF offset, or optics that hang elsewhere). -->
    <param name="offset_prm" value="0"/> <param name="offset_bs" value="0"/>
    <param name="offset_itmx" value="0"/> <param name="offset_itmy" value="0"/>
    <param name="offset_etmx" value="0"/> <param name="offset_etmy" value="0"/>
    <param name="phase_refl" value="0"/>            <!-- deg -->
    <param name="phase_pop" value="0"/>             <!-- deg -->
    <param name="phase_as" value="0"/>              <!-- deg -->
    <param name="shot_noise" value="0"/>           <!-- 1: every photodiode's shot noise -->
    <param name="substeps" value="16"/>             <!-- of the light per step (0: as its loops need) -->

    <input name="x_prm"/> <input name="x_bs"/> <input name="x_itmx"/> <input name="x_itmy"/>
    <input name="x_etmx"/> <input name="x_etmy"/> <input name="dnu"/>
    <output name="REFL_I"/> <output name="REFL_Q"/> <output name="REFL_DC"/>
    <output name="POP_I"/> <output name="POP_Q"/> <output name="POP_DC"/>
    <output name="AS_I"/> <output name="AS_Q"/> <output name="AS_DC"/>
    <output name="TRX"/> <output name="TRY"/>
    <output name="F_prm"/> <output name="F_bs"/> <output name="F_itmx"/> <output name="F_itmy"/>
    <output name="F_etmx"/> <output name="F_etmy"/>

    <block name="laser" type="Laser">
      <param name="power" value="power"/> <param name="substeps" value="substeps"/>
    </block>
    <block name="eom" type="Modulator">
      <param name="f_mod" value="f_mod"/> <param name="depth" value="mod_depth"/>
      <param name="accuracy" value="mod_accuracy"/>
    </block>
    <block name="refl" type="Photodiode">
      <param name="f_demod" value="f_mod"/> <param name="phase" value="phase_refl"/>
      <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="prm" type="Mirror">
      <param name="T" value="T_prm"/> <param name="offset" value="offset_prm"/>
    </block>
    <block name="pop" type="Photodiode">
      <param name="f_demod" value="f_mod"/> <param name="phase" value="phase_pop"/>
      <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="prc" type="Space"><param name="length" value="l_prm"/></block>
    <block name="bs" type="BeamSplitter">
      <param name="T" value="0.5"/> <param name="offset" value="offset_bs"/>
    </block>
    <block name="sx" type="Space"><param name="length" value="lx"/></block>
    <block name="sy" type="Space"><param name="length" value="ly"/></block>
    <block name="itmx" type="Mirror">
      <param name="T" value="T_itm"/> <param name="loss" value="loss"/>
      <param name="offset" value="offset_itmx"/>
    </block>
    <block name="itmy" type="Mirror">
      <param name="T" value="T_itm"/> <param name="loss" value="loss"/>
      <param name="offset" value="offset_itmy"/>
    </block>
    <block name="armx" type="Space"><param name="length" value="L_arm"/></block>
    <block name="army" type="Space"><param name="length" value="L_arm"/></block>
    <block name="etmx" type="Mirror">
      <param name="T" value="T_etm"/> <param name="loss" value="loss"/>
      <param name="offset" value="darm_offset + offset_etmx"/>
    </block>
    <block name="etmy" type="Mirror">
      <param name="T" value="T_etm"/> <param name="loss" value="loss"/>
      <param name="offset" value="-darm_offset + offset_etmy"/>
    </block>
    <block name="as" type="Photodiode">
      <param name="f_demod" value="f_mod"/> <param name="phase" value="phase_as"/>
      <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="trx" type="Photodiode"><param name="shot_noise" value="shot_noise"/></block>
    <block name="try" type="Photodiode"><param name="shot_noise" value="shot_noise"/></block>

    <!-- the light -->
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

    <!-- the signals -->
    <connect from="x_prm" to="prm.x"/> <connect from="x_bs" to="bs.x"/>
    <connect from="x_itmx" to="itmx.x"/> <connect from="x_itmy" to="itmy.x"/>
    <connect from="x_etmx" to="etmx.x"/> <connect from="x_etmy" to="etmy.x"/>
    <connect from="dnu" to="laser.dnu"/>
    <connect from="refl.I" to="REFL_I"/> <connect from="refl.Q" to="REFL_Q"/>
    <connect from="refl.P" to="REFL_DC"/>
    <connect from="pop.I" to="POP_I"/> <connect from="pop.Q" to="POP_Q"/>
    <connect from="pop.P" to="POP_DC"/>
    <connect from="as.I" to="AS_I"/> <connect from="as.Q" to="AS_Q"/>
    <connect from="as.P" to="AS_DC"/>
    <connect from="trx.P" to="TRX"/> <connect from="try.P" to="TRY"/>
    <connect from="prm.F" to="F_prm"/> <connect from="bs.F" to="F_bs"/>
    <connect from="itmx.F" to="F_itmx"/> <connect from="itmy.F" to="F_itmy"/>
    <connect from="etmx.F" to="F_etmx"/> <connect from="etmy.F" to="F_etmy"/>
  </box>
  <!-- DRFPMI: Advanced LIGO's dual-recycled Fabry–Perot Michelson — the
       PRFPMI above with a signal-recycling mirror (SRM) at the dark port and
       the laser modulated at two frequencies, f1 (anti-resonant in the
       arms, resonant in the power-recycling cavity) and f2 = 5·f1 (resonant
       in both recycling cavities, reaching the signal-recycling cavity
       through the Schnupp asymmetry). The SRM's microscopic position
       (srm_tuning, m along its normal) is set for resonant sideband
       extraction: the signal-recycling cavity widens DARM's line from the
       arm's pole (42 Hz) to several hundred hertz. Each photodiode reads
       the beam at both frequencies (REFL9 and REFL45 are one beam).

       The SRM faces the BS: +x lengthens the signal-recycling cavity
       (SRCL); the other optics as in PRFPMI.

       Inputs   x_prm, x_bs, x_srm, x_itmx, x_itmy, x_etmx, x_etmy  [m]
                dnu [Hz]
       Outputs  REFL9_I, REFL9_Q, REFL45_I, REFL45_Q, REFL_DC
                POP9_I, POP9_Q, POP45_I, POP45_Q, POP_DC
                AS45_I, AS45_Q, AS_DC   the light through the SRM
                TRX, TRY  [W]
                F_prm, F_bs, F_srm, F_itmx, F_itmy, F_etmx, F_etmy  [N] -->
  <box name="DRFPMI">
    <param name="power" value="1"/>                 <!-- W -->
    <param name="L_arm" value="3994.5"/>            <!-- m -->
    <param name="l_prm" value="52.8"/>              <!-- m, PRM to BS -->
    <param name="l_srm" value="51.1"/>              <!-- m, BS to SRM: f2 resonant in the 55.95 m cavity -->
    <param name="lx" value="4.89"/>                 <!-- m, BS to ITMX -->
    <param name="ly" value="4.81"/>                 <!-- m, BS to ITMY -->
    <param name="f1" value="242.5*299792458/(2*L_arm)"/>  <!-- Hz, 9.100 MHz -->
    <param name="f2" value="5*f1"/>                 <!-- Hz, 45.50 MHz -->
    <param name="depth1" value="0.2"/>              <!-- rad -->
    <param name="depth2" value="0.2"/>              <!-- rad -->
    <param name="mod_accuracy" value="1e-4"/>       <!-- the power left in the orders dropped, each modulator -->
    <param name="T_prm" value="0.03"/>
    <param name="T_srm" value="0.35"/>
    <param name="T_itm" value="0.014"/>
    <param name="T_etm" value="5e-6"/>
    <param name="loss" value="3e-5"/>               <!-- per test-mass reflection -->
    <param name="darm_offset" value="1e-11"/>       <!-- m, for the DC readout -->
    <param name="srm_tuning" value="1.064e-6/4"/>   <!-- m: a quarter wave, resonant sideband extraction -->
    <param name="offset_prm" value="0"/> <param name="offset_bs" value="0"/> <param name="offset_srm" value="0"/>
    <param name="offset_itmx" value="0"/> <param name="offset_itmy" value="0"/>
    <param name="offset_etmx" value="0"/> <param name="offset_etmy" value="0"/>
    <param name="phase_refl9" value="0"/> <param name="phase_refl45" value="0"/>   <!-- deg -->
    <param name="phase_pop9" value="0"/> <param name="phase_pop45" value="0"/>     <!-- deg -->
    <param name="phase_as45" value="0"/>                                           <!-- deg -->
    <param name="shot_noise" value="0"/>            <!-- 1: every photodiode's shot noise -->
    <param name="substeps" value="16"/>             <!-- of the light per step (0: as its loops need) -->

    <input name="x_prm"/> <input name="x_bs"/> <input name="x_srm"/> <input name="x_itmx"/> <input name="x_itmy"/>
    <input name="x_etmx"/> <input name="x_etmy"/> <input name="dnu"/>
    <output name="REFL9_I"/> <output name="REFL9_Q"/> <output name="REFL45_I"/> <output name="REFL45_Q"/>
    <output name="REFL_DC"/>
    <output name="POP9_I"/> <output name="POP9_Q"/> <output name="POP45_I"/> <output name="POP45_Q"/>
    <output name="POP_DC"/>
    <output name="AS45_I"/> <output name="AS45_Q"/> <output name="AS_DC"/>
    <output name="TRX"/> <output name="TRY"/>
    <output name="F_prm"/> <output name="F_bs"/> <output name="F_srm"/> <output name="F_itmx"/> <output name="F_itmy"/>
    <output name="F_etmx"/> <output name="F_etmy"/>

    <block name="laser" type="Laser">
      <param name="power" value="power"/> <param name="substeps" value="substeps"/>
    </block>
    <block name="eom1" type="Modulator">
      <param name="f_mod" value="f1"/> <param name="depth" value="depth1"/> <param name="accuracy" value="mod_accuracy"/>
    </block>
    <block name="eom2" type="Modulator">
      <param name="f_mod" value="f2"/> <param name="depth" value="depth2"/> <param name="accuracy" value="mod_accuracy"/>
    </block>
    <block name="refl45" type="Photodiode">
      <param name="f_demod" value="f2"/> <param name="phase" value="phase_refl45"/> <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="refl9" type="Photodiode">
      <param name="f_demod" value="f1"/> <param name="phase" value="phase_refl9"/> <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="prm" type="Mirror"><param name="T" value="T_prm"/> <param name="offset" value="offset_prm"/></block>
    <block name="pop9" type="Photodiode">
      <param name="f_demod" value="f1"/> <param name="phase" value="phase_pop9"/> <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="pop45" type="Photodiode">
      <param name="f_demod" value="f2"/> <param name="phase" value="phase_pop45"/> <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="prc" type="Space"><param name="length" value="l_prm"/></block>
    <block name="bs" type="BeamSplitter"><param name="T" value="0.5"/> <param name="offset" value="offset_bs"/></block>
    <block name="sx" type="Space"><param name="length" value="lx"/></block>
    <block name="sy" type="Space"><param name="length" value="ly"/></block>
    <block name="itmx" type="Mirror">
      <param name="T" value="T_itm"/> <param name="loss" value="loss"/> <param name="offset" value="offset_itmx"/>
    </block>
    <block name="itmy" type="Mirror">
      <param name="T" value="T_itm"/> <param name="loss" value="loss"/> <param name="offset" value="offset_itmy"/>
    </block>
    <block name="armx" type="Space"><param name="length" value="L_arm"/></block>
    <block name="army" type="Space"><param name="length" value="L_arm"/></block>
    <block name="etmx" type="Mirror">
      <param name="T" value="T_etm"/> <param name="loss" value="loss"/> <param name="offset" value="darm_offset + offset_etmx"/>
    </block>
    <block name="etmy" type="Mirror">
      <param name="T" value="T_etm"/> <param name="loss" value="loss"/> <param name="offset" value="-darm_offset + offset_etmy"/>
    </block>
    <block name="src" type="Space"><param name="length" value="l_srm"/></block>
    <block name="srm" type="Mirror">
      <param name="T" value="T_srm"/> <param name="offset" value="srm_tuning + offset_srm"/>
    </block>
    <block name="as" type="Photodiode">
      <param name="f_demod" value="f2"/> <param name="phase" value="phase_as45"/> <param name="shot_noise" value="shot_noise"/>
    </block>
    <block name="trx" type="Photodiode"><param name="shot_noise" value="shot_noise"/></block>
    <block name="try" type="Photodiode"><param name="shot_noise" value="shot_noise"/></block>

    <!-- the light -->
    <connect from="laser.out" to="eom1.in"/> <connect from="eom1.out" to="eom2.in"/>
    <connect from="eom2.out" to="refl45.out"/> <connect from="refl45.in" to="refl9.out"/>
    <connect from="refl9.in" to="prm.back"/>
    <connect from="prm.front" to="pop9.in"/> <connect from="pop9.out" to="pop45.in"/>
    <connect from="pop45.out" to="prc.a"/>
    <connect from="prc.b" to="bs.front1"/>
    <connect from="bs.back1" to="sx.a"/> <connect from="sx.b" to="itmx.back"/>
    <connect from="itmx.front" to="armx.a"/> <connect from="armx.b" to="etmx.front"/>
    <connect from="etmx.back" to="trx.in"/>
    <connect from="bs.front2" to="sy.a"/> <connect from="sy.b" to="itmy.back"/>
    <connect from="itmy.front" to="army.a"/> <connect from="army.b" to="etmy.front"/>
    <connect from="etmy.back" to="try.in"/>
    <connect from="bs.back2" to="src.a"/> <connect from="src.b" to="srm.front"/>
    <connect from="srm.back" to="as.in"/>

    <!-- the signals -->
    <connect from="x_prm" to="prm.x"/> <connect from="x_bs" to="bs.x"/> <connect from="x_srm" to="srm.x"/>
    <connect from="x_itmx" to="itmx.x"/> <connect from="x_itmy" to="itmy.x"/>
    <connect from="x_etmx" to="etmx.x"/> <connect from="x_etmy" to="etmy.x"/>
    <connect from="dnu" to="laser.dnu"/>
    <connect from="refl9.I" to="REFL9_I"/> <connect from="refl9.Q" to="REFL9_Q"/>
    <connect from="refl45.I" to="REFL45_I"/> <connect from="refl45.Q" to="REFL45_Q"/>
    <connect from="refl9.P" to="REFL_DC"/>
    <connect from="pop9.I" to="POP9_I"/> <connect from="pop9.Q" to="POP9_Q"/>
    <connect from="pop45.I" to="POP45_I"/> <connect from="pop45.Q" to="POP45_Q"/>
    <connect from="pop9.P" to="POP_DC"/>
    <connect from="as.I" to="AS45_I"/> <connect from="as.Q" to="AS45_Q"/> <connect from="as.P" to="AS_DC"/>
    <connect from="trx.P" to="TRX"/> <connect from="try.P" to="TRY"/>
    <connect from="prm.F" to="F_prm"/> <connect from="bs.F" to="F_bs"/> <connect from="srm.F" to="F_srm"/>
    <connect from="itmx.F" to="F_itmx"/> <connect from="itmy.F" to="F_itmy"/>
    <connect from="etmx.F" to="F_etmx"/> <connect from="etmy.F" to="F_etmy"/>
  </box>
</library>
