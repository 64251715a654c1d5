<?xml version="1.0" encoding="utf-8" ?>
<!--
  OSP Interface Specification metadata of the Generator FMU: one mechanical port for a
  connection by variable group in an OSP system structure (VariableGroupConnection)
  with the PlanetaryGear FMU's port of load source 8 (shaft_coupled). Speed in, torque
  out: the gear's generator speed omega_gen (the gear FMU carries the generator rotor's
  inertia rigidly on its sun) drives the generator, and its electromagnetic torque T_em
  is the generator's load on the gear's high-speed shaft.
  Variable names and units are checked against modelDescription.xml by a test.
-->
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
    <UnitDefinitions>
        <Unit name="N.m">
            <BaseUnit kg="1" m="2" s="-2" A="0" K="0" mol="0" cd="0" rad="0" factor="1.0" offset="0.0"/>
        </Unit>
        <Unit name="rad/s">
            <BaseUnit kg="0" m="0" s="-1" A="0" K="0" mol="0" cd="0" rad="1" factor="1.0" offset="0.0"/>
        </Unit>
    </UnitDefinitions>
    <VariableGroups>
        <AngularMechanicalPort name="shaft">
            <Torque name="shaft.torque">
                <Variable ref="T_em" unit="N.m"/>
            </Torque>
            <AngularVelocity name="shaft.angular_velocity">
                <Variable ref="omega_gen" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
    </VariableGroups>
</OspModelDescription>
