<?xml version="1.0" encoding="UTF-8"?>
<!--
  Interface of the Wind companion FMU (model: fmus/wind/src/model.rs).
  The wind is a pure function of the parameters, the seed and the time: independent of
  the communication step and of the call pattern. No inputs.
  Value references: parameters from 0, inputs from 100, outputs from 200.
  Outputs are calculated (FMI 2.0 allows no start value on a calculated output); every
  parameter declares min and max. The FMI layer is fmi2-export (src/fmu.rs); the
  build script generates the value references and the GUID from this file.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Wind"
  guid="@GUID@"
  description="Hub-height longitudinal wind: Weibull 10-minute means with IEC 61400-1 Kaimal turbulence (normal turbulence model), a pure function of seed and time"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="companion-wind build script"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Wind"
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
    <ScalarVariable name="mode" valueReference="0" description="0 = steady (v_mean, no turbulence), 1 = turbulence about v_mean, 2 = turbulence about Weibull 10-minute means" causality="parameter" variability="fixed">
      <Integer start="2" min="0" max="2"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="v_mean" valueReference="1" description="Mean wind speed of modes 0 and 1" causality="parameter" variability="fixed">
      <Real unit="m/s" start="12.0" min="0.0" max="60.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="weibull_k" valueReference="2" description="Weibull shape parameter of the 10-minute means" causality="parameter" variability="fixed">
      <Real unit="1" start="4.5065" min="0.5" max="20.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="weibull_c" valueReference="3" description="Weibull scale parameter of the 10-minute means" causality="parameter" variability="fixed">
      <Real unit="m/s" start="13.1485" min="0.1" max="60.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="I_ref" valueReference="4" description="IEC 61400-1 reference turbulence intensity (class A 0.16, B 0.14, C 0.12)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.14" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Lambda1" valueReference="5" description="Longitudinal turbulence scale parameter (hub height &gt;= 60 m: 42 m); Kaimal L = 8.1 Lambda1" causality="parameter" variability="fixed">
      <Real unit="m" start="42.0" min="1.0" max="1000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="seed" valueReference="6" description="Seed of the ChaCha20 random streams (one stream per segment)" causality="parameter" variability="fixed">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="segment_length" valueReference="7" description="Length of one mean-wind segment (10 minutes)" causality="parameter" variability="fixed">
      <Real unit="s" start="600.0" min="10.0" max="7200.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="grid_step" valueReference="8" description="Time step of the turbulence synthesis grid (segment_length / grid_step an even integer)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.1" min="0.001" max="1.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="blend_time" valueReference="9" description="Cross-fade time from the previous segment at each segment start (at most segment_length / 2)" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0" min="0.0" max="3600.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="v" valueReference="200" description="Hub-height longitudinal wind speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="v_segment_mean" valueReference="201" description="10-minute mean of the current segment" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="sigma" valueReference="202" description="NTM standard deviation I_ref (0.75 v_segment_mean + 5.6) of the current segment (0 in steady mode)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="segment" valueReference="203" description="Index of the current segment, floor(t / segment_length) (a whole number; a Real, as every output of the FMI layer)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
