<?xml version="1.0"?>
<!--
  Airspeed hold, two loops sharing one setpoint:
    on pitch    (glide, powered climb): too fast -> pitch up;
    on throttle (powered level):        too slow -> more throttle.

  Interface
  =========
  Inputs:
    ap/airspeed-setpoint-mps  commanded true airspeed [m/s]
    ap/airspeed-mps, ap/airspeed-pitch-active, ap/airspeed-throttle-active  (ap_modes.xml)
    accelerations/udot-ft_sec2 (along-body acceleration, for the derivative on measurement)
  Overridable constants:
    ap/airspeed-pitch-kp [rad s/m], ap/airspeed-pitch-ki [rad/m], ap/airspeed-pitch-kd [rad s^2/m]
    ap/airspeed-throttle-kp [s/m], ap/airspeed-throttle-ki [1/m]
    ap/pitch-max-rad, ap/pitch-min-rad (declared in ap_altitude.xml)
  Outputs:
    ap/airspeed-error-mps          airspeed minus setpoint [m/s]
    ap/airspeed-pitch-cmd-rad      pitch command for the pitch channel [rad]
    ap/airspeed-throttle-cmd-norm  throttle command of the airspeed loop [0-1]
    ap/throttle-cmd-norm           throttle to the flight-control system, chosen by
                                   ap/throttle-mode: 0, ap/climb-throttle-norm, or the loop
  Overridable constants: ap/climb-throttle-norm  fixed throttle of a powered climb [0-1]
  Anti-windup on both loops: hold at a limit while the error pushes into it; reset
  while the loop is inactive. The pitch loop's integrator also restarts when the throttle
  mode changes (ap/airspeed-pitch-handover): it holds the pitch trim of the thrust it flew
  with, a powered climb's ~23 deg, which carried into the glide after a motor cut bled the
  airspeed below the stall (issue 19, item 7).
-->
<system name="ap_airspeed">
  <property value="10"> ap/airspeed-setpoint-mps </property>
  <property value="0.05"> ap/airspeed-pitch-kp </property>
  <property value="0.02"> ap/airspeed-pitch-ki </property>
  <property value="0.0"> ap/airspeed-pitch-kd </property>
  <property value="0.2"> ap/airspeed-throttle-kp </property>
  <property value="0.05"> ap/airspeed-throttle-ki </property>
  <property value="0.8"> ap/climb-throttle-norm </property>
  <property value="0"> ap/throttle-mode-last </property>

  <channel name="airspeed-on-pitch">
    <summer name="ap/airspeed-error">
      <input> ap/airspeed-mps </input>
      <input> -ap/airspeed-setpoint-mps </input>
      <output> ap/airspeed-error-mps </output>
    </summer>
    <fcs_function name="ap/airspeed-pitch-handover-fn">
      <function> <gt> <abs> <difference> <property> ap/throttle-mode </property>
                                         <property> ap/throttle-mode-last </property> </difference> </abs>
                      <value> 0.5 </value> </gt> </function>
      <output> ap/airspeed-pitch-handover </output>
    </fcs_function>
    <fcs_function name="ap/airspeed-pitch-trigger">
      <function>
        <ifthen>
          <and> <gt> <property> ap/airspeed-pitch-active </property> <value> 0.5 </value> </gt>
                <lt> <property> ap/airspeed-pitch-handover </property> <value> 0.5 </value> </lt> </and>
          <or>
            <and> <ge> <property> ap/airspeed-pitch-cmd-rad </property> <property> ap/pitch-max-rad </property> </ge>
                  <gt> <property> ap/airspeed-error-mps </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/airspeed-pitch-cmd-rad </property> <property> ap/pitch-min-rad </property> </le>
                  <lt> <property> ap/airspeed-error-mps </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/airspeed-pitch-trigger </output>
    </fcs_function>
    <fcs_function name="ap/airspeed-accel">
      <function> <product> <value> 0.3048 </value> <property> accelerations/udot-ft_sec2 </property> </product> </function>
      <output> ap/airspeed-accel-mps2 </output>
    </fcs_function>
    <pid name="ap/airspeed-pitch-pid">
      <input> ap/airspeed-error-mps </input>
      <kp> ap/airspeed-pitch-kp </kp>
      <ki> ap/airspeed-pitch-ki </ki>
      <kd> ap/airspeed-pitch-kd </kd>
      <pvdot> ap/airspeed-accel-mps2 </pvdot>
      <trigger> ap/airspeed-pitch-trigger </trigger>
      <clipto> <min> ap/pitch-min-rad </min> <max> ap/pitch-max-rad </max> </clipto>
      <output> ap/airspeed-pitch-cmd-rad </output>
    </pid>
  </channel>

  <channel name="airspeed-on-throttle">
    <fcs_function name="ap/airspeed-throttle-error">
      <function> <product> <value> -1 </value> <property> ap/airspeed-error-mps </property> </product> </function>
      <output> ap/airspeed-throttle-error-mps </output>
    </fcs_function>
    <fcs_function name="ap/airspeed-throttle-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/airspeed-throttle-active </property> <value> 0.5 </value> </gt>
          <or>
            <and> <ge> <property> ap/airspeed-throttle-cmd-norm </property> <value> 1 </value> </ge>
                  <gt> <property> ap/airspeed-throttle-error-mps </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/airspeed-throttle-cmd-norm </property> <value> 0 </value> </le>
                  <lt> <property> ap/airspeed-throttle-error-mps </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/airspeed-throttle-trigger </output>
    </fcs_function>
    <pid name="ap/airspeed-throttle-pid">
      <input> ap/airspeed-throttle-error-mps </input>
      <kp> ap/airspeed-throttle-kp </kp>
      <ki> ap/airspeed-throttle-ki </ki>
      <kd> 0 </kd>
      <trigger> ap/airspeed-throttle-trigger </trigger>
      <clipto> <min> 0 </min> <max> 1 </max> </clipto>
      <output> ap/airspeed-throttle-cmd-norm </output>
    </pid>
  </channel>

  <channel name="throttle-output">
    <switch name="ap/throttle-select">
      <default value="0"/>
      <test value="ap/climb-throttle-norm"> ap/throttle-mode == 1 </test>
      <test value="ap/airspeed-throttle-cmd-norm"> ap/throttle-mode == 2 </test>
    </switch>
    <fcs_function name="ap/throttle-out">
      <function> <product> <property> ap/throttle-select </property>
                           <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt> </product> </function>
      <output> ap/throttle-cmd-norm </output>
    </fcs_function>
    <fcs_function name="ap/throttle-mode-last-fn">
      <function> <property> ap/throttle-mode </property> </function>
      <output> ap/throttle-mode-last </output>
    </fcs_function>
  </channel>
</system>
