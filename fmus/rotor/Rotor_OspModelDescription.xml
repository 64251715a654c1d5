<?xml version="1.0" encoding="utf-8" ?>
<!--
  OSP Interface Specification metadata of the Rotor FMU: one mechanical port for a
  connection by variable group in an OSP system structure (VariableGroupConnection)
  with the PlanetaryGear FMU's port of load source 8 (shaft_coupled). Torque in,
  angular velocity out: the main-shaft torque T_shaft (the gear's T_c) brakes the
  rotor, the rotor speed omega_r drives the gear's omega_rotor.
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
                <Variable ref="T_shaft" unit="N.m"/>
            </Torque>
            <AngularVelocity name="shaft.angular_velocity">
                <Variable ref="omega_r" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
    </VariableGroups>
</OspModelDescription>
