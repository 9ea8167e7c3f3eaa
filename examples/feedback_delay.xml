<?xml version="1.0"?>
<!-- A first-order recursion closed through a Delay:
       y[k] = u[k] + a·y[k−1],  u = unit step at t = 0
     so y[k] = (1 − a^(k+1)) / (1 − a), which tends to 1/(1 − a) = 4. -->
<diagram name="feedback_delay" rate="100" duration="1">
  <param name="a" value="0.75"/>
  <block name="u" type="Step"/>
  <block name="sum" type="Sum">
    <param name="signs" value="++"/>
  </block>
  <block name="z1" type="Delay"/>
  <block name="fb" type="Gain">
    <param name="k" value="a"/>
  </block>
  <connect from="u.out" to="sum.in1"/>
  <connect from="fb.out" to="sum.in2"/>
  <connect from="sum.out" to="z1.in"/>
  <connect from="z1.out" to="fb.in"/>
  <probe name="y" signal="sum.out"/>
  <probe name="y_prev" signal="z1.out" every="10"/>
</diagram>
