<?xml version="1.0"?>
<!--
  Autopilot modes and shared signals. Load before the other ap_*.xml channels.

  Interface
  =========
  Inputs (set by skysurf):
    ap/enabled            0 = hands off (every ap output is 0, integrators reset), 1 = on
    ap/lateral-mode       0 = bank hold (ap/bank-setpoint-rad), 1 = heading hold
    ap/pitch-mode         0 = pitch hold, 1 = airspeed on pitch, 2 = altitude on pitch
    ap/throttle-mode      0 = off (prop folded), 1 = fixed climb throttle, 2 = airspeed on throttle
  The flight modes map onto these: glide = (1 or 0, 0), powered level = (2, 2),
  powered climb = (1, 1).
  Outputs (used by the channels):
    ap/airspeed-mps       true airspeed [m/s]
    ap/altitude-m         altitude above sea level [m]
    ap/climb-rate-mps     vertical speed, up positive [m/s]
    ap/<loop>-active      1 while that loop is in use (its integrator runs), else 0
-->
<system name="ap_modes">
  <property value="0"> ap/enabled </property>
  <property value="0"> ap/lateral-mode </property>
  <property value="1"> ap/pitch-mode </property>
  <property value="0"> ap/throttle-mode </property>

  <channel name="ap-signals">
    <fcs_function name="ap/airspeed">
      <function> <product> <property> velocities/vtrue-fps </property> <value> 0.3048 </value> </product> </function>
      <output> ap/airspeed-mps </output>
    </fcs_function>
    <fcs_function name="ap/altitude">
      <function> <property> position/h-sl-meters </property> </function>
      <output> ap/altitude-m </output>
    </fcs_function>
    <fcs_function name="ap/climb-rate">
      <function> <product> <property> velocities/h-dot-fps </property> <value> 0.3048 </value> </product> </function>
      <output> ap/climb-rate-mps </output>
    </fcs_function>
  </channel>

  <channel name="ap-activity">
    <fcs_function name="ap/heading-active-fn">
      <function> <and> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
                       <gt> <property> ap/lateral-mode </property> <value> 0.5 </value> </gt> </and> </function>
      <output> ap/heading-active </output>
    </fcs_function>
    <fcs_function name="ap/pitch-active-fn">
      <function> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt> </function>
      <output> ap/pitch-active </output>
    </fcs_function>
    <fcs_function name="ap/roll-active-fn">
      <function> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt> </function>
      <output> ap/roll-active </output>
    </fcs_function>
    <fcs_function name="ap/airspeed-pitch-active-fn">
      <function> <and> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
                       <eq> <property> ap/pitch-mode </property> <value> 1 </value> </eq> </and> </function>
      <output> ap/airspeed-pitch-active </output>
    </fcs_function>
    <fcs_function name="ap/altitude-active-fn">
      <function> <and> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
                       <eq> <property> ap/pitch-mode </property> <value> 2 </value> </eq> </and> </function>
      <output> ap/altitude-active </output>
    </fcs_function>
    <fcs_function name="ap/airspeed-throttle-active-fn">
      <function> <and> <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
                       <eq> <property> ap/throttle-mode </property> <value> 2 </value> </eq> </and> </function>
      <output> ap/airspeed-throttle-active </output>
    </fcs_function>
  </channel>
</system>
