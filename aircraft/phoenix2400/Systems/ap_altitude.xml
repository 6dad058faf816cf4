<?xml version="1.0"?>
<!--
  Altitude hold: altitude error to a pitch-angle command (powered level flight).

  Interface
  =========
  Inputs:
    ap/altitude-setpoint-m    commanded altitude above sea level [m]
    ap/altitude-m, ap/climb-rate-mps, ap/altitude-active   from ap_modes.xml
  Overridable constants:
    ap/altitude-kp [rad/m], ap/altitude-ki [rad/(m s)], ap/altitude-kd [rad s/m]
    ap/altitude-pitch-limit-rad  pitch authority of the altitude hold, +- [rad]: level
                                 flight needs far less than a powered climb's pitch-up
    ap/pitch-max-rad, ap/pitch-min-rad    overall pitch command limits [rad]
  Outputs:
    ap/altitude-error-m       setpoint minus altitude [m]
    ap/altitude-pitch-cmd-rad pitch command for the pitch channel [rad]
  The derivative acts on the measured climb rate (no kick on a setpoint step).
  Anti-windup: hold at a limit while the error pushes into it; reset while inactive.
-->
<system name="ap_altitude">
  <property value="500"> ap/altitude-setpoint-m </property>
  <property value="0.02"> ap/altitude-kp </property>
  <property value="0.002"> ap/altitude-ki </property>
  <property value="0.03"> ap/altitude-kd </property>
  <property value="0.175"> ap/altitude-pitch-limit-rad </property>
  <property value="0.349"> ap/pitch-max-rad </property>
  <property value="-0.262"> ap/pitch-min-rad </property>

  <channel name="altitude-hold">
    <summer name="ap/altitude-error">
      <input> ap/altitude-setpoint-m </input>
      <input> -ap/altitude-m </input>
      <output> ap/altitude-error-m </output>
    </summer>
    <fcs_function name="ap/altitude-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/altitude-active </property> <value> 0.5 </value> </gt>
          <or>
            <and> <ge> <property> ap/altitude-pitch-cmd-rad </property> <property> ap/altitude-pitch-limit-rad </property> </ge>
                  <gt> <property> ap/altitude-error-m </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/altitude-pitch-cmd-rad </property> <product> <value> -1 </value> <property> ap/altitude-pitch-limit-rad </property> </product> </le>
                  <lt> <property> ap/altitude-error-m </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/altitude-trigger </output>
    </fcs_function>
    <fcs_function name="ap/altitude-rate-neg">
      <function> <product> <value> -1 </value> <property> ap/climb-rate-mps </property> </product> </function>
    </fcs_function>
    <pid name="ap/altitude-pid">
      <input> ap/altitude-error-m </input>
      <kp> ap/altitude-kp </kp>
      <ki> ap/altitude-ki </ki>
      <kd> ap/altitude-kd </kd>
      <pvdot> ap/altitude-rate-neg </pvdot>
      <trigger> ap/altitude-trigger </trigger>
      <clipto> <min> -ap/altitude-pitch-limit-rad </min> <max> ap/altitude-pitch-limit-rad </max> </clipto>
      <output> ap/altitude-pitch-cmd-rad </output>
    </pid>
  </channel>
</system>
