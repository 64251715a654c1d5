<?xml version="1.0" encoding="utf-8" ?>
<!--
  OSP Interface Specification metadata of the PlanetaryGear FMU: its four mechanical
  ports, for connections by variable group in an OSP system structure
  (VariableGroupConnection). Packaging the FMU (the `fmu` subcommand) writes it beside it as
  PlanetaryGear_OspModelDescription.xml, where libcosim looks for it.

  Sign convention: each port's torque is the torque its partner applies, as the FMU
  takes it: on the carrier positive in the direction of rotation (driving), on the sun
  positive against the rotation (the generator's load). The ports carrier and sun are
  meant for load source 7 (coupled), in which both torques are inputs and both speeds
  outputs. The ports rotor_shaft and generator_shaft are meant for load source 8
  (shaft_coupled): the rotor's speed is an input and the main shaft's torque T_c an
  output (it drives the carrier and brakes the rotor); the generator rotor is part of
  this FMU (on the sun), so the generator's electromagnetic torque T_em is an input
  and the generator speed an output.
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
        <AngularMechanicalPort name="carrier">
            <Torque name="carrier.torque">
                <Variable ref="T_in" unit="N.m"/>
            </Torque>
            <AngularVelocity name="carrier.angular_velocity">
                <Variable ref="omega_c" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
        <AngularMechanicalPort name="sun">
            <Torque name="sun.torque">
                <Variable ref="T_gen" unit="N.m"/>
            </Torque>
            <AngularVelocity name="sun.angular_velocity">
                <Variable ref="omega_s" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
        <AngularMechanicalPort name="rotor_shaft">
            <Torque name="rotor_shaft.torque">
                <Variable ref="T_c" unit="N.m"/>
            </Torque>
            <AngularVelocity name="rotor_shaft.angular_velocity">
                <Variable ref="omega_rotor" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
        <AngularMechanicalPort name="generator_shaft">
            <Torque name="generator_shaft.torque">
                <Variable ref="T_em" unit="N.m"/>
            </Torque>
            <AngularVelocity name="generator_shaft.angular_velocity">
                <Variable ref="omega_gen" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
    </VariableGroups>
</OspModelDescription>
