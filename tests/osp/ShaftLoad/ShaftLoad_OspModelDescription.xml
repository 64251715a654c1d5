<?xml version="1.0" encoding="utf-8" ?>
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
                <Variable ref="torque" unit="N.m"/>
            </Torque>
            <AngularVelocity name="shaft.angular_velocity">
                <Variable ref="omega" unit="rad/s"/>
            </AngularVelocity>
        </AngularMechanicalPort>
    </VariableGroups>
</OspModelDescription>
