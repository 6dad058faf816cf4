<?xml version="1.0"?>
<!--
  [est] Brushless outrunner of the class fitted to the Phoenix 2400 (about 800 rpm/V
  on a 3S pack). Coil resistance and no-load current are typical catalogue values for
  a 28 mm, 150-200 W outrunner. maxvolts is the pack voltage: skysurf's battery system
  (Systems/battery.xml, electrical/battery/volts) must carry the same value; a test
  checks that they agree.
  JSBSim's brushless_dc_motor computes the current from the propeller torque
  (I = Q Kv / Kt + I0) and applies V = maxvolts * throttle; at throttle 0 it brakes
  the propeller to rest, which stands in for the folded blades.
-->
<brushless_dc_motor name="phoenix2400_motor">
  <velocityconstant> 800 </velocityconstant>
  <coilresistance> 0.07 </coilresistance>
  <noloadcurrent> 0.8 </noloadcurrent>
  <maxvolts> 11.1 </maxvolts>
</brushless_dc_motor>
