<?xml version="1.0"?>
<!--
  Roll (bank) hold: bank-angle error to ailerons. The bank setpoint is ap/bank-setpoint-rad
  in bank-hold mode or the heading channel's command in heading-hold mode.

  Interface
  =========
  Inputs:
    ap/bank-setpoint-rad      commanded bank in bank-hold mode (+ = right wing down) [rad]
    ap/heading-bank-cmd-rad, ap/lateral-mode, ap/roll-active
    attitude/phi-rad, velocities/p-rad_sec
  Overridable constants:
    ap/roll-kp [1/rad], ap/roll-ki [1/(rad s)], ap/roll-kd [s/rad]
    ap/bank-limit-rad (declared in ap_heading.xml), ap/aileron-limit-norm [0-1]
  Outputs:
    ap/bank-cmd-rad           the selected bank command, within the bank limit [rad]
    ap/roll-error-rad         command minus bank [rad]
    ap/aileron-cmd-norm       ailerons to the flight-control system (+ = roll right) [-1, 1]
  Derivative on the measured roll rate; anti-windup as in the other channels.
-->
<system name="ap_roll">
  <property value="0"> ap/bank-setpoint-rad </property>
  <property value="1.5"> ap/roll-kp </property>
  <property value="0.3"> ap/roll-ki </property>
  <property value="0.1"> ap/roll-kd </property>
  <property value="1.0"> ap/aileron-limit-norm </property>

  <channel name="roll-hold">
    <switch name="ap/bank-select">
      <default value="ap/bank-setpoint-rad"/>
      <test value="ap/heading-bank-cmd-rad"> ap/lateral-mode == 1 </test>
      <clipto> <min> -ap/bank-limit-rad </min> <max> ap/bank-limit-rad </max> </clipto>
      <output> ap/bank-cmd-rad </output>
    </switch>
    <summer name="ap/roll-error">
      <input> ap/bank-cmd-rad </input>
      <input> -attitude/phi-rad </input>
      <output> ap/roll-error-rad </output>
    </summer>
    <fcs_function name="ap/roll-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/roll-active </property> <value> 0.5 </value> </gt>
          <or>
            <and> <ge> <property> ap/roll-pid-out </property> <property> ap/aileron-limit-norm </property> </ge>
                  <gt> <property> ap/roll-error-rad </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/roll-pid-out </property> <product> <value> -1 </value> <property> ap/aileron-limit-norm </property> </product> </le>
                  <lt> <property> ap/roll-error-rad </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/roll-trigger </output>
    </fcs_function>
    <fcs_function name="ap/roll-rate-neg">
      <function> <product> <value> -1 </value> <property> velocities/p-rad_sec </property> </product> </function>
    </fcs_function>
    <pid name="ap/roll-pid">
      <input> ap/roll-error-rad </input>
      <kp> ap/roll-kp </kp>
      <ki> ap/roll-ki </ki>
      <kd> ap/roll-kd </kd>
      <pvdot> ap/roll-rate-neg </pvdot>
      <trigger> ap/roll-trigger </trigger>
      <clipto> <min> -ap/aileron-limit-norm </min> <max> ap/aileron-limit-norm </max> </clipto>
      <output> ap/roll-pid-out </output>
    </pid>
    <fcs_function name="ap/aileron-out">
      <function> <product> <property> ap/roll-pid-out </property> <property> ap/roll-active </property> </product> </function>
      <output> ap/aileron-cmd-norm </output>
    </fcs_function>
  </channel>
</system>
