<?xml version="1.0"?>
<!--
  Nonlinear dynamic inversion (NDI) of the rotational dynamics: the inner loop the SKYSURF
  paper calls "SDRE" (Sec. 3). With X = [p, q, r] (body rates) and U = [de, da, dr]
  (surface angles), the p, q, r equations are affine in U:

      X_dot = F(X) + G(X) U,        U = G(X)^-1 (X_dot_desired - F(X)),

  and X_dot_desired = (X_cmd - X) / tau is a chosen first-order rate response. That is
  dynamic inversion, not a Riccati design: no Riccati equation is solved here. F and G are
  computed every FDM step from the airframe's inertias, its reference geometry and its
  aerodynamic derivatives (aero/coefficient/*), so an airframe that declares them flies this
  loop without edits. The derivation is in docs/flight_control.md.

  Moment model (body axes, the reference point at the CG, rates relative to the air):
      Cl = Clbeta beta + b/2V (Clp p + Clr r) + Clda da + Cldr dr
      Cm = Cm0 + Cmalpha alpha + c/2V (Cmq q + Cmalphadot alpha_dot) + Cmde de
      Cn = Cnbeta beta + b/2V (Cnp p + Cnr r) + Cnda da + Cndr dr
  plus the propulsion moments JSBSim computes (moments/*-prop-lbsft: the motor's torque and
  the propeller's gyroscopic moment), taken as known terms of F.

  Two additions to the bare inversion, both measured necessary on this airframe (its roll
  mode, ~35 ms, is as fast as its servos, 40 ms): a lead filter cancels the servos' lag,
  and the inversion aims at tau / (1 - a lead-filter) (a = the airframe's own rate damping)
  for the lag the lead leaves; and a model-error estimate (JSBSim's angular acceleration
  against F + G U, low-passed at 30 rad/s) is subtracted, so that a derivative the model has
  20 % wrong leaves no steady rate error (without it, Cm0 +20 % held pitch 3 deg off).

  The attitude loops (this file) command p, q, r: a PI law on bank and pitch gives the
  desired Euler rates, a coordinated turn gives the heading rate g tan(phi) / V, and the
  inverse Euler kinematics turn them into body rates; a sideslip term is added to r. The
  commands come from the same places as the PID channels' (ap/bank-cmd-rad from ap_roll,
  ap/pitch-cmd-rad from ap_pitch), so the heading, altitude and airspeed loops are shared.

  Interface
  =========
  Inputs:
    ap/sdre/engaged            1 = this loop flies the surfaces (set by skysurf's inner loop
                               "sdre"), 0 = off: no channel below runs (the PID channels fly)
    ap/sdre/rate-hold          1 = track ap/sdre/{p,q,r}-setpoint-radps directly (tests)
    ap/bank-cmd-rad, ap/pitch-cmd-rad, ap/enabled, ap/alpha-limit-rad
    aero/coefficient/*         the derivatives: Clda, Cmde, Cndr, Clp, Cmq, Cnr, Cmalpha,
                               Clbeta, Cnbeta are required (the airframe must declare them);
                               Cldr, Cnda, Clr, Cnp, Cm0, Cmalphadot are optional and default
                               to 0 below
    inertia/*, metrics/*, aero/*, velocities/*, attitude/*, moments/*-prop-lbsft,
    accelerations/{p,q,r}dot-rad_sec2, fcs/elevator-pos-rad, fcs/left-aileron-pos-rad,
    fcs/rudder-pos-rad (the surface angles the aerodynamics read)
  Overridable constants:
    ap/sdre/tau-p-s, tau-q-s, tau-r-s    designed time constants of the rate response [s]
    ap/sdre/roll-kp [1/s], roll-ki [1/s^2], pitch-kp [1/s], pitch-ki [1/s^2]
                               attitude error to Euler-rate demand (P by default: with the
                               model-error estimate no integral is needed; an integral,
                               if set, holds at a limit)
    ap/sdre/beta-gain          yaw rate per radian of sideslip [1/s]
    ap/sdre/p-max-radps, q-max-radps, r-max-radps   body-rate command limits [rad/s]
    ap/sdre/alpha-protection-gain   nose-down pitch rate per radian above alpha-limit [1/s]
    ap/sdre/elevator-max-rad, aileron-max-rad, rudder-max-rad   surface travel, equal to
                               the FCS's aerosurface ranges [rad]
    ap/sdre/surface-rate-radps  surface rate limit, equal to the servos' [rad/s]
    ap/sdre/servo-lag-s        the servos' first-order lag, 1/25 rad/s on this airframe [s]
    ap/sdre/lead-filter-s      lag left by the servo compensation [s]
    ap/sdre/qbar-off-pa, qbar-on-pa  below qbar-off the PID channels fly (G(X) scales with
                               the dynamic pressure and becomes singular as it falls);
                               back on above qbar-on [Pa]
  Outputs:
    ap/sdre/in-control         1 while this loop drives the surfaces
    ap/sdre/{p,q,r}-cmd-radps  body-rate commands [rad/s]
    ap/sdre/{p,q,r}dot-des-radps2  desired rate derivatives [rad/s^2]
    ap/sdre/F-{p,q,r}          F(X) [rad/s^2]
    ap/sdre/{p,q,r}-model-error-radps2  the filtered model error [rad/s^2]
    ap/sdre/G-qe, G-pa, G-pr, G-ra, G-rr   the non-zero entries of G(X) [rad/s^2 per rad]
    ap/sdre/{elevator,aileron,rudder}-rad  inverted surface angles before limits [rad]
    ap/sdre/{elevator,aileron,rudder}-saturated  1 while that command is at its limit
    ap/elevator-cmd-norm, ap/aileron-cmd-norm, ap/rudder-cmd-norm  overwritten while in
                               control (the PID channels' values pass through otherwise)
  Guards: surface travel and rate limits on the commands; the PID fallback below qbar-off;
  the attitude integrators hold while their surface is saturated or the rate command rests
  on its limit, and reset while the loop is not in control.
  Load after ap_roll, ap_pitch and ap_yaw (it reads their commands and overwrites their
  outputs).
-->
<system name="ap_sdre">
  <property value="0"> ap/sdre/engaged </property>
  <property value="0"> ap/sdre/rate-hold </property>
  <property value="0"> ap/sdre/p-setpoint-radps </property>
  <property value="0"> ap/sdre/q-setpoint-radps </property>
  <property value="0"> ap/sdre/r-setpoint-radps </property>
  <property value="0"> ap/sdre/in-control </property>
  <property value="0.3"> ap/sdre/tau-p-s </property>
  <property value="0.3"> ap/sdre/tau-q-s </property>
  <property value="0.4"> ap/sdre/tau-r-s </property>
  <property value="1.3"> ap/sdre/roll-kp </property>
  <property value="0.0"> ap/sdre/roll-ki </property>
  <property value="1.3"> ap/sdre/pitch-kp </property>
  <property value="0.0"> ap/sdre/pitch-ki </property>
  <property value="2.0"> ap/sdre/beta-gain </property>
  <property value="1.5"> ap/sdre/p-max-radps </property>
  <property value="0.6"> ap/sdre/q-max-radps </property>
  <property value="1.0"> ap/sdre/r-max-radps </property>
  <property value="5.0"> ap/sdre/alpha-protection-gain </property>
  <property value="0.349"> ap/sdre/elevator-max-rad </property>
  <property value="0.349"> ap/sdre/aileron-max-rad </property>
  <property value="0.436"> ap/sdre/rudder-max-rad </property>
  <property value="5.24"> ap/sdre/surface-rate-radps </property>
  <property value="0.04"> ap/sdre/servo-lag-s </property>
  <property value="0.01"> ap/sdre/lead-filter-s </property>
  <property value="0"> ap/sdre/F-p </property>
  <property value="0"> ap/sdre/F-q </property>
  <property value="0"> ap/sdre/F-r </property>
  <property value="0"> ap/sdre/G-qe </property>
  <property value="0"> ap/sdre/G-pa </property>
  <property value="0"> ap/sdre/G-pr </property>
  <property value="0"> ap/sdre/G-ra </property>
  <property value="0"> ap/sdre/G-rr </property>
  <property value="12.0"> ap/sdre/qbar-off-pa </property>
  <property value="15.0"> ap/sdre/qbar-on-pa </property>
  <!-- optional derivatives: 0 unless the airframe declared them first -->
  <property value="0"> aero/coefficient/Cldr </property>
  <property value="0"> aero/coefficient/Cnda </property>
  <property value="0"> aero/coefficient/Clr </property>
  <property value="0"> aero/coefficient/Cnp </property>
  <property value="0"> aero/coefficient/Cm0 </property>
  <property value="0"> aero/coefficient/Cmalphadot </property>

  <channel name="sdre-engagement" execute="ap/sdre/engaged">
    <fcs_function name="ap/sdre/qbar-pa">
      <function> <product> <value> 47.880258888889 </value> <property> aero/qbar-psf </property> </product> </function>
    </fcs_function>
    <!-- hysteresis: reads its own previous output -->
    <fcs_function name="ap/sdre/in-control-fn">
      <function>
        <and>
          <gt> <property> ap/enabled </property> <value> 0.5 </value> </gt>
          <or>
            <ge> <property> ap/sdre/qbar-pa </property> <property> ap/sdre/qbar-on-pa </property> </ge>
            <and> <gt> <property> ap/sdre/in-control </property> <value> 0.5 </value> </gt>
                  <ge> <property> ap/sdre/qbar-pa </property> <property> ap/sdre/qbar-off-pa </property> </ge> </and>
          </or>
        </and>
      </function>
      <output> ap/sdre/in-control </output>
    </fcs_function>
  </channel>

  <channel name="sdre-attitude" execute="ap/sdre/engaged">
    <summer name="ap/sdre/roll-error">
      <input> ap/bank-cmd-rad </input>
      <input> -attitude/phi-rad </input>
      <output> ap/sdre/roll-error-rad </output>
    </summer>
    <summer name="ap/sdre/pitch-error">
      <input> ap/pitch-cmd-rad </input>
      <input> -attitude/theta-rad </input>
      <output> ap/sdre/pitch-error-rad </output>
    </summer>
    <!-- anti-windup: reset out of control; hold while the rate command or the surface is at
         its limit and the error pushes further into it (the previous pass's flags) -->
    <fcs_function name="ap/sdre/roll-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/sdre/in-control </property> <value> 0.5 </value> </gt>
          <and>
            <or> <gt> <property> ap/sdre/aileron-saturated </property> <value> 0.5 </value> </gt>
                 <ge> <abs> <property> ap/sdre/p-att-radps </property> </abs> <property> ap/sdre/p-max-radps </property> </ge> </or>
            <gt> <product> <property> ap/sdre/roll-error-rad </property> <property> ap/sdre/p-att-radps </property> </product> <value> 0 </value> </gt>
          </and>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/sdre/roll-trigger </output>
    </fcs_function>
    <fcs_function name="ap/sdre/pitch-trigger">
      <function>
        <ifthen>
          <gt> <property> ap/sdre/in-control </property> <value> 0.5 </value> </gt>
          <and>
            <or> <gt> <property> ap/sdre/elevator-saturated </property> <value> 0.5 </value> </gt>
                 <ge> <abs> <property> ap/sdre/q-att-radps </property> </abs> <property> ap/sdre/q-max-radps </property> </ge> </or>
            <gt> <product> <property> ap/sdre/pitch-error-rad </property> <property> ap/sdre/q-att-radps </property> </product> <value> 0 </value> </gt>
          </and>
          <value> -1 </value>
        </ifthen>
      </function>
      <output> ap/sdre/pitch-trigger </output>
    </fcs_function>
    <pid name="ap/sdre/roll-pi">
      <input> ap/sdre/roll-error-rad </input>
      <kp> ap/sdre/roll-kp </kp>
      <ki> ap/sdre/roll-ki </ki>
      <kd> 0 </kd>
      <trigger> ap/sdre/roll-trigger </trigger>
      <output> ap/sdre/phidot-des-radps </output>
    </pid>
    <pid name="ap/sdre/pitch-pi">
      <input> ap/sdre/pitch-error-rad </input>
      <kp> ap/sdre/pitch-kp </kp>
      <ki> ap/sdre/pitch-ki </ki>
      <kd> 0 </kd>
      <trigger> ap/sdre/pitch-trigger </trigger>
      <output> ap/sdre/thetadot-des-radps </output>
    </pid>
    <!-- coordinated turn: psi_dot = g tan(phi) / V (g in ft/s^2, V floored at 1 m/s) -->
    <fcs_function name="ap/sdre/psidot-des">
      <function>
        <quotient>
          <product> <value> 32.174 </value> <tan> <property> attitude/phi-rad </property> </tan> </product>
          <max> <property> velocities/vt-fps </property> <value> 3.28 </value> </max>
        </quotient>
      </function>
      <output> ap/sdre/psidot-des-radps </output>
    </fcs_function>
    <!-- inverse Euler kinematics: body rates for the desired Euler rates -->
    <fcs_function name="ap/sdre/p-att">
      <function>
        <difference>
          <property> ap/sdre/phidot-des-radps </property>
          <product> <property> ap/sdre/psidot-des-radps </property> <sin> <property> attitude/theta-rad </property> </sin> </product>
        </difference>
      </function>
      <clipto> <min> -ap/sdre/p-max-radps </min> <max> ap/sdre/p-max-radps </max> </clipto>
      <output> ap/sdre/p-att-radps </output>
    </fcs_function>
    <fcs_function name="ap/sdre/q-att">
      <function>
        <difference>
          <sum>
            <product> <property> ap/sdre/thetadot-des-radps </property> <cos> <property> attitude/phi-rad </property> </cos> </product>
            <product> <property> ap/sdre/psidot-des-radps </property> <sin> <property> attitude/phi-rad </property> </sin>
                      <cos> <property> attitude/theta-rad </property> </cos> </product>
          </sum>
          <!-- stall protection, as the PID pitch channel's: nose down above the alpha limit -->
          <product> <property> ap/sdre/alpha-protection-gain </property>
                    <max> <value> 0 </value> <difference> <property> aero/alpha-rad </property> <property> ap/alpha-limit-rad </property> </difference> </max> </product>
        </difference>
      </function>
      <clipto> <min> -ap/sdre/q-max-radps </min> <max> ap/sdre/q-max-radps </max> </clipto>
      <output> ap/sdre/q-att-radps </output>
    </fcs_function>
    <fcs_function name="ap/sdre/r-att">
      <function>
        <sum>
          <product> <value> -1 </value> <property> ap/sdre/thetadot-des-radps </property> <sin> <property> attitude/phi-rad </property> </sin> </product>
          <product> <property> ap/sdre/psidot-des-radps </property> <cos> <property> attitude/phi-rad </property> </cos>
                    <cos> <property> attitude/theta-rad </property> </cos> </product>
          <product> <property> ap/sdre/beta-gain </property> <property> aero/beta-rad </property> </product>
        </sum>
      </function>
      <clipto> <min> -ap/sdre/r-max-radps </min> <max> ap/sdre/r-max-radps </max> </clipto>
      <output> ap/sdre/r-att-radps </output>
    </fcs_function>
    <switch name="ap/sdre/p-cmd">
      <default value="ap/sdre/p-att-radps"/>
      <test value="ap/sdre/p-setpoint-radps"> ap/sdre/rate-hold == 1 </test>
      <output> ap/sdre/p-cmd-radps </output>
    </switch>
    <switch name="ap/sdre/q-cmd">
      <default value="ap/sdre/q-att-radps"/>
      <test value="ap/sdre/q-setpoint-radps"> ap/sdre/rate-hold == 1 </test>
      <output> ap/sdre/q-cmd-radps </output>
    </switch>
    <switch name="ap/sdre/r-cmd">
      <default value="ap/sdre/r-att-radps"/>
      <test value="ap/sdre/r-setpoint-radps"> ap/sdre/rate-hold == 1 </test>
      <output> ap/sdre/r-cmd-radps </output>
    </switch>
  </channel>

  <!-- terms that change only with the mass or the constants, computed every step: at a
       lower execrate they stayed 0 until the channel's first pass after engagement, and a
       glider engaged after its reset (every mission glider) inverted a zero G: NaN
       surfaces at t = 0.03 s -->
  <channel name="sdre-inertia" execute="ap/sdre/engaged">
    <!-- inertia terms (English units inside; F and G come out in rad/s^2). JSBSim's
         inertia/ixz-slugs_ft2 is the XML's ixz, which enters its inertia matrix negated:
         the J_xz of the textbook equations (J = [Jx 0 -Jxz; 0 Jy 0; -Jxz 0 Jz]) is its
         negative (checked against JSBSim's angular accelerations by skysurf's tests) -->
    <fcs_function name="ap/sdre/jxz">
      <function> <product> <value> -1 </value> <property> inertia/ixz-slugs_ft2 </property> </product> </function>
      <output> ap/sdre/jxz-slugft2 </output>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma">
      <function> <difference> <product> <property> inertia/ixx-slugs_ft2 </property> <property> inertia/izz-slugs_ft2 </property> </product>
                              <product> <property> ap/sdre/jxz-slugft2 </property> <property> ap/sdre/jxz-slugft2 </property> </product> </difference> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma1">
      <function> <quotient> <product> <property> ap/sdre/jxz-slugft2 </property>
                                      <sum> <property> inertia/ixx-slugs_ft2 </property> <product> <value> -1 </value> <property> inertia/iyy-slugs_ft2 </property> </product>
                                            <property> inertia/izz-slugs_ft2 </property> </sum> </product>
                            <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma2">
      <function> <quotient> <sum> <product> <property> inertia/izz-slugs_ft2 </property>
                                            <difference> <property> inertia/izz-slugs_ft2 </property> <property> inertia/iyy-slugs_ft2 </property> </difference> </product>
                                  <product> <property> ap/sdre/jxz-slugft2 </property> <property> ap/sdre/jxz-slugft2 </property> </product> </sum>
                            <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma7">
      <function> <quotient> <sum> <product> <property> inertia/ixx-slugs_ft2 </property>
                                            <difference> <property> inertia/ixx-slugs_ft2 </property> <property> inertia/iyy-slugs_ft2 </property> </difference> </product>
                                  <product> <property> ap/sdre/jxz-slugft2 </property> <property> ap/sdre/jxz-slugft2 </property> </product> </sum>
                            <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma3">
      <function> <quotient> <property> inertia/izz-slugs_ft2 </property> <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma4">
      <function> <quotient> <property> ap/sdre/jxz-slugft2 </property> <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/gamma8">
      <function> <quotient> <property> inertia/ixx-slugs_ft2 </property> <property> ap/sdre/gamma </property> </quotient> </function>
    </fcs_function>

    <!-- the servos' rate limit in normalised units -->
    <fcs_function name="ap/sdre/elevator-rate-norm">
      <function> <quotient> <property> ap/sdre/surface-rate-radps </property> <property> ap/sdre/elevator-max-rad </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/aileron-rate-norm">
      <function> <quotient> <property> ap/sdre/surface-rate-radps </property> <property> ap/sdre/aileron-max-rad </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/rudder-rate-norm">
      <function> <quotient> <property> ap/sdre/surface-rate-radps </property> <property> ap/sdre/rudder-max-rad </property> </quotient> </function>
    </fcs_function>
  </channel>

  <channel name="sdre-model" execute="ap/sdre/engaged">
    <!-- Model error: JSBSim's angular accelerations of the previous step against what
         F + G U predicted for it (F and G still hold that step's values here, the surface
         positions are the ones that flew it), low-pass filtered at 30 rad/s. The inversion
         subtracts it, so a derivative the model has wrong leaves no steady rate error; the
         actual surface positions keep it free of wind-up at a limit. 30 rad/s measured:
         at 10 a 20 % error in Clp stretched the roll-rate time constant by 50 %, at 60
         the nominal doublet's peak error reached 10 %. -->
    <fcs_function name="ap/sdre/p-residual-raw-fn">
      <function>
        <difference>
          <property> accelerations/pdot-rad_sec2 </property>
          <sum> <property> ap/sdre/F-p </property>
              <product> <property> ap/sdre/G-pa </property> <property> fcs/left-aileron-pos-rad </property> </product>
              <product> <property> ap/sdre/G-pr </property> <property> fcs/rudder-pos-rad </property> </product> </sum>
        </difference>
      </function>
      <output> ap/sdre/p-residual-raw </output>
    </fcs_function>
    <fcs_function name="ap/sdre/p-residual">
      <function>
        <!-- 0 until the inputs are numbers (JSBSim's first pass, before any
             acceleration exists, would start the filter from NaN) -->
        <ifthen>
          <eq> <property> ap/sdre/p-residual-raw </property> <property> ap/sdre/p-residual-raw </property> </eq>
          <property> ap/sdre/p-residual-raw </property>
          <value> 0 </value>
        </ifthen>
      </function>
      <output> ap/sdre/p-residual-radps2 </output>
    </fcs_function>
    <lag_filter name="ap/sdre/p-model-error">
      <input> ap/sdre/p-residual-radps2 </input>
      <c1> 30 </c1>
      <output> ap/sdre/p-model-error-radps2 </output>
    </lag_filter>
    <fcs_function name="ap/sdre/q-residual-raw-fn">
      <function>
        <difference>
          <property> accelerations/qdot-rad_sec2 </property>
          <sum> <property> ap/sdre/F-q </property>
              <product> <property> ap/sdre/G-qe </property> <property> fcs/elevator-pos-rad </property> </product> </sum>
        </difference>
      </function>
      <output> ap/sdre/q-residual-raw </output>
    </fcs_function>
    <fcs_function name="ap/sdre/q-residual">
      <function>
        <!-- 0 until the inputs are numbers (JSBSim's first pass, before any
             acceleration exists, would start the filter from NaN) -->
        <ifthen>
          <eq> <property> ap/sdre/q-residual-raw </property> <property> ap/sdre/q-residual-raw </property> </eq>
          <property> ap/sdre/q-residual-raw </property>
          <value> 0 </value>
        </ifthen>
      </function>
      <output> ap/sdre/q-residual-radps2 </output>
    </fcs_function>
    <lag_filter name="ap/sdre/q-model-error">
      <input> ap/sdre/q-residual-radps2 </input>
      <c1> 30 </c1>
      <output> ap/sdre/q-model-error-radps2 </output>
    </lag_filter>
    <fcs_function name="ap/sdre/r-residual-raw-fn">
      <function>
        <difference>
          <property> accelerations/rdot-rad_sec2 </property>
          <sum> <property> ap/sdre/F-r </property>
              <product> <property> ap/sdre/G-ra </property> <property> fcs/left-aileron-pos-rad </property> </product>
              <product> <property> ap/sdre/G-rr </property> <property> fcs/rudder-pos-rad </property> </product> </sum>
        </difference>
      </function>
      <output> ap/sdre/r-residual-raw </output>
    </fcs_function>
    <fcs_function name="ap/sdre/r-residual">
      <function>
        <!-- 0 until the inputs are numbers (JSBSim's first pass, before any
             acceleration exists, would start the filter from NaN) -->
        <ifthen>
          <eq> <property> ap/sdre/r-residual-raw </property> <property> ap/sdre/r-residual-raw </property> </eq>
          <property> ap/sdre/r-residual-raw </property>
          <value> 0 </value>
        </ifthen>
      </function>
      <output> ap/sdre/r-residual-radps2 </output>
    </fcs_function>
    <lag_filter name="ap/sdre/r-model-error">
      <input> ap/sdre/r-residual-radps2 </input>
      <c1> 30 </c1>
      <output> ap/sdre/r-model-error-radps2 </output>
    </lag_filter>
    <!-- qbar S b, qbar S c [lbf ft] and the dimensionless-rate factors b/2V, c/2V [s] -->
    <fcs_function name="ap/sdre/qsb">
      <function> <product> <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property> <property> metrics/bw-ft </property> </product> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/qsc">
      <function> <product> <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property> <property> metrics/cbarw-ft </property> </product> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/b2v">
      <function> <quotient> <property> metrics/bw-ft </property>
                            <product> <value> 2 </value> <max> <property> velocities/vt-fps </property> <value> 3.28 </value> </max> </product> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/c2v">
      <function> <quotient> <property> metrics/cbarw-ft </property>
                            <product> <value> 2 </value> <max> <property> velocities/vt-fps </property> <value> 3.28 </value> </max> </product> </quotient> </function>
    </fcs_function>

    <!-- rates relative to the air at this step: JSBSim's velocities/*-aero-rad_sec are
         refreshed after the systems run, one step late, and this airframe's roll mode
         (time constant ~35 ms) is fast enough for that step to matter -->
    <fcs_function name="ap/sdre/p-aero">
      <function> <difference> <property> velocities/p-rad_sec </property> <property> atmosphere/p-turb-rad_sec </property> </difference> </function>
      <output> ap/sdre/p-aero-radps </output>
    </fcs_function>
    <fcs_function name="ap/sdre/q-aero">
      <function> <difference> <property> velocities/q-rad_sec </property> <property> atmosphere/q-turb-rad_sec </property> </difference> </function>
      <output> ap/sdre/q-aero-radps </output>
    </fcs_function>
    <fcs_function name="ap/sdre/r-aero">
      <function> <difference> <property> velocities/r-rad_sec </property> <property> atmosphere/r-turb-rad_sec </property> </difference> </function>
      <output> ap/sdre/r-aero-radps </output>
    </fcs_function>

    <!-- moments without the controls' share [lbf ft]: aerodynamic plus propulsion -->
    <fcs_function name="ap/sdre/l0">
      <function>
        <sum>
          <product> <property> ap/sdre/qsb </property>
            <sum>
              <product> <property> aero/coefficient/Clbeta </property> <property> aero/beta-rad </property> </product>
              <product> <property> ap/sdre/b2v </property>
                <sum> <product> <property> aero/coefficient/Clp </property> <property> ap/sdre/p-aero-radps </property> </product>
                      <product> <property> aero/coefficient/Clr </property> <property> ap/sdre/r-aero-radps </property> </product> </sum> </product>
            </sum>
          </product>
          <property> moments/l-prop-lbsft </property>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="ap/sdre/m0">
      <function>
        <sum>
          <product> <property> ap/sdre/qsc </property>
            <sum>
              <property> aero/coefficient/Cm0 </property>
              <product> <property> aero/coefficient/Cmalpha </property> <property> aero/alpha-rad </property> </product>
              <product> <property> ap/sdre/c2v </property>
                <sum> <product> <property> aero/coefficient/Cmq </property> <property> ap/sdre/q-aero-radps </property> </product>
                      <product> <property> aero/coefficient/Cmalphadot </property> <property> aero/alphadot-rad_sec </property> </product> </sum> </product>
            </sum>
          </product>
          <property> moments/m-prop-lbsft </property>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="ap/sdre/n0">
      <function>
        <sum>
          <product> <property> ap/sdre/qsb </property>
            <sum>
              <product> <property> aero/coefficient/Cnbeta </property> <property> aero/beta-rad </property> </product>
              <product> <property> ap/sdre/b2v </property>
                <sum> <product> <property> aero/coefficient/Cnp </property> <property> ap/sdre/p-aero-radps </property> </product>
                      <product> <property> aero/coefficient/Cnr </property> <property> ap/sdre/r-aero-radps </property> </product> </sum> </product>
            </sum>
          </product>
          <property> moments/n-prop-lbsft </property>
        </sum>
      </function>
    </fcs_function>

    <!-- F(X) [rad/s^2] -->
    <fcs_function name="ap/sdre/F-p-fn">
      <function>
        <sum>
          <product> <property> ap/sdre/gamma1 </property> <property> velocities/p-rad_sec </property> <property> velocities/q-rad_sec </property> </product>
          <product> <value> -1 </value> <property> ap/sdre/gamma2 </property> <property> velocities/q-rad_sec </property> <property> velocities/r-rad_sec </property> </product>
          <product> <property> ap/sdre/gamma3 </property> <property> ap/sdre/l0 </property> </product>
          <product> <property> ap/sdre/gamma4 </property> <property> ap/sdre/n0 </property> </product>
        </sum>
      </function>
      <output> ap/sdre/F-p </output>
    </fcs_function>
    <fcs_function name="ap/sdre/F-q-fn">
      <function>
        <quotient>
          <sum>
            <product> <difference> <property> inertia/izz-slugs_ft2 </property> <property> inertia/ixx-slugs_ft2 </property> </difference>
                      <property> velocities/p-rad_sec </property> <property> velocities/r-rad_sec </property> </product>
            <product> <property> ap/sdre/jxz-slugft2 </property>
                      <difference> <product> <property> velocities/r-rad_sec </property> <property> velocities/r-rad_sec </property> </product>
                                   <product> <property> velocities/p-rad_sec </property> <property> velocities/p-rad_sec </property> </product> </difference> </product>
            <property> ap/sdre/m0 </property>
          </sum>
          <property> inertia/iyy-slugs_ft2 </property>
        </quotient>
      </function>
      <output> ap/sdre/F-q </output>
    </fcs_function>
    <fcs_function name="ap/sdre/F-r-fn">
      <function>
        <sum>
          <product> <property> ap/sdre/gamma7 </property> <property> velocities/p-rad_sec </property> <property> velocities/q-rad_sec </property> </product>
          <product> <value> -1 </value> <property> ap/sdre/gamma1 </property> <property> velocities/q-rad_sec </property> <property> velocities/r-rad_sec </property> </product>
          <product> <property> ap/sdre/gamma4 </property> <property> ap/sdre/l0 </property> </product>
          <product> <property> ap/sdre/gamma8 </property> <property> ap/sdre/n0 </property> </product>
        </sum>
      </function>
      <output> ap/sdre/F-r </output>
    </fcs_function>

    <!-- G(X), columns in the order of U = [de, da, dr] [rad/s^2 per rad]:
           [ 0     G-pa  G-pr ]
           [ G-qe  0     0    ]
           [ 0     G-ra  G-rr ]                                                        -->
    <fcs_function name="ap/sdre/G-qe-fn">
      <function> <quotient> <product> <property> ap/sdre/qsc </property> <property> aero/coefficient/Cmde </property> </product>
                            <property> inertia/iyy-slugs_ft2 </property> </quotient> </function>
      <output> ap/sdre/G-qe </output>
    </fcs_function>
    <fcs_function name="ap/sdre/G-pa-fn">
      <function> <product> <property> ap/sdre/qsb </property>
                           <sum> <product> <property> ap/sdre/gamma3 </property> <property> aero/coefficient/Clda </property> </product>
                                 <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Cnda </property> </product> </sum> </product> </function>
      <output> ap/sdre/G-pa </output>
    </fcs_function>
    <fcs_function name="ap/sdre/G-pr-fn">
      <function> <product> <property> ap/sdre/qsb </property>
                           <sum> <product> <property> ap/sdre/gamma3 </property> <property> aero/coefficient/Cldr </property> </product>
                                 <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Cndr </property> </product> </sum> </product> </function>
      <output> ap/sdre/G-pr </output>
    </fcs_function>
    <fcs_function name="ap/sdre/G-ra-fn">
      <function> <product> <property> ap/sdre/qsb </property>
                           <sum> <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Clda </property> </product>
                                 <product> <property> ap/sdre/gamma8 </property> <property> aero/coefficient/Cnda </property> </product> </sum> </product> </function>
      <output> ap/sdre/G-ra </output>
    </fcs_function>
    <fcs_function name="ap/sdre/G-rr-fn">
      <function> <product> <property> ap/sdre/qsb </property>
                           <sum> <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Cldr </property> </product>
                                 <product> <property> ap/sdre/gamma8 </property> <property> aero/coefficient/Cndr </property> </product> </sum> </product> </function>
      <output> ap/sdre/G-rr </output>
    </fcs_function>

    <!-- the airframe's own rate damping, a = dF/dX on the diagonal [1/s] -->
    <fcs_function name="ap/sdre/a-p">
      <function> <product> <property> ap/sdre/qsb </property> <property> ap/sdre/b2v </property>
                           <sum> <product> <property> ap/sdre/gamma3 </property> <property> aero/coefficient/Clp </property> </product>
                                 <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Cnp </property> </product> </sum> </product> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/a-q">
      <function> <quotient> <product> <property> ap/sdre/qsc </property> <property> ap/sdre/c2v </property> <property> aero/coefficient/Cmq </property> </product>
                            <property> inertia/iyy-slugs_ft2 </property> </quotient> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/a-r">
      <function> <product> <property> ap/sdre/qsb </property> <property> ap/sdre/b2v </property>
                           <sum> <product> <property> ap/sdre/gamma4 </property> <property> aero/coefficient/Clr </property> </product>
                                 <product> <property> ap/sdre/gamma8 </property> <property> aero/coefficient/Cnr </property> </product> </sum> </product> </function>
    </fcs_function>
    <!-- The lag the lead filter leaves between the inversion and the surface delays the
         cancellation of that damping and stretches the achieved time constant by
         (1 - a lead-filter). The inversion aims at tau / (1 - a lead-filter), so that the
         rates follow the designed tau. -->
    <fcs_function name="ap/sdre/pdot-des">
      <function> <quotient> <product> <difference> <property> ap/sdre/p-cmd-radps </property> <property> velocities/p-rad_sec </property> </difference>
                                      <difference> <value> 1 </value> <product> <property> ap/sdre/a-p </property> <property> ap/sdre/lead-filter-s </property> </product> </difference> </product>
                            <property> ap/sdre/tau-p-s </property> </quotient> </function>
      <output> ap/sdre/pdot-des-radps2 </output>
    </fcs_function>
    <fcs_function name="ap/sdre/qdot-des">
      <function> <quotient> <product> <difference> <property> ap/sdre/q-cmd-radps </property> <property> velocities/q-rad_sec </property> </difference>
                                      <difference> <value> 1 </value> <product> <property> ap/sdre/a-q </property> <property> ap/sdre/lead-filter-s </property> </product> </difference> </product>
                            <property> ap/sdre/tau-q-s </property> </quotient> </function>
      <output> ap/sdre/qdot-des-radps2 </output>
    </fcs_function>
    <fcs_function name="ap/sdre/rdot-des">
      <function> <quotient> <product> <difference> <property> ap/sdre/r-cmd-radps </property> <property> velocities/r-rad_sec </property> </difference>
                                      <difference> <value> 1 </value> <product> <property> ap/sdre/a-r </property> <property> ap/sdre/lead-filter-s </property> </product> </difference> </product>
                            <property> ap/sdre/tau-r-s </property> </quotient> </function>
      <output> ap/sdre/rdot-des-radps2 </output>
    </fcs_function>
  </channel>

  <channel name="sdre-inversion" execute="ap/sdre/engaged">
    <!-- the elevator row alone; the (da, dr) block by Cramer's rule -->
    <fcs_function name="ap/sdre/elevator">
      <function> <quotient> <difference> <property> ap/sdre/qdot-des-radps2 </property> <property> ap/sdre/F-q </property> <property> ap/sdre/q-model-error-radps2 </property> </difference>
                            <property> ap/sdre/G-qe </property> </quotient> </function>
      <output> ap/sdre/elevator-rad </output>
    </fcs_function>
    <fcs_function name="ap/sdre/det">
      <function> <difference> <product> <property> ap/sdre/G-pa </property> <property> ap/sdre/G-rr </property> </product>
                              <product> <property> ap/sdre/G-pr </property> <property> ap/sdre/G-ra </property> </product> </difference> </function>
    </fcs_function>
    <fcs_function name="ap/sdre/aileron">
      <function>
        <quotient>
          <difference>
            <product> <property> ap/sdre/G-rr </property> <difference> <property> ap/sdre/pdot-des-radps2 </property> <property> ap/sdre/F-p </property> <property> ap/sdre/p-model-error-radps2 </property> </difference> </product>
            <product> <property> ap/sdre/G-pr </property> <difference> <property> ap/sdre/rdot-des-radps2 </property> <property> ap/sdre/F-r </property> <property> ap/sdre/r-model-error-radps2 </property> </difference> </product>
          </difference>
          <property> ap/sdre/det </property>
        </quotient>
      </function>
      <output> ap/sdre/aileron-rad </output>
    </fcs_function>
    <fcs_function name="ap/sdre/rudder">
      <function>
        <quotient>
          <difference>
            <product> <property> ap/sdre/G-pa </property> <difference> <property> ap/sdre/rdot-des-radps2 </property> <property> ap/sdre/F-r </property> <property> ap/sdre/r-model-error-radps2 </property> </difference> </product>
            <product> <property> ap/sdre/G-ra </property> <difference> <property> ap/sdre/pdot-des-radps2 </property> <property> ap/sdre/F-p </property> <property> ap/sdre/p-model-error-radps2 </property> </difference> </product>
          </difference>
          <property> ap/sdre/det </property>
        </quotient>
      </function>
      <output> ap/sdre/rudder-rad </output>
    </fcs_function>

    <!-- guards: saturation flags, then travel and rate limits, in normalised units -->
    <fcs_function name="ap/sdre/elevator-sat">
      <function> <ge> <abs> <property> ap/sdre/elevator-rad </property> </abs> <property> ap/sdre/elevator-max-rad </property> </ge> </function>
      <output> ap/sdre/elevator-saturated </output>
    </fcs_function>
    <fcs_function name="ap/sdre/aileron-sat">
      <function> <ge> <abs> <property> ap/sdre/aileron-rad </property> </abs> <property> ap/sdre/aileron-max-rad </property> </ge> </function>
      <output> ap/sdre/aileron-saturated </output>
    </fcs_function>
    <fcs_function name="ap/sdre/rudder-sat">
      <function> <ge> <abs> <property> ap/sdre/rudder-rad </property> </abs> <property> ap/sdre/rudder-max-rad </property> </ge> </function>
      <output> ap/sdre/rudder-saturated </output>
    </fcs_function>
    <!-- servo compensation: the lead (servo-lag s + 1) / (lead-filter s + 1) cancels the
         servos' first-order lag (25 rad/s on this airframe), leaving a lag of lead-filter.
         Without it the inversion cancels the airframe's own roll and pitch damping late:
         the roll mode (~35 ms) is as fast as the servo, and the achieved rate time constant
         would be tau (1 + servo-lag / roll-mode time constant), about twice the design. -->
    <lead_lag_filter name="ap/sdre/elevator-lead">
      <input> ap/sdre/elevator-rad </input>
      <c1> ap/sdre/servo-lag-s </c1> <c2> 1 </c2>
      <c3> ap/sdre/lead-filter-s </c3> <c4> 1 </c4>
    </lead_lag_filter>
    <lead_lag_filter name="ap/sdre/aileron-lead">
      <input> ap/sdre/aileron-rad </input>
      <c1> ap/sdre/servo-lag-s </c1> <c2> 1 </c2>
      <c3> ap/sdre/lead-filter-s </c3> <c4> 1 </c4>
    </lead_lag_filter>
    <lead_lag_filter name="ap/sdre/rudder-lead">
      <input> ap/sdre/rudder-rad </input>
      <c1> ap/sdre/servo-lag-s </c1> <c2> 1 </c2>
      <c3> ap/sdre/lead-filter-s </c3> <c4> 1 </c4>
    </lead_lag_filter>
    <fcs_function name="ap/sdre/elevator-norm">
      <function> <quotient> <property> ap/sdre/elevator-lead </property> <property> ap/sdre/elevator-max-rad </property> </quotient> </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
    <fcs_function name="ap/sdre/aileron-norm">
      <function> <quotient> <property> ap/sdre/aileron-lead </property> <property> ap/sdre/aileron-max-rad </property> </quotient> </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
    <fcs_function name="ap/sdre/rudder-norm">
      <function> <quotient> <property> ap/sdre/rudder-lead </property> <property> ap/sdre/rudder-max-rad </property> </quotient> </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
    <actuator name="ap/sdre/elevator-limited">
      <input> ap/sdre/elevator-norm </input>
      <rate_limit> ap/sdre/elevator-rate-norm </rate_limit>
    </actuator>
    <actuator name="ap/sdre/aileron-limited">
      <input> ap/sdre/aileron-norm </input>
      <rate_limit> ap/sdre/aileron-rate-norm </rate_limit>
    </actuator>
    <actuator name="ap/sdre/rudder-limited">
      <input> ap/sdre/rudder-norm </input>
      <rate_limit> ap/sdre/rudder-rate-norm </rate_limit>
    </actuator>

    <!-- hand-over: in control, the inversion's commands; else the PID channels' pass -->
    <switch name="ap/sdre/elevator-out">
      <default value="ap/elevator-cmd-norm"/>
      <test value="ap/sdre/elevator-limited"> ap/sdre/in-control == 1 </test>
      <output> ap/elevator-cmd-norm </output>
    </switch>
    <switch name="ap/sdre/aileron-out">
      <default value="ap/aileron-cmd-norm"/>
      <test value="ap/sdre/aileron-limited"> ap/sdre/in-control == 1 </test>
      <output> ap/aileron-cmd-norm </output>
    </switch>
    <switch name="ap/sdre/rudder-out">
      <default value="ap/rudder-cmd-norm"/>
      <test value="ap/sdre/rudder-limited"> ap/sdre/in-control == 1 </test>
      <output> ap/rudder-cmd-norm </output>
    </switch>
  </channel>
</system>
