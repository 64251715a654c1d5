<?xml version="1.0" encoding="UTF-8"?>
<!--
  Interface of the Generator companion FMU (model: fmus/generator/src/model.rs).
  Causality: generator speed in, electromagnetic torque out (the gear model, whose
  shaft-coupled load source holds the generator rotor's inertia J_gen rigidly on its
  sun, takes T_em as the generator's load on the high-speed shaft and gives omega_gen).
  Value references: parameters from 0, inputs from 100, outputs from 200. References of
  removed variables (high-speed shaft: 0, 2, 3, 100, 200, 201, 207, 208, 209, 210;
  generator inertia: 1 J_gen, 7 omega_start, 102 T_hss, 202 omega_gen as an output,
  206 E_kin, 213 E_hss) are not reused.
  T_em and the energies are states; P_elec and P_loss depend on the speed input at once
  (direct feedthrough). Outputs are calculated (FMI 2.0 allows no start value on a
  calculated output); every parameter declares min and max. The FMI layer is
  fmi2-export (src/fmu.rs); the build script generates the value references and the
  GUID from this file.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Generator"
  guid="@GUID@"
  description="Generator and converter, electrical side (first-order torque lag, WindPACT 1.5 MW efficiency) driven by the generator speed: electromagnetic torque out"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="companion-generator build script"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Generator"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Calls and values that were refused (fmi2Error)"/>
    <Category name="logStatusWarning" description="Questionable but accepted calls and values (fmi2Warning)"/>
    <Category name="logStatusDiscard" description="Steps that ended early (fmi2Discard)"/>
    <Category name="logStatusFatal" description="Failures that leave the instance unusable (fmi2Fatal)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Every communication step"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.001"/>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tau_conv" valueReference="4" description="Time constant of the converter torque lag" causality="parameter" variability="fixed">
      <Real unit="s" start="0.02" min="1e-05" max="10.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="efficiency" valueReference="5" description="Generator efficiency (WindPACT 1.5 MW: GenEff = 95 %)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.95" min="0.5" max="1.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="T_start" valueReference="8" description="Initial electromagnetic torque (the command is the input T_cmd)" causality="parameter" variability="fixed">
      <Real unit="N.m" start="0.0" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega_gen" valueReference="103" description="Generator speed (from the gear model, which holds the generator inertia)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="T_cmd" valueReference="101" description="Generator torque command (from the controller), high-speed side" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="T_em" valueReference="203" description="Electromagnetic generator torque (lagged command): the load on the high-speed shaft, to the gear model" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="P_elec" valueReference="204" description="Electrical power eta T_em omega_gen (T_em omega_gen / eta when motoring)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="P_loss" valueReference="205" description="Generator losses T_em omega_gen - P_elec" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="E_conv" valueReference="214" description="Cumulative mechanical energy converted (integral of T_em omega_gen)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="E_elec" valueReference="211" description="Cumulative electrical energy" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="E_loss" valueReference="212" description="Cumulative generator losses E_conv - E_elec" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="4"/>
      <Unknown index="8" dependencies="4"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
