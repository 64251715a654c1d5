<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ShaftLoad"
  guid="{7d1b8a52-3f0e-4c55-9a8e-0b6a3d2f1c47}"
  description="Test FMU: a shaft torque T = T0 + k omega (constant driver or linear load)"
  generationTool="PlanetaryGear tests" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ShaftLoad" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="T0" valueReference="0" description="Torque at zero speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" description="Torque per unit speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="2" description="Shaft speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque" valueReference="3" description="Shaft torque T0 + k omega" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="4" dependencies="3"/></Outputs>
    <InitialUnknowns><Unknown index="4" dependencies="1 2 3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
