<?xml version="1.0" encoding="UTF-8"?>
<!--
  Interface of the Controller companion FMU (model: fmus/controller/src/model.rs;
  tuning: fmus/controller/src/tuning.rs, docs/DRIVETRAIN.md).
  The controller is sampled: it reads omega_gen at the start of each communication step
  and holds the commands computed from it (discrete outputs, no direct feedthrough).
  Some parameters are also checked against each other (speed ordering, limits).
  Value references: parameters from 0, inputs from 100, outputs from 200.
  Outputs are calculated (FMI 2.0 allows no start value on a calculated output); every
  parameter declares min and max. The FMI layer is fmi2-export (src/fmu.rs); the
  build script generates the value references and the GUID from this file.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Controller"
  guid="@GUID@"
  description="Generator-torque and gain-scheduled collective-pitch controller with the structure of the NREL 5 MW baseline controller, re-tuned for the 1.5 MW turbine"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="companion-controller build script"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Controller"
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
    <Unit name="N.m.s2/rad2">
      <BaseUnit kg="1" m="2" rad="-2"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="%">
      <BaseUnit factor="0.01"/>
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
    <ScalarVariable name="filter_corner" valueReference="0" description="Corner frequency of the generator-speed low-pass filter (baseline: 0.25 Hz)" causality="parameter" variability="fixed">
      <Real unit="Hz" start="0.25" min="0.001" max="100.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="rated_speed" valueReference="1" description="Rated generator speed (WindPACT 1.5 MW: 1800 rpm)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="188.49555921538757" min="1.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rated_power" valueReference="2" description="Rated mechanical power at the generator shaft (1.5 MW / 0.95)" causality="parameter" variability="fixed">
      <Real unit="W" start="1578947.3684210528" min="1.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="k_opt" valueReference="3" description="Region-2 torque constant, 0.5 rho pi R^5 Cp_max / (lambda_opt^3 N^3)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2/rad2" start="0.17507300928956002" min="0.0" max="1000000.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="cut_in_speed" valueReference="4" description="Generator speed at the end of region 1 (below rated_speed)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="75.39822368615503" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="region2_speed" valueReference="5" description="Generator speed at the start of region 2 (above cut_in_speed, below rated_speed)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="94.24777960769379" min="0.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="slip_percent" valueReference="6" description="Rated slip of the region-2 1/2 line (baseline: 10 %)" causality="parameter" variability="fixed">
      <Real unit="%" start="10.0" min="0.1" max="50.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="constant_torque_region3" valueReference="7" description="Region 3: 0 = constant power P/omega, 1 = constant rated torque" causality="parameter" variability="fixed">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="max_torque" valueReference="8" description="Maximum generator torque (baseline: 10 % above rated; not below rated torque)" causality="parameter" variability="fixed">
      <Real unit="N.m" start="9214.233547425521" min="0.0" max="100000000.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="max_torque_rate" valueReference="9" description="Maximum generator torque rate (baseline 15 kN.m/s scaled by rated torque)" causality="parameter" variability="fixed">
      <Real unit="N.m/s" start="2915.717996848143" min="0.001" max="1000000000.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="kp" valueReference="10" description="Pitch PI proportional gain at zero pitch (pitch per generator-speed error)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.012514540715956453" min="0.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="ki" valueReference="11" description="Pitch PI integral gain at zero pitch (pitch per integrated generator-speed error)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.005363374592552765" min="0.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="theta_k" valueReference="12" description="Pitch angle at which the pitch sensitivity doubles (gain correction 1/(1 + theta/theta_k)); negative for this rotor" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.218089130720544" min="-100.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="pitch_schedule_max" valueReference="13" description="Pitch angle above which the gain correction is held (upper end of the tuning's fit)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.22837677256128752" min="0.0" max="1.6"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="pitch_min" valueReference="14" description="Minimum pitch angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="pitch_max" valueReference="15" description="Maximum pitch angle (90 deg; not below pitch_min)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966" min="-0.2" max="1.6"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="pitch_rate_max" valueReference="16" description="Maximum pitch rate (baseline: 8 deg/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.13962634015954636" min="0.0001" max="1.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="pitch_start" valueReference="17" description="Initial pitch command (held by the initialised integrator; within the pitch limits)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0" min="-0.2" max="1.6"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="speed_start" valueReference="18" description="Initial filtered generator speed (up to twice rated_speed)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="188.49555921538757" min="0.0" max="2000.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="omega_gen" valueReference="100" description="Measured generator speed (sampled at the start of each communication step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="188.49555921538757"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="T_cmd" valueReference="200" description="Generator torque command, high-speed side" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="pitch_cmd" valueReference="201" description="Collective pitch command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="omega_filt" valueReference="202" description="Filtered generator speed" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="region" valueReference="203" description="Region of the torque law: 1, 1.5, 2, 2.5 or 3" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
