<?xml version="1.0"?>
<!--
  Turn coordination and yaw damping: rudder against sideslip, plus a washed-out yaw-rate
  damper (a steady turn rate passes; only yaw oscillation is damped).

  Interface
  =========
  Inputs:
    aero/beta-rad, velocities/r-rad_sec, ap/enabled
  Overridable constants:
    ap/yaw-beta-gain [1/rad]   rudder per radian of sideslip
    ap/yaw-damper-gain [s/rad] rudder per rad/s of washed-out yaw rate
    ap/yaw-washout-radps       washout corner frequency [rad/s] (read at load)
  Outputs:
    ap/rudder-cmd-norm         rudder to the flight-control system (+ = nose left) [-1, 1]
  Sideslip to the right (beta > 0) wants the nose right: negative rudder. A yaw rate to the
  right wants the nose left: positive rudder.
-->
<system name="ap_yaw">
  <property value="1.0"> ap/yaw-beta-gain </property>
  <property value="0.3"> ap/yaw-damper-gain </property>

  <channel name="yaw-damper">
    <washout_filter name="ap/yaw-rate-washout">
      <input> velocities/r-rad_sec </input>
      <c1> 1.0 </c1>
    </washout_filter>
    <fcs_function name="ap/rudder-out">
      <function>
        <product>
          <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
          <sum>
            <product> <value> -1 </value> <property> ap/yaw-beta-gain </property> <property> aero/beta-rad </property> </product>
            <product> <property> ap/yaw-damper-gain </property> <property> ap/yaw-rate-washout </property> </product>
          </sum>
        </product>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      <output> ap/rudder-cmd-norm </output>
    </fcs_function>
  </channel>
</system>
