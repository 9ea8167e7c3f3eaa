<?xml version="1.0"?>
<!-- Two levels of boxes from a library file: stage → LeakyIntegrator.
     With a unit step in, stage.out[k] = gain·(1 − leak^(k+1))/(1 − leak). -->
<diagram name="hierarchy" rate="10" duration="2">
  <include file="lib/filters.xml"/>
  <param name="g" value="3"/>
  <block name="u" type="Step"/>
  <block name="stage" type="Stage">
    <param name="gain" value="g"/>
    <param name="leak" value="0.25"/>
  </block>
  <connect from="u.out" to="stage.in"/>
  <probe name="out" signal="stage.out"/>
  <probe name="inner" signal="stage.integ.z.out"/>
</diagram>
