<?xml version="1.0"?>
<!-- A Michelson interferometer of the box library (boxes/interferometers.xml),
     built from optical components, with a Schnupp asymmetry (the X arm 10 cm
     longer than the Y arm) that lets the 45 MHz sidebands out of the dark
     port while the carrier stays dark: the difference of the arms (DARM)
     then shows at the dark port in the signal demodulated at 45 MHz,
     linearly and with its sign. The X end mirror is swept through 30 nm at
     1 µm/s. docs/optics.md, "Interferometers from components". -->
<diagram name="michelson" rate="16384" duration="0.05">
  <include file="interferometers.xml"/>
  <block name="ifo" type="Michelson"/>
  <block name="darm" type="Ramp">
    <param name="from" value="-1.5e-8"/>
    <param name="to" value="1.5e-8"/>
    <param name="duration" value="0.03"/>
    <param name="start" value="0.01"/>
  </block>
  <block name="zero" type="Constant"><param name="value" value="0"/></block>
  <connect from="darm.out" to="ifo.x_mx"/>
  <connect from="zero.out" to="ifo.x_my"/>
  <connect from="zero.out" to="ifo.x_bs"/>
  <connect from="zero.out" to="ifo.dnu"/>
  <probe name="darm" signal="darm.out"/>
  <probe name="P_dark" signal="ifo.AS_DC"/>
  <probe name="I_dark" signal="ifo.AS_I"/>
  <probe name="Q_dark" signal="ifo.AS_Q"/>
</diagram>
