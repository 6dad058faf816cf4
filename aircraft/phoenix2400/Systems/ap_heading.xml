<?xml version="1.0"?>
<!--
  Heading hold: heading error (wrapped to +-pi) to a bank-angle command.

  Turn latch: with the setpoint nearly behind (more than ap/heading-latch-rad of error,
  150 deg) a turn already commanded keeps its direction even where the wrapped error says
  the other way is shorter. Without it a setpoint near reversal flips the bank command
  between the limits with every yaw wobble of a few degrees, the roll never builds and the
  glider flies straight on (a false "bank error" verdict in a 6-h mission).

  Interface
  =========
  Inputs:
    ap/heading-setpoint-rad   commanded true heading [rad]
    attitude/psi-rad          true heading [rad]
    ap/heading-active         from ap_modes.xml
  Overridable constants (the airframe file sets its own):
    ap/heading-kp [rad bank / rad], ap/heading-ki [1/s], ap/heading-kd [s]
    ap/bank-limit-rad         bank command limit [rad]
    ap/heading-latch-rad      error beyond which a turn keeps its direction [rad]
  Outputs:
    ap/heading-error-wrapped-rad  heading error wrapped to +-pi [rad]
    ap/heading-error-rad      the error the loop flies: the wrapped one, or beyond the
                              latch the same error the long way round [rad]
    ap/heading-bank-cmd-rad   bank command for the roll channel [rad]
  Anti-windup: the integrator holds while the output rests on a limit and the error
  pushes further into it, and resets while the loop is inactive.
-->
<system name="ap_heading">
  <property value="0"> ap/heading-setpoint-rad </property>
  <property value="1.2"> ap/heading-kp </property>
  <property value="0.0"> ap/heading-ki </property>
  <property value="0.0"> ap/heading-kd </property>
  <property value="0.7854"> ap/bank-limit-rad </property>
  <property value="2.6179938779914944"> ap/heading-latch-rad </property>

  <channel name="heading-hold">
    <fcs_function name="ap/heading-error-wrapped">
      <function>
        <difference>
          <difference> <property> ap/heading-setpoint-rad </property> <property> attitude/psi-rad </property> </difference>
          <product> <value> 6.283185307179586 </value>
            <floor> <quotient>
              <sum> <difference> <property> ap/heading-setpoint-rad </property> <property> attitude/psi-rad </property> </difference>
                    <value> 3.141592653589793 </value> </sum>
              <value> 6.283185307179586 </value> </quotient> </floor>
          </product>
        </difference>
      </function>
      <output> ap/heading-error-wrapped-rad </output>
    </fcs_function>
    <!-- ap/heading-bank-cmd-rad here is the PID's output of the frame before -->
    <fcs_function name="ap/heading-error">
      <function>
        <ifthen>
          <and>
            <gt> <abs> <property> ap/heading-error-wrapped-rad </property> </abs>
                 <property> ap/heading-latch-rad </property> </gt>
            <lt> <product> <property> ap/heading-error-wrapped-rad </property>
                           <property> ap/heading-bank-cmd-rad </property> </product>
                 <value> 0 </value> </lt>
          </and>
          <sum> <property> ap/heading-error-wrapped-rad </property>
                <product> <value> 6.283185307179586 </value>
                          <sign> <property> ap/heading-bank-cmd-rad </property> </sign> </product> </sum>
          <property> ap/heading-error-wrapped-rad </property>
        </ifthen>
      </function>
      <output> ap/heading-error-rad </output>
    </fcs_function>
    <fcs_function name="ap/heading-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/heading-active </property> <value> 0.5 </value> </gt>
          <or>
            <and> <ge> <property> ap/heading-bank-cmd-rad </property> <property> ap/bank-limit-rad </property> </ge>
                  <gt> <property> ap/heading-error-rad </property> <value> 0 </value> </gt> </and>
            <and> <le> <property> ap/heading-bank-cmd-rad </property> <product> <value> -1 </value> <property> ap/bank-limit-rad </property> </product> </le>
                  <lt> <property> ap/heading-error-rad </property> <value> 0 </value> </lt> </and>
          </or>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/heading-trigger </output>
    </fcs_function>
    <fcs_function name="ap/heading-rate-neg">
      <function> <product> <value> -1 </value> <property> velocities/psidot-rad_sec </property> </product> </function>
    </fcs_function>
    <pid name="ap/heading-pid">
      <input> ap/heading-error-rad </input>
      <kp> ap/heading-kp </kp>
      <ki> ap/heading-ki </ki>
      <kd> ap/heading-kd </kd>
      <pvdot> ap/heading-rate-neg </pvdot>
      <trigger> ap/heading-trigger </trigger>
      <clipto> <min> -ap/bank-limit-rad </min> <max> ap/bank-limit-rad </max> </clipto>
      <output> ap/heading-bank-cmd-rad </output>
    </pid>
  </channel>
</system>
