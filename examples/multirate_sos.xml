<?xml version="1.0"?>
<!-- The damped SOS of the seed document with its controller where the real
     system has it: at 2048 Hz in a real-time model, behind 16-bit ADCs and
     DACs and the real-time code's own rate-change filters, while the mirror,
     its OSEMs and coil drivers run at the IOP's 65536 Hz (docs/multirate.md).

       OSEM (1e5 V/m) → ADC → Decimate (rcg, ×32) ─┐          65536 Hz
       ┌─ counts → m → input matrix → damping filters (g_x, g_pitch, g_yaw)
       │  → output matrix → counts                                2048 Hz
       └→ Upsample (rcg, zero padding ×32) → DAC → coil drivers → mirror

     The calibrations undo the converters' gains, so the loop is the seed's
     but for sampling, the hold, the filters and the quantization. The same
     loop all at 65536 Hz, without rate changes (the single-rate one):

       - -set ctrl_rate=65536 - -set rate_filter=none

     The x loop, open (close=0) at the controller's output, as the loop gain
     L = the return at control.C1 for an excitation at output.C1 ("- -" are
     two dashes, which XML comments cannot hold):

       e2esim tf examples/multirate_sos.xml - -set close=0 - -in ctrl.output.C1 - -out ctrl.control.C1
       tools/reproduce                    # beside the single-rate loop -->
<diagram name="multirate_sos" rate="65536" duration="20">
  <include file="suspension.xml"/>
  <param name="ctrl_rate" value="2048"/>
  <param name="rate_filter" value="rcg"/>
  <param name="close" value="1"/>               <!-- 0 opens the x loop -->
  <param name="g_x" value="2*2*pi*1.0"/>
  <param name="g_pitch" value="2*2*pi*0.77"/>
  <param name="g_yaw" value="2*2*pi*0.854"/>
  <param name="sensor" value="1e5"/>            <!-- V/m of the OSEMs -->

  <!-- Four channels into counts at the controller's rate. -->
  <box name="Adc4">
    <param name="factor" value="32"/>
    <param name="filter" value="rcg"/>
    <param name="v_per_m" value="1e5"/>
    <input name="in1"/> <input name="in2"/> <input name="in3"/> <input name="in4"/>
    <output name="out1"/> <output name="out2"/> <output name="out3"/> <output name="out4"/>
    <block name="s" type="Matrix"><param name="rows" value="v_per_m 0 0 0; 0 v_per_m 0 0; 0 0 v_per_m 0; 0 0 0 v_per_m"/></block>
    <block name="a1" type="ADC"/> <block name="a2" type="ADC"/>
    <block name="a3" type="ADC"/> <block name="a4" type="ADC"/>
    <block name="d1" type="Decimate"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="d2" type="Decimate"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="d3" type="Decimate"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="d4" type="Decimate"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <connect from="in1" to="s.in1"/> <connect from="in2" to="s.in2"/>
    <connect from="in3" to="s.in3"/> <connect from="in4" to="s.in4"/>
    <connect from="s.out1" to="a1.in"/> <connect from="s.out2" to="a2.in"/>
    <connect from="s.out3" to="a3.in"/> <connect from="s.out4" to="a4.in"/>
    <connect from="a1.out" to="d1.in"/> <connect from="a2.out" to="d2.in"/>
    <connect from="a3.out" to="d3.in"/> <connect from="a4.out" to="d4.in"/>
    <connect from="d1.out" to="out1"/> <connect from="d2.out" to="out2"/>
    <connect from="d3.out" to="out3"/> <connect from="d4.out" to="out4"/>
  </box>

  <!-- Four channels of counts from the controller's rate to volts. -->
  <box name="Dac4">
    <param name="factor" value="32"/>
    <param name="filter" value="rcg"/>
    <input name="in1"/> <input name="in2"/> <input name="in3"/> <input name="in4"/>
    <output name="out1"/> <output name="out2"/> <output name="out3"/> <output name="out4"/>
    <block name="u1" type="Upsample"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="u2" type="Upsample"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="u3" type="Upsample"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="u4" type="Upsample"><param name="factor" value="factor"/><param name="filter" value="filter"/></block>
    <block name="v1" type="DAC"/> <block name="v2" type="DAC"/>
    <block name="v3" type="DAC"/> <block name="v4" type="DAC"/>
    <connect from="in1" to="u1.in"/> <connect from="in2" to="u2.in"/>
    <connect from="in3" to="u3.in"/> <connect from="in4" to="u4.in"/>
    <connect from="u1.out" to="v1.in"/> <connect from="u2.out" to="v2.in"/>
    <connect from="u3.out" to="v3.in"/> <connect from="u4.out" to="v4.in"/>
    <connect from="v1.out" to="out1"/> <connect from="v2.out" to="out2"/>
    <connect from="v3.out" to="out3"/> <connect from="v4.out" to="out4"/>
  </box>

  <!-- The real-time model: counts in, counts out. -->
  <box name="Controller">
    <param name="m_per_count" value="1"/>
    <param name="counts_per_v" value="1"/>
    <param name="gx" value="0"/> <param name="gp" value="0"/> <param name="gy" value="0"/>
    <param name="close" value="1"/>
    <input name="in1"/> <input name="in2"/> <input name="in3"/> <input name="in4"/>
    <output name="out1"/> <output name="out2"/> <output name="out3"/> <output name="out4"/>
    <block name="cal" type="Matrix"><param name="rows" value="m_per_count 0 0 0; 0 m_per_count 0 0; 0 0 m_per_count 0; 0 0 0 m_per_count"/></block>
    <block name="input" type="InputMatrix"/>
    <block name="control" type="DampingController">
      <param name="g1" value="gx"/> <param name="g2" value="gp"/> <param name="g3" value="gy"/>
    </block>
    <block name="open" type="Gain"><param name="k" value="close"/></block>
    <block name="output" type="OutputMatrix"/>
    <block name="counts" type="Matrix"><param name="rows" value="counts_per_v 0 0 0; 0 counts_per_v 0 0; 0 0 counts_per_v 0; 0 0 0 counts_per_v"/></block>
    <connect from="in1" to="cal.in1"/> <connect from="in2" to="cal.in2"/>
    <connect from="in3" to="cal.in3"/> <connect from="in4" to="cal.in4"/>
    <connect from="cal.out1" to="input.m1"/> <connect from="cal.out2" to="input.m2"/>
    <connect from="cal.out3" to="input.m3"/> <connect from="cal.out4" to="input.m4"/>
    <connect from="input.x1" to="control.x1"/> <connect from="input.x2" to="control.x2"/>
    <connect from="input.x3" to="control.x3"/> <connect from="input.x4" to="control.x4"/>
    <connect from="control.C1" to="open.in"/> <connect from="open.out" to="output.C1"/>
    <connect from="control.C2" to="output.C2"/> <connect from="control.C3" to="output.C3"/>
    <connect from="control.C4" to="output.C4"/>
    <connect from="output.V1" to="counts.in1"/> <connect from="output.V2" to="counts.in2"/>
    <connect from="output.V3" to="counts.in3"/> <connect from="output.V4" to="counts.in4"/>
    <connect from="counts.out1" to="out1"/> <connect from="counts.out2" to="out2"/>
    <connect from="counts.out3" to="out3"/> <connect from="counts.out4" to="out4"/>
  </box>

  <block name="ground" type="Sine" rate="2048">
    <param name="amplitude" value="1e-6"/><param name="frequency" value="0.9"/>
  </block>
  <block name="mirror" type="RigidBody"><param name="preset" value="SOS"/></block>
  <block name="osem" type="OsemSensors"/>
  <block name="adc" type="Adc4">
    <param name="factor" value="65536/ctrl_rate"/><param name="filter" value="rate_filter"/>
    <param name="v_per_m" value="sensor"/>
  </block>
  <block name="ctrl" type="Controller" rate="ctrl_rate">
    <param name="m_per_count" value="20/2^15/sensor"/>
    <param name="counts_per_v" value="2^15/10"/>
    <param name="gx" value="g_x"/> <param name="gp" value="g_pitch"/> <param name="gy" value="g_yaw"/>
    <param name="close" value="close"/>
  </block>
  <block name="dac" type="Dac4">
    <param name="factor" value="65536/ctrl_rate"/><param name="filter" value="rate_filter"/>
  </block>
  <block name="coils" type="CoilDrivers">
    <param name="m" value="0.24"/> <param name="I_pitch" value="0.24*(3*0.038^2 + 0.025^2)/12"/>
    <param name="I_yaw" value="0.24*(3*0.038^2 + 0.025^2)/12"/> <param name="Rm" value="0.026"/>
  </block>
  <connect from="ground.out" to="mirror.x_sp"/>
  <connect from="mirror.x" to="osem.x"/> <connect from="mirror.pitch" to="osem.pitch"/>
  <connect from="mirror.yaw" to="osem.yaw"/>
  <connect from="osem.m1" to="adc.in1"/> <connect from="osem.m2" to="adc.in2"/>
  <connect from="osem.m3" to="adc.in3"/> <connect from="osem.m4" to="adc.in4"/>
  <connect from="adc.out1" to="ctrl.in1"/> <connect from="adc.out2" to="ctrl.in2"/>
  <connect from="adc.out3" to="ctrl.in3"/> <connect from="adc.out4" to="ctrl.in4"/>
  <connect from="ctrl.out1" to="dac.in1"/> <connect from="ctrl.out2" to="dac.in2"/>
  <connect from="ctrl.out3" to="dac.in3"/> <connect from="ctrl.out4" to="dac.in4"/>
  <connect from="dac.out1" to="coils.V1"/> <connect from="dac.out2" to="coils.V2"/>
  <connect from="dac.out3" to="coils.V3"/> <connect from="dac.out4" to="coils.V4"/>
  <connect from="coils.F_x" to="mirror.F_x"/>
  <connect from="coils.tau_pitch" to="mirror.tau_pitch"/>
  <connect from="coils.tau_yaw" to="mirror.tau_yaw"/>
  <probe name="x" signal="mirror.x" every="32"/>
  <probe name="pitch" signal="mirror.pitch" every="32"/>
  <probe name="yaw" signal="mirror.yaw" every="32"/>
</diagram>
