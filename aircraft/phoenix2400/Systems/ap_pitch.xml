<?xml version="1.0"?>
<!--
  Pitch hold: pitch-angle error to elevator. The pitch setpoint comes from the mode:
  pitch hold, airspeed on pitch (ap_airspeed.xml) or altitude on pitch (ap_altitude.xml).

  Interface
  =========
  Inputs:
    ap/pitch-setpoint-rad     commanded pitch in pitch-hold mode [rad]
    ap/airspeed-pitch-cmd-rad, ap/altitude-pitch-cmd-rad, ap/pitch-mode, ap/pitch-active
    attitude/theta-rad, velocities/q-rad_sec
  Overridable constants:
    ap/pitch-kp [1/rad], ap/pitch-ki [1/(rad s)], ap/pitch-kd [s/rad]
    ap/elevator-limit-norm    elevator authority the autopilot may use [0-1]
    ap/alpha-limit-rad        stall protection: angle of attack above which the elevator
                              is pushed nose down [rad]
    ap/alpha-protection-gain  nose-down elevator per radian above the limit [1/rad]
  Outputs:
    ap/pitch-cmd-rad          the selected pitch command, within the pitch limits [rad]
    ap/pitch-error-rad        command minus pitch [rad]
    ap/elevator-cmd-norm      elevator to the flight-control system (+ = nose down) [-1, 1]
  The PID output is a nose-up command; the elevator is its negative, plus the stall
  protection's nose-down term (it keeps an airspeed command below the stall from pulling
  the wing into a deep stall, and recovers one). The derivative acts
  on the measured pitch rate. Anti-windup: hold at a limit while the error pushes into
  it; reset while the autopilot is off.
-->
<system name="ap_pitch">
  <property value="0"> ap/pitch-setpoint-rad </property>
  <property value="2.0"> ap/pitch-kp </property>
  <property value="1.0"> ap/pitch-ki </property>
  <property value="0.2"> ap/pitch-kd </property>
  <property value="1.0"> ap/elevator-limit-norm </property>
  <property value="0.16"> ap/alpha-limit-rad </property>
  <property value="40.0"> ap/alpha-protection-gain </property>

  <channel name="pitch-hold">
    <switch name="ap/pitch-select">
      <default value="ap/pitch-setpoint-rad"/>
      <test value="ap/airspeed-pitch-cmd-rad"> ap/pitch-mode == 1 </test>
      <test value="ap/altitude-pitch-cmd-rad"> ap/pitch-mode == 2 </test>
      <clipto> <min> ap/pitch-min-rad </min> <max> ap/pitch-max-rad </max> </clipto>
      <output> ap/pitch-cmd-rad </output>
    </switch>
    <summer name="ap/pitch-error">
      <input> ap/pitch-cmd-rad </input>
      <input> -attitude/theta-rad </input>
      <output> ap/pitch-error-rad </output>
    </summer>
    <fcs_function name="ap/pitch-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/pitch-active </property> <value> 0.5 </value> </gt>
          <or>
            <and> <ge> <property> ap/pitch-pid-out </property> <property> ap/elevator-limit-norm </property> </ge>
                  <gt> <property> ap/pitch-error-rad </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/pitch-pid-out </property> <product> <value> -1 </value> <property> ap/elevator-limit-norm </property> </product> </le>
                  <lt> <property> ap/pitch-error-rad </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/pitch-trigger </output>
    </fcs_function>
    <fcs_function name="ap/pitch-rate-neg">
      <function> <product> <value> -1 </value> <property> velocities/q-rad_sec </property> </product> </function>
    </fcs_function>
    <pid name="ap/pitch-pid">
      <input> ap/pitch-error-rad </input>
      <kp> ap/pitch-kp </kp>
      <ki> ap/pitch-ki </ki>
      <kd> ap/pitch-kd </kd>
      <pvdot> ap/pitch-rate-neg </pvdot>
      <trigger> ap/pitch-trigger </trigger>
      <clipto> <min> -ap/elevator-limit-norm </min> <max> ap/elevator-limit-norm </max> </clipto>
      <output> ap/pitch-pid-out </output>
    </pid>
    <fcs_function name="ap/alpha-protection">
      <function>
        <product>
          <property> ap/alpha-protection-gain </property>
          <max> <value> 0 </value>
                <difference> <property> aero/alpha-rad </property> <property> ap/alpha-limit-rad </property> </difference> </max>
        </product>
      </function>
      <output> ap/alpha-protection-norm </output>
    </fcs_function>
    <fcs_function name="ap/elevator-out">
      <function>
        <product>
          <property> ap/pitch-active </property>
          <difference> <property> ap/alpha-protection-norm </property> <property> ap/pitch-pid-out </property> </difference>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      <output> ap/elevator-cmd-norm </output>
    </fcs_function>
  </channel>
</system>
