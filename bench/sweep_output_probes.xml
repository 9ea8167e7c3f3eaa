<!-- bench/sweep_output: a filtered white noise, both signals probed at
     2048 Hz for 400 s (819200 samples each a member). -->
<diagram name="sweep_output" rate="2048" duration="400">
  <block name="g" type="WhiteNoise"><param name="seed" value="1"/></block>
  <block name="f" type="Filter"><param name="design" value="zpk([],[1;1],1,&quot;n&quot;)"/></block>
  <connect from="g.out" to="f.in"/>
  <probe name="ground" signal="g.out"/><probe name="filtered" signal="f.out"/>
</diagram>
