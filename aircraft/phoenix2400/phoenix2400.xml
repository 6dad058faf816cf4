<?xml version="1.0"?>
<!--
  Volantex Phoenix 2400 motor-glider for skysurf.

  No manufacturer polar or aerodynamic model of this airframe is public. Every
  number below is labelled:
    [spec] published figure (span 2.40 m, length 1.132 m, all-up ~1.16 kg without
           a large pack);
    [est]  an engineering estimate, with its reasoning beside it.
  The non-dimensional coefficients are typical of a 2.4 m, aspect-ratio-13 foam
  glider with a T-/V-tail; they were checked only against plausibility anchors
  (similar 2.3 m foam gliders of 1.3-1.55 kg stall at 6.4-6.9 m/s; best glide
  ratio in the mid teens). `skysurf polar` measures what this file flies.

  Frames: structural x aft from the nose, y right, z up, metres.
  The aerodynamic reference point is placed at the CG, so the moment
  coefficients below act about the CG (a mass change leaves the trim point).
-->
<fdm_config name="phoenix2400" version="2.0" release="ALPHA">

  <fileheader>
    <author>skysurf developers</author>
    <filecreationdate>2026-12-12</filecreationdate>
    <version>1.0</version>
    <description>Phoenix 2400 electric motor-glider (estimated model, see notes)</description>
  </fileheader>

  <metrics>
    <!-- [spec] span 2.40 m -->
    <wingspan unit="M"> 2.40 </wingspan>
    <!-- [est] 0.44 m^2 from span x mean chord 0.185 m (tapered foam wing, 0.40-0.46 plausible);
         aspect ratio b^2/S = 13.1 -->
    <wingarea unit="M2"> 0.44 </wingarea>
    <chord unit="M"> 0.185 </chord>
    <!-- [est] tail surfaces scaled from photographs: tail volume ~0.45 (h), ~0.03 (v) -->
    <htailarea unit="M2"> 0.060 </htailarea>
    <htailarm unit="M"> 0.62 </htailarm>
    <vtailarea unit="M2"> 0.035 </vtailarea>
    <vtailarm unit="M"> 0.65 </vtailarm>
    <!-- [est] wing leading edge 0.38 m aft of the nose; CG and AERORP at 30 % MAC -->
    <location name="AERORP" unit="M">
      <x> 0.436 </x> <y> 0 </y> <z> 0 </z>
    </location>
    <location name="EYEPOINT" unit="M">
      <x> 0.20 </x> <y> 0 </y> <z> 0.03 </z>
    </location>
    <location name="VRP" unit="M">
      <x> 0.436 </x> <y> 0 </y> <z> 0 </z>
    </location>
  </metrics>

  <mass_balance>
    <!-- [est] inertia from a component build-up (wing panels, fuselage, tail, pack),
         Ixx 0.15, Iyy 0.095, Izz 0.24, Ixz 0.005 kg m^2 -->
    <ixx unit="KG*M2"> 0.150 </ixx>
    <iyy unit="KG*M2"> 0.095 </iyy>
    <izz unit="KG*M2"> 0.240 </izz>
    <ixz unit="KG*M2"> 0.005 </ixz>
    <!-- [est] 1.35 kg all-up: airframe and servos ~0.95 kg, 3S 50 Wh pack ~0.33 kg,
         avionics ~0.07 kg (range 1.2-1.5 kg) -->
    <emptywt unit="KG"> 1.35 </emptywt>
    <location name="CG" unit="M">
      <x> 0.436 </x> <y> 0 </y> <z> 0 </z>
    </location>
  </mass_balance>

  <ground_reactions>
    <!-- Structural skids only: skysurf flies above the ground; these keep a
         touchdown finite instead of letting the model fall through the terrain. -->
    <contact type="STRUCTURE" name="NOSE_SKID">
      <location unit="M"> <x> 0.05 </x> <y> 0 </y> <z> -0.06 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 600 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 60 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="BELLY_SKID">
      <location unit="M"> <x> 0.50 </x> <y> 0 </y> <z> -0.06 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 600 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 60 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="LEFT_TIP">
      <location unit="M"> <x> 0.48 </x> <y> -1.20 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 600 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 60 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="RIGHT_TIP">
      <location unit="M"> <x> 0.48 </x> <y> 1.20 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 600 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 60 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="TAIL_SKID">
      <location unit="M"> <x> 1.10 </x> <y> 0 </y> <z> -0.02 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 600 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 60 </damping_coeff>
    </contact>
  </ground_reactions>

  <propulsion>
    <!-- [est] brushless outrunner on 3S in the nose driving a 12x6 in folding propeller -->
    <engine file="phoenix2400_motor">
      <thruster file="phoenix2400_prop">
        <location unit="M"> <x> 0.0 </x> <y> 0 </y> <z> 0.0 </z> </location>
        <orient unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 0 </yaw> </orient>
        <sense> 1 </sense>
        <p_factor> 0 </p_factor>
      </thruster>
    </engine>
  </propulsion>

  <!-- This airframe's values of the generic systems' overridable constants. JSBSim keeps
       the first value a property is given, so this block, read before the systems, wins
       over the generic defaults in Systems/ap_*.xml and battery.xml. Another airframe
       folder carries copies of the generic files and its own numbers here. -->
  <system name="phoenix2400-settings">
    <!-- autopilot limits: bank, pitch-up and climb throttle come from airframe.toml -->
    <property value="-0.262"> ap/pitch-min-rad </property>
    <!-- autopilot gains (tuned in closed loop: skysurf step-response) -->
    <property value="6.0"> ap/roll-kp </property>
    <property value="2.0"> ap/roll-ki </property>
    <property value="0.1"> ap/roll-kd </property>
    <property value="0.5"> ap/heading-kp </property>
    <property value="0.0"> ap/heading-ki </property>
    <property value="0.0"> ap/heading-kd </property>
    <property value="8.0"> ap/pitch-kp </property>
    <property value="8.0"> ap/pitch-ki </property>
    <property value="1.0"> ap/pitch-kd </property>
    <property value="0.04"> ap/altitude-kp </property>
    <property value="0.001"> ap/altitude-ki </property>
    <property value="0.02"> ap/altitude-kd </property>
    <property value="0.05"> ap/airspeed-pitch-kp </property>
    <property value="0.02"> ap/airspeed-pitch-ki </property>
    <property value="0.0"> ap/airspeed-pitch-kd </property>
    <property value="0.2"> ap/airspeed-throttle-kp </property>
    <property value="0.05"> ap/airspeed-throttle-ki </property>
    <property value="1.0"> ap/yaw-beta-gain </property>
    <property value="0.3"> ap/yaw-damper-gain </property>
  </system>
  <!-- The aerodynamic derivatives: one named property each, read by the aerodynamic
       functions below and by the dynamic-inversion inner loop (Systems/ap_sdre.xml), so
       the model and the controller's model of it have one source. Angles and the
       dimensionless rates p b/2V, q c/2V, r b/2V in radians; per radian. Declared here,
       before the systems, so these values win over any default a generic system gives. -->
  <system name="phoenix2400-aero-derivatives">
    <!-- [est] CLq 4.0 /rad: the tail's lift with pitch rate -->
    <property value="4.0"> aero/coefficient/CLq </property>
    <!-- [est] CLde 0.24 /rad -->
    <property value="0.24"> aero/coefficient/CLde </property>
    <!-- [est] CYbeta -0.30 /rad -->
    <property value="-0.30"> aero/coefficient/CYbeta </property>
    <!-- [est] CYdr 0.10 /rad (positive rudder yaws the nose left) -->
    <property value="0.10"> aero/coefficient/CYdr </property>
    <!-- [est] Clbeta -0.08 /rad (polyhedral) -->
    <property value="-0.08"> aero/coefficient/Clbeta </property>
    <!-- [est] Clp -0.55 -->
    <property value="-0.55"> aero/coefficient/Clp </property>
    <!-- [est] Clr +0.15 (about CL/4 at cruise CL) -->
    <property value="0.15"> aero/coefficient/Clr </property>
    <!-- [est] Clda +0.17 /rad (positive aileron rolls right); no Cldr: the rudder's
         roll moment is left out of this model -->
    <property value="0.17"> aero/coefficient/Clda </property>
    <!-- [est] Cm0 +0.02, Cmalpha -0.70 /rad (static margin ~13 % MAC) -->
    <property value="0.02"> aero/coefficient/Cm0 </property>
    <property value="-0.70"> aero/coefficient/Cmalpha </property>
    <!-- [est] Cmq -15, Cmalphadot -5 -->
    <property value="-15"> aero/coefficient/Cmq </property>
    <property value="-5"> aero/coefficient/Cmalphadot </property>
    <!-- [est] Cmde -0.90 /rad (positive elevator pitches the nose down) -->
    <property value="-0.90"> aero/coefficient/Cmde </property>
    <!-- [est] Cnbeta +0.05 /rad (weathercock stability) -->
    <property value="0.05"> aero/coefficient/Cnbeta </property>
    <!-- [est] Cnp -0.06, Cnr -0.05 -->
    <property value="-0.06"> aero/coefficient/Cnp </property>
    <property value="-0.05"> aero/coefficient/Cnr </property>
    <!-- [est] Cnda -0.015 /rad (adverse yaw) -->
    <property value="-0.015"> aero/coefficient/Cnda </property>
    <!-- [est] Cndr -0.035 /rad (positive rudder yaws the nose left) -->
    <property value="-0.035"> aero/coefficient/Cndr </property>
  </system>
  <!-- Autopilot channels, in execution order: modes, outer loops, inner loops (the PID
       channels, then the dynamic inversion, idle unless engaged, which overwrites their
       surface commands while it flies). -->
  <system file="ap_modes"/>
  <system file="ap_heading"/>
  <system file="ap_altitude"/>
  <system file="ap_airspeed"/>
  <system file="ap_pitch"/>
  <system file="ap_roll"/>
  <system file="ap_yaw"/>
  <system file="ap_sdre"/>
  <system file="battery"/>
  <system file="faults"/>

  <flight_control name="phoenix2400-fcs">
    <!-- Pilot (fcs/*-cmd-norm) and autopilot (ap/*-cmd-norm) commands are summed,
         clipped, scaled to surface angles and passed through a first-order servo
         lag. [est] surfaces +-20 deg (elevator, ailerons), +-25 deg (rudder), servo
         bandwidth 25 rad/s, rate limit 300 deg/s. A stuck surface (Systems/faults.xml)
         switches its servo's input to the held deflection. -->
    <property value="0"> ap/elevator-cmd-norm </property>
    <property value="0"> ap/aileron-cmd-norm </property>
    <property value="0"> ap/rudder-cmd-norm </property>
    <property value="0"> ap/throttle-cmd-norm </property>

    <channel name="Pitch">
      <summer name="fcs/pitch-sum">
        <input> fcs/elevator-cmd-norm </input>
        <input> fcs/pitch-trim-cmd-norm </input>
        <input> ap/elevator-cmd-norm </input>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/elevator-cmd-rad">
        <input> fcs/pitch-sum </input>
        <range> <min> -0.349 </min> <max> 0.349 </max> </range>
      </aerosurface_scale>
      <switch name="fcs/elevator-fault-gate">
        <default value="fcs/elevator-cmd-rad"/>
        <test value="faults/elevator/stuck-rad"> faults/elevator/stuck == 1 </test>
      </switch>
      <actuator name="fcs/elevator-actuator">
        <input> fcs/elevator-fault-gate </input>
        <lag> 25 </lag>
        <rate_limit> 5.24 </rate_limit>
        <clipto> <min> -0.349 </min> <max> 0.349 </max> </clipto>
        <output> fcs/elevator-pos-rad </output>
      </actuator>
      <pure_gain name="fcs/elevator-pos-normalized">
        <input> fcs/elevator-pos-rad </input>
        <gain> 2.8653 </gain>
        <output> fcs/elevator-pos-norm </output>
      </pure_gain>
    </channel>

    <channel name="Roll">
      <summer name="fcs/roll-sum">
        <input> fcs/aileron-cmd-norm </input>
        <input> fcs/roll-trim-cmd-norm </input>
        <input> ap/aileron-cmd-norm </input>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/aileron-cmd-rad">
        <input> fcs/roll-sum </input>
        <range> <min> -0.349 </min> <max> 0.349 </max> </range>
      </aerosurface_scale>
      <switch name="fcs/aileron-fault-gate">
        <default value="fcs/aileron-cmd-rad"/>
        <test value="faults/aileron/stuck-rad"> faults/aileron/stuck == 1 </test>
      </switch>
      <actuator name="fcs/aileron-actuator">
        <input> fcs/aileron-fault-gate </input>
        <lag> 25 </lag>
        <rate_limit> 5.24 </rate_limit>
        <clipto> <min> -0.349 </min> <max> 0.349 </max> </clipto>
        <output> fcs/left-aileron-pos-rad </output>
      </actuator>
      <pure_gain name="fcs/right-aileron">
        <input> fcs/left-aileron-pos-rad </input>
        <gain> -1 </gain>
        <output> fcs/right-aileron-pos-rad </output>
      </pure_gain>
      <pure_gain name="fcs/aileron-pos-normalized">
        <input> fcs/left-aileron-pos-rad </input>
        <gain> 2.8653 </gain>
        <output> fcs/left-aileron-pos-norm </output>
      </pure_gain>
    </channel>

    <channel name="Yaw">
      <summer name="fcs/yaw-sum">
        <input> fcs/rudder-cmd-norm </input>
        <input> fcs/yaw-trim-cmd-norm </input>
        <input> ap/rudder-cmd-norm </input>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/rudder-cmd-rad">
        <input> fcs/yaw-sum </input>
        <range> <min> -0.436 </min> <max> 0.436 </max> </range>
      </aerosurface_scale>
      <switch name="fcs/rudder-fault-gate">
        <default value="fcs/rudder-cmd-rad"/>
        <test value="faults/rudder/stuck-rad"> faults/rudder/stuck == 1 </test>
      </switch>
      <actuator name="fcs/rudder-actuator">
        <input> fcs/rudder-fault-gate </input>
        <lag> 25 </lag>
        <rate_limit> 5.24 </rate_limit>
        <clipto> <min> -0.436 </min> <max> 0.436 </max> </clipto>
        <output> fcs/rudder-pos-rad </output>
      </actuator>
      <pure_gain name="fcs/rudder-pos-normalized">
        <input> fcs/rudder-pos-rad </input>
        <gain> 2.2936 </gain>
        <output> fcs/rudder-pos-norm </output>
      </pure_gain>
    </channel>

    <channel name="Throttle">
      <!-- The applied throttle is kept in its own property: FGFCS resets
           fcs/throttle-pos-norm to the command at the start of every pass, and the
           battery system (which runs before this channel) must read what the
           motor really received on the previous pass. An empty battery or a failed motor
           (Systems/faults.xml) cuts the motor. -->
      <summer name="fcs/throttle-sum">
        <input> fcs/throttle-cmd-norm </input>
        <input> ap/throttle-cmd-norm </input>
        <clipto> <min> 0 </min> <max> 1 </max> </clipto>
      </summer>
      <fcs_function name="fcs/throttle-applied">
        <function>
          <product>
            <property> fcs/throttle-sum </property>
            <property> electrical/battery/available </property>
            <property> faults/motor/gate </property>
          </product>
        </function>
        <output> fcs/throttle-applied-norm </output>
      </fcs_function>
      <pure_gain name="fcs/throttle-to-engine">
        <input> fcs/throttle-applied-norm </input>
        <gain> 1 </gain>
        <output> fcs/throttle-pos-norm </output>
      </pure_gain>
    </channel>
  </flight_control>

  <aerodynamics>
    <!-- Helper terms. Dimensionless rates use our own c/(2V) and b/(2V) with V floored
         at 1 m/s, and CL is computed here: JSBSim's aero/cl-squared is refreshed only
         above qbar 1 psf (~8.8 m/s), below which induced drag would vanish. -->
    <function name="aero/function/v-floor-fps">
      <max> <property> velocities/vt-fps </property> <value> 3.28 </value> </max>
    </function>
    <function name="aero/function/ci2vel">
      <quotient>
        <property> metrics/cbarw-ft </property>
        <product> <value> 2 </value> <property> aero/function/v-floor-fps </property> </product>
      </quotient>
    </function>
    <function name="aero/function/bi2vel">
      <quotient>
        <property> metrics/bw-ft </property>
        <product> <value> 2 </value> <property> aero/function/v-floor-fps </property> </product>
      </quotient>
    </function>

    <!-- [est] CL(alpha): CL0 0.35 (cambered section), lift slope 5.2 /rad (AR 13.1,
         e = 0.8: 2 pi AR / (AR + 2)), CLmax 1.15 at 10 deg (foam, Re ~ 1e5), gentle
         stall, flat-plate values beyond. -->
    <function name="aero/function/cl-alpha">
      <table>
        <independentVar lookup="row"> aero/alpha-rad </independentVar>
        <tableData>
          -1.570   0.00
          -0.600  -0.70
          -0.350  -0.55
          -0.250  -0.62
          -0.200  -0.60
          -0.150  -0.43
           0.000   0.35
           0.120   0.974
           0.140   1.070
           0.160   1.130
           0.175   1.150
           0.200   1.100
           0.250   0.950
           0.350   0.850
           0.500   0.900
           0.800   0.900
           1.570   0.00
        </tableData>
      </table>
    </function>
    <function name="aero/function/cl">
      <sum>
        <property> aero/function/cl-alpha </property>
        <!-- pitch-rate lift, aero/coefficient/CLq -->
        <product> <property> aero/coefficient/CLq </property> <property> aero/function/ci2vel </property>
                  <property> velocities/q-aero-rad_sec </property> </product>
        <!-- elevator lift, aero/coefficient/CLde -->
        <product> <property> aero/coefficient/CLde </property> <property> fcs/elevator-pos-rad </property> </product>
      </sum>
    </function>

    <axis name="LIFT">
      <function name="aero/force/lift">
        <description>Lift from the computed CL</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/function/cl </property>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag-basic">
        <description>Parasite drag: [est] CD0 0.027 (wing profile at Re ~ 1e5 plus
          fuselage, tail and folded prop)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.027 </value>
        </product>
      </function>
      <function name="aero/force/drag-induced">
        <description>Induced drag k CL^2, [est] k = 1/(pi e AR) = 0.0304 with e = 0.8</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.0304 </value>
          <property> aero/function/cl </property>
          <property> aero/function/cl </property>
        </product>
      </function>
      <function name="aero/force/drag-profile-high-cl">
        <description>[est] profile-drag rise at high CL, 0.04 (CL - 0.6)^2 above CL 0.6: the
          edge of the laminar bucket of a thin section at Re ~ 1e5. Puts minimum sink at
          CL ~ 1.0 (about 1.06 times the stall speed), as flown by gliders of this class.</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.04 </value>
          <max> <value> 0 </value> <difference> <property> aero/function/cl </property> <value> 0.6 </value> </difference> </max>
          <max> <value> 0 </value> <difference> <property> aero/function/cl </property> <value> 0.6 </value> </difference> </max>
        </product>
      </function>
      <function name="aero/force/drag-stall">
        <description>[est] separated-flow drag rise beyond CLmax</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <table>
            <independentVar lookup="row"> aero/alpha-rad </independentVar>
            <tableData>
              -1.570  1.20
              -0.500  0.30
              -0.250  0.05
              -0.180  0.00
               0.175  0.00
               0.250  0.05
               0.500  0.30
               1.570  1.20
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/force/drag-beta">
        <description>[est] sideslip drag 0.20 beta^2</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.20 </value>
          <property> aero/beta-rad </property>
          <property> aero/beta-rad </property>
        </product>
      </function>
      <function name="aero/force/drag-de">
        <description>[est] elevator deflection drag 0.03 |de|</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.03 </value>
          <abs> <property> fcs/elevator-pos-rad </property> </abs>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side-beta">
        <description>sideslip side force, aero/coefficient/CYbeta</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> aero/coefficient/CYbeta </property> <property> aero/beta-rad </property>
        </product>
      </function>
      <function name="aero/force/side-dr">
        <description>rudder side force, aero/coefficient/CYdr</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> aero/coefficient/CYdr </property> <property> fcs/rudder-pos-rad </property>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll-beta">
        <description>dihedral effect, aero/coefficient/Clbeta</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/coefficient/Clbeta </property> <property> aero/beta-rad </property>
        </product>
      </function>
      <function name="aero/moment/roll-p">
        <description>roll damping, aero/coefficient/Clp</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property> <property> aero/function/bi2vel </property>
          <property> aero/coefficient/Clp </property> <property> velocities/p-aero-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/roll-r">
        <description>roll due to yaw rate, aero/coefficient/Clr</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property> <property> aero/function/bi2vel </property>
          <property> aero/coefficient/Clr </property> <property> velocities/r-aero-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/roll-da">
        <description>aileron roll power, aero/coefficient/Clda</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/coefficient/Clda </property> <property> fcs/left-aileron-pos-rad </property>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch-basic">
        <description>static pitching moment, aero/coefficient/Cm0 and Cmalpha</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <sum>
            <property> aero/coefficient/Cm0 </property>
            <product> <property> aero/coefficient/Cmalpha </property> <property> aero/alpha-rad </property> </product>
          </sum>
        </product>
      </function>
      <function name="aero/moment/pitch-q">
        <description>pitch damping, aero/coefficient/Cmq</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property> <property> aero/function/ci2vel </property>
          <property> aero/coefficient/Cmq </property> <property> velocities/q-aero-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/pitch-alphadot">
        <description>downwash lag, aero/coefficient/Cmalphadot</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property> <property> aero/function/ci2vel </property>
          <property> aero/coefficient/Cmalphadot </property> <property> aero/alphadot-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/pitch-de">
        <description>elevator pitch power, aero/coefficient/Cmde</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> aero/coefficient/Cmde </property> <property> fcs/elevator-pos-rad </property>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw-beta">
        <description>weathercock stability, aero/coefficient/Cnbeta</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/coefficient/Cnbeta </property> <property> aero/beta-rad </property>
        </product>
      </function>
      <function name="aero/moment/yaw-p">
        <description>yaw due to roll rate, aero/coefficient/Cnp</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property> <property> aero/function/bi2vel </property>
          <property> aero/coefficient/Cnp </property> <property> velocities/p-aero-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/yaw-r">
        <description>yaw damping, aero/coefficient/Cnr</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property> <property> aero/function/bi2vel </property>
          <property> aero/coefficient/Cnr </property> <property> velocities/r-aero-rad_sec </property>
        </product>
      </function>
      <function name="aero/moment/yaw-da">
        <description>adverse yaw, aero/coefficient/Cnda</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/coefficient/Cnda </property> <property> fcs/left-aileron-pos-rad </property>
        </product>
      </function>
      <function name="aero/moment/yaw-dr">
        <description>rudder yaw power, aero/coefficient/Cndr</description>
        <product>
          <property> aero/qbar-psf </property> <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/coefficient/Cndr </property> <property> fcs/rudder-pos-rad </property>
        </product>
      </function>
    </axis>
  </aerodynamics>

</fdm_config>
