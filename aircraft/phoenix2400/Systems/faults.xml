<?xml version="1.0"?>
<!--
  Faults: the airframe's failure inputs, which skysurf's FDM fault kinds write (docs/reliability.md)
  and the flight-control system reads. With every input at its default the gates pass their
  inputs through unchanged (a product by 1, a switch's default), so the airframe flies bit for
  bit as without this system.

  Interface
  =========
  Inputs (written by skysurf's fault kinds; 0 = no fault):
    faults/motor/failed            1: the motor is dead (motor_failure) [0/1]
    faults/aileron/stuck           1: the ailerons are held at faults/aileron/stuck-rad [0/1]
    faults/aileron/stuck-rad       the held aileron deflection (+ = roll right) [rad]
    faults/elevator/stuck          1: the elevator is held at faults/elevator/stuck-rad [0/1]
    faults/elevator/stuck-rad      the held elevator deflection [rad]
    faults/rudder/stuck            1: the rudder is held at faults/rudder/stuck-rad [0/1]
    faults/rudder/stuck-rad        the held rudder deflection [rad]
  Outputs:
    faults/motor/gate              0 when the motor has failed, else 1; the flight-control
                                   system's throttle channel multiplies the throttle by it
  Where they act (phoenix2400.xml, flight_control): each surface channel switches its
  actuator's input from the commanded deflection (after the pilot's and the autopilot's
  commands are summed, clipped and scaled) to the held one while stuck, so the servo moves
  to the held deflection at its own rate and stays there whatever the autopilot commands.
  A surface held at its current deflection is held at fcs/<surface>-pos-rad as it was at
  the onset. The battery's capacity fade is battery.xml's own input
  (electrical/battery/capacity-lost-frac).

  This system runs before the flight-control channels in each pass, so an input written
  between two steps acts from the next step on.
-->
<system name="faults">
  <property value="0"> faults/motor/failed </property>
  <property value="0"> faults/aileron/stuck </property>
  <property value="0"> faults/aileron/stuck-rad </property>
  <property value="0"> faults/elevator/stuck </property>
  <property value="0"> faults/elevator/stuck-rad </property>
  <property value="0"> faults/rudder/stuck </property>
  <property value="0"> faults/rudder/stuck-rad </property>

  <channel name="faults">
    <switch name="faults/motor/gate-switch">
      <default value="1"/>
      <test value="0"> faults/motor/failed == 1 </test>
      <output> faults/motor/gate </output>
    </switch>
  </channel>
</system>
