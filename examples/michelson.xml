<?xml version="1.0"?>
<!-- A Michelson interferometer built from optical components, with a Schnupp
     asymmetry (the X arm 10 cm longer than the Y arm) that lets the 45 MHz
     sidebands out of the dark port while the carrier stays dark: the
     difference of the arms (DARM) then shows at the dark port in the signal
     demodulated at 45 MHz, linearly and with its sign. The X end mirror is
     swept through 30 nm at 1 µm/s. docs/optics.md, "Interferometers from
     components". -->
<diagram name="michelson" rate="16384" duration="0.05">
  <block name="laser" type="Laser">
    <param name="power" value="1"/>
  </block>
  <block name="eom" type="Modulator">
    <param name="f_mod" value="45e6"/>
    <param name="depth" value="0.3"/>
  </block>
  <block name="bs" type="BeamSplitter">
    <param name="T" value="0.5"/>
  </block>
  <block name="lx" type="Space">
    <param name="length" value="5.05"/>
  </block>
  <block name="ly" type="Space">
    <param name="length" value="4.95"/>
  </block>
  <block name="mx" type="Mirror">
    <param name="T" value="1e-5"/>
  </block>
  <block name="my" type="Mirror">
    <param name="T" value="1e-5"/>
  </block>
  <block name="dark" type="Photodiode">
    <param name="f_demod" value="45e6"/>
    <param name="phase" value="0"/>
  </block>
  <block name="darm" type="Ramp">
    <param name="from" value="-1.5e-8"/>
    <param name="to" value="1.5e-8"/>
    <param name="duration" value="0.03"/>
    <param name="start" value="0.01"/>
  </block>
  <connect from="laser.out" to="eom.in"/>
  <connect from="eom.out" to="bs.front1"/>
  <connect from="bs.back1" to="lx.a"/>
  <connect from="lx.b" to="mx.front"/>
  <connect from="bs.front2" to="ly.a"/>
  <connect from="ly.b" to="my.front"/>
  <connect from="bs.back2" to="dark.in"/>
  <connect from="darm.out" to="mx.x"/>
  <probe name="darm" signal="darm.out"/>
  <probe name="P_dark" signal="dark.P"/>
  <probe name="I_dark" signal="dark.I"/>
  <probe name="Q_dark" signal="dark.Q"/>
</diagram>
