<?xml version="1.0" encoding="UTF-8"?>
<!--
  Draft interface of the Generator companion FMU (model: fmus/generator/src/model.rs).
  Causality: sun speed in, sun torque out (the gear model, load source coupled, takes
  T_gen and gives omega_s).
  Value references: parameters from 0, inputs from 100, outputs from 200.
  Outputs are calculated (FMI 2.0 allows no start value on a calculated output); every
  parameter declares min and max. Draft: the FMI layer of this FMU is not written yet.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Generator"
  guid="{9b3d1e07-52c4-4a8f-b1d6-7e0a2c4f8b12}"
  description="Generator and converter (first-order torque lag, efficiency, WindPACT 1.5 MW generator inertia) with a compliant high-speed shaft to the gear stage's sun"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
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
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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

  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.001"/>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="N2" valueReference="0" description="Ratio of the gearbox stages after the planetary stage (WindPACT GBRatio 87.965 / planetary ratio 5.714), rigid" causality="parameter" variability="fixed">
      <Real unit="1" start="15.39464473223661" min="0.1" max="1000.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="J_gen" valueReference="1" description="Generator rotor inertia on the high-speed shaft (WindPACT 1.5 MW: GenIner)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="53.036" min="0.001" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="k_hss" valueReference="2" description="High-speed-shaft torsional stiffness (steel shaft, d = 0.12 m, L = 1.5 m)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="1086000.0" min="1.0" max="1000000000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="c_hss" valueReference="3" description="High-speed-shaft torsional damping (about 2 % of critical)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="300.0" min="0.0" max="1000000000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tau_conv" valueReference="4" description="Time constant of the converter torque lag" causality="parameter" variability="fixed">
      <Real unit="s" start="0.02" min="1e-05" max="10.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="efficiency" valueReference="5" description="Generator efficiency (WindPACT 1.5 MW: GenEff = 95 %)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.95" min="0.5" max="1.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="substeps" valueReference="6" description="Fixed-step RK4 steps per communication step" causality="parameter" variability="fixed">
      <Integer start="10" min="1" max="10000"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="omega_start" valueReference="7" description="Initial generator speed" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="188.49555921538757" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="T_start" valueReference="8" description="Initial electromagnetic torque (and the shaft torque carried by the initial twist)" causality="parameter" variability="fixed">
      <Real unit="N.m" start="0.0" min="-1000000.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="omega_s" valueReference="100" description="Sun speed (from the gear model)" causality="input" variability="continuous">
      <Real unit="rad/s" start="12.244229242957138"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="T_cmd" valueReference="101" description="Generator torque command (from the controller), high-speed side" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="T_gen" valueReference="200" description="Torque on the sun, N2 T_hss, positive against the sun's rotation (the gear model's input T_gen)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="T_hss" valueReference="201" description="High-speed-shaft torque k twist + c (N2 omega_s - omega_gen)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="omega_gen" valueReference="202" description="Generator speed (to the controller)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="T_em" valueReference="203" description="Electromagnetic generator torque (lagged command)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="P_elec" valueReference="204" description="Electrical power eta T_em omega_gen (T_em omega_gen / eta when motoring)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="P_loss" valueReference="205" description="Generator losses T_em omega_gen - P_elec" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="E_kin" valueReference="206" description="Kinetic energy of the generator rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="E_spring" valueReference="207" description="Spring energy of the high-speed shaft" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="E_in" valueReference="208" description="Cumulative energy taken from the sun (integral of T_gen omega_s)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="E_damp" valueReference="209" description="Cumulative energy dissipated in the shaft damping" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="E_conv" valueReference="210" description="Cumulative energy converted by the generator (integral of T_em omega_gen)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="E_elec" valueReference="211" description="Cumulative electrical energy" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="E_loss" valueReference="212" description="Cumulative generator losses" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies="10"/>
      <Unknown index="13" dependencies="10"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
