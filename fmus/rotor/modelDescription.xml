<?xml version="1.0" encoding="UTF-8"?>
<!--
  Interface of the Rotor companion FMU (model: fmus/rotor/model/src/model.rs).
  Causality: main-shaft torque in, rotor speed out (the gear model, whose shaft-coupled
  load source holds the main shaft's stiffness and damping, takes omega_r and gives
  its carrier torque T_c).
  Value references: parameters from 0, inputs from 100, outputs from 200. References of
  removed variables (main shaft: 3, 4, 8, 102, 200, 207, 209) are not reused.
  Outputs are calculated (FMI 2.0 allows no start value on a calculated output); every
  parameter declares min and max. The FMI layer is fmi2-export (src/fmu.rs); the
  build script generates the value references and the GUID from this file.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Rotor"
  guid="@GUID@"
  description="Wind-turbine rotor (Cp(lambda, beta) surface) and WindPACT 1.5 MW rotor inertia, loaded by the main-shaft torque"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="companion-rotor build script"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Rotor"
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
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
    <ScalarVariable name="rho" valueReference="0" description="Air density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="1.225" min="0.5" max="1.5"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="R" valueReference="1" description="Rotor radius (WindPACT 1.5 MW: TipRad = 35 m)" causality="parameter" variability="fixed">
      <Real unit="m" start="35.0" min="1.0" max="150.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="J_rotor" valueReference="2" description="Rotor inertia about the shaft, blades and hub (WindPACT 1.5 MW FAST model, ElastoDyn summary)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="2962443.75" min="1.0" max="1000000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="aero_on" valueReference="5" description="Aerodynamic torque: 1 = on, 0 = off (mechanical checks)" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="substeps" valueReference="6" description="Fixed-step RK4 steps per communication step" causality="parameter" variability="fixed">
      <Integer start="10" min="1" max="10000"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="omega_start" valueReference="7" description="Initial rotor speed" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="2.1428" min="0.0" max="10.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="v_wind" valueReference="100" description="Hub-height wind speed" causality="input" variability="continuous">
      <Real unit="m/s" start="12.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="pitch" valueReference="101" description="Collective blade pitch angle (positive towards feather; the Cp surface is defined for pitch ≥ 0 and evaluates a negative pitch as 0)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="T_shaft" valueReference="103" description="Main-shaft torque on the rotor, positive when it brakes the rotor (the gear model's carrier torque T_c)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="omega_r" valueReference="201" description="Rotor speed (to the gear model)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="T_aero" valueReference="202" description="Aerodynamic torque 0.5 rho pi R^2 v^3 Cp / omega_r" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="P_aero" valueReference="203" description="Aerodynamic power T_aero omega_r" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tsr" valueReference="204" description="Tip-speed ratio omega_r R / v" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="Cp" valueReference="205" description="Power coefficient Cp(tsr, pitch) (Slootweg et al. 2003 surface)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="E_kin" valueReference="206" description="Kinetic energy of the rotor 0.5 J_rotor omega_r^2" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="E_aero" valueReference="208" description="Cumulative aerodynamic energy (integral of T_aero omega_r)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="E_shaft" valueReference="210" description="Cumulative energy delivered into the main shaft (integral of T_shaft omega_r)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="7 8"/>
      <Unknown index="12" dependencies="7 8"/>
      <Unknown index="13" dependencies="7"/>
      <Unknown index="14" dependencies="7 8"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
