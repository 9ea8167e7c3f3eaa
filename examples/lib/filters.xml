<?xml version="1.0"?>
<!-- Two boxes, one inside the other: a leaky integrator, and a stage that
     scales its input and feeds it to the integrator. -->
<library name="example_filters">
  <!-- y[k] = in[k] + leak·y[k−1] -->
  <box name="LeakyIntegrator">
    <param name="leak" value="0.5"/>
    <input name="in"/>
    <output name="out"/>
    <block name="sum" type="Sum"/>
    <block name="z" type="Delay"/>
    <block name="g" type="Gain"><param name="k" value="leak"/></block>
    <connect from="in" to="sum.in1"/>
    <connect from="g.out" to="sum.in2"/>
    <connect from="sum.out" to="z.in"/>
    <connect from="z.out" to="g.in"/>
    <connect from="sum.out" to="out"/>
  </box>
  <!-- out = LeakyIntegrator(gain·in) -->
  <box name="Stage">
    <param name="gain" value="1"/>
    <param name="leak" value="0.5"/>
    <input name="in"/>
    <output name="out"/>
    <block name="scale" type="Gain"><param name="k" value="gain"/></block>
    <block name="integ" type="LeakyIntegrator"><param name="leak" value="leak"/></block>
    <connect from="in" to="scale.in"/>
    <connect from="scale.out" to="integ.in"/>
    <connect from="integ.out" to="out"/>
  </box>
</library>
