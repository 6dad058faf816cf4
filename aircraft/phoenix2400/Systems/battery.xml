<?xml version="1.0"?>
<!--
  Battery: electrical energy drawn by the propulsion motor, integrated over every FDM step.

  Interface
  =========
  Inputs:
    fcs/throttle-applied-norm           throttle the motor received on the previous pass [0-1]
    propulsion/engine[0]/current-amperes motor current of the previous pass [A]
  Overridable constants (set by the airframe or by skysurf from the airframe metadata):
    electrical/battery/capacity-wh      usable pack energy [Wh] (default 50)
    electrical/battery/volts            pack voltage, equal to the motor's maxvolts [V]
  Fault input (written by skysurf's battery_fade fault; 0 = none):
    electrical/battery/capacity-lost-frac  fraction of the capacity gone [0-1)
  Outputs:
    electrical/battery/capacity-left-wh capacity * (1 - capacity-lost-frac) [Wh]
    electrical/battery/power-w          electrical power V * throttle * I [W]
    electrical/battery/energy-used-wh   energy drawn since the start [Wh]
    electrical/battery/soc              state of charge [0-1]
    electrical/battery/available        1 while energy remains, 0 when empty (cuts the motor)

  The motor applies V = volts * throttle, so the electrical power is volts * throttle * I.
  This system runs at the start of each pass, before the flight-control channel and the
  propulsion model, so it integrates the power of the previous pass (the throttle kept in
  fcs/throttle-applied-norm and the current that propulsion computed from it). The
  integrator is JSBSim's trapezoidal one, scaled from joules to watt-hours.

  The power is computed only while the throttle is above 0 (at 0 the motor's voltage is 0).
  This matters beyond physics: JSBSim 1.3.3's brushless_dc_motor leaves its current
  uninitialised until propulsion first runs, and this system runs before it on the first
  pass; 0 * (garbage that happens to be NaN) would poison the integrator for the whole run
  (seen as an order-dependent NaN battery in skysurf's tests).
-->
<system name="battery">
  <property value="50.0"> electrical/battery/capacity-wh </property>
  <property value="11.1"> electrical/battery/volts </property>
  <property value="1"> electrical/battery/available </property>
  <property value="0"> electrical/battery/capacity-lost-frac </property>
  <property value="0"> fcs/throttle-applied-norm </property>

  <channel name="battery">
    <fcs_function name="electrical/battery/power">
      <function>
        <ifthen>
          <gt> <property> fcs/throttle-applied-norm </property> <value> 0 </value> </gt>
          <product>
            <property> electrical/battery/volts </property>
            <property> fcs/throttle-applied-norm </property>
            <abs> <property> propulsion/engine[0]/current-amperes </property> </abs>
          </product>
          <value> 0 </value>
        </ifthen>
      </function>
      <output> electrical/battery/power-w </output>
    </fcs_function>
    <integrator name="electrical/battery/energy-integrator">
      <input> electrical/battery/power-w </input>
      <c1> 2.7777777777777776e-04 </c1>
      <output> electrical/battery/energy-used-wh </output>
    </integrator>
    <fcs_function name="electrical/battery/capacity-left">
      <function>
        <product>
          <property> electrical/battery/capacity-wh </property>
          <difference>
            <value> 1 </value>
            <property> electrical/battery/capacity-lost-frac </property>
          </difference>
        </product>
      </function>
      <output> electrical/battery/capacity-left-wh </output>
    </fcs_function>
    <fcs_function name="electrical/battery/state-of-charge">
      <function>
        <max>
          <value> 0 </value>
          <difference>
            <value> 1 </value>
            <quotient>
              <property> electrical/battery/energy-used-wh </property>
              <property> electrical/battery/capacity-left-wh </property>
            </quotient>
          </difference>
        </max>
      </function>
      <output> electrical/battery/soc </output>
    </fcs_function>
    <switch name="electrical/battery/available-switch">
      <default value="0"/>
      <test value="1"> electrical/battery/soc gt 0 </test>
      <output> electrical/battery/available </output>
    </switch>
  </channel>
</system>
