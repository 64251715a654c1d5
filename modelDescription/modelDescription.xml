<?xml version="1.0" encoding="UTF-8"?>
<!--
  Single declaration of the PlanetaryGear FMU interface. build.rs checks it, replaces the
  guid placeholder by a hash of this file's content and generates the Rust constants and
  the variable table from it; the FMI layer maps value references through that table.

  Value references are assigned here, unique across all types: parameters 0-38,
  inputs 100-103, outputs 200-219, calculated parameters 300-309; the load-sharing
  block (indices 74-78): parameters 39-41, outputs 220-221; max_steps_per_call
  (index 79): parameter 42; the drivetrain of load source shaft_coupled (indices
  80-86): parameters 43-46, inputs 104-105, output 222.

  Ranges: every parameter declares min and max; the build generates the FMU's range
  checks from them (src/model/ranges.rs), so a range is written only here.

  Coded parameters: load_source and solver are Integer parameters (some hosts, OSP
  libcosim among them, ignore Enumeration variables); the names of their values are
  declared once, in the vendor annotation planetary-gear.codes (at the top level: some
  importers refuse annotations inside a ScalarVariable), and repeated as
  "value = name" in the description, which the build checks.

  Variability: every parameter is "fixed". The core builds its geometry, mesh
  excitation, wind field, turbine curve and integrator once, when initialisation ends,
  and has no way to apply a changed parameter to a running simulation; declaring any
  parameter "tunable" would promise what the model cannot do. Change parameters
  between runs (after fmi2Reset) instead.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PlanetaryGear"
  guid="@GUID@"
  description="Nonlinear torsional dynamics of a 1.5 MW wind-turbine planetary gear stage (three planets, time-varying mesh stiffness, backlash, mesh errors) under random Weibull wind or external loads"
  author="PlanetaryGear developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="planetary-gear build script"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="PlanetaryGear"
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
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1e6"/>
    </Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Length"><Real quantity="Length" unit="m"/></SimpleType>
    <SimpleType name="Displacement"><Real quantity="Length" unit="m" displayUnit="um"/></SimpleType>
    <SimpleType name="Angle"><Real quantity="Angle" unit="rad" displayUnit="deg"/></SimpleType>
    <SimpleType name="AngularVelocity"><Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/></SimpleType>
    <SimpleType name="Velocity"><Real quantity="Velocity" unit="m/s"/></SimpleType>
    <SimpleType name="Force"><Real quantity="Force" unit="N"/></SimpleType>
    <SimpleType name="Torque"><Real quantity="Torque" unit="N.m"/></SimpleType>
    <SimpleType name="Inertia"><Real quantity="MomentOfInertia" unit="kg.m2"/></SimpleType>
    <SimpleType name="Mass"><Real quantity="Mass" unit="kg"/></SimpleType>
    <SimpleType name="Stiffness"><Real quantity="TranslationalSpringConstant" unit="N/m"/></SimpleType>
    <SimpleType name="Damping"><Real quantity="TranslationalDampingConstant" unit="N.s/m"/></SimpleType>
    <SimpleType name="Time"><Real quantity="Time" unit="s"/></SimpleType>
    <SimpleType name="Frequency"><Real quantity="Frequency" unit="Hz"/></SimpleType>
    <SimpleType name="Power"><Real quantity="Power" unit="W"/></SimpleType>
    <SimpleType name="Density"><Real quantity="Density" unit="kg/m3"/></SimpleType>
    <SimpleType name="TorsionalStiffness"><Real quantity="RotationalSpringConstant" unit="N.m/rad"/></SimpleType>
    <SimpleType name="TorsionalDamping"><Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/></SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Calls and values that were refused (fmi2Error)"/>
    <Category name="logStatusWarning" description="Questionable but accepted calls and values (fmi2Warning)"/>
    <Category name="logStatusDiscard" description="Steps that ended early (fmi2Discard)"/>
    <Category name="logStatusFatal" description="Failures that leave the instance unusable (fmi2Fatal)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Solver statistics of every communication step (steps, rejected steps, right-hand-side evaluations)"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.01" tolerance="1e-6"/>

  <VendorAnnotations>
    <!-- The names of the values of the coded Integer parameters (see the header). -->
    <Tool name="planetary-gear.codes">
      <Codes>
        <Parameter name="load_source">
          <Code value="1" name="weibull_wind" description="Carrier torque and speed from the turbine curve of the Weibull wind v(seed, t); sun load T_c / ratio"/>
          <Code value="2" name="wind_input" description="Carrier torque and speed from the turbine curve of the input v_wind; sun load T_c / ratio"/>
          <Code value="3" name="torque_input" description="Carrier torque T_in; nominal speed from the turbine curve; sun load T_c / ratio"/>
          <Code value="4" name="speed_input" description="Carrier speed omega_in; torque from the turbine curve; sun load T_c / ratio"/>
          <Code value="5" name="torque_speed_input" description="Carrier torque T_in at carrier speed omega_in; sun load T_c / ratio"/>
          <Code value="6" name="cyclic" description="Carrier torque T_mean (1 + cyclic_amplitude sin(2 pi cyclic_frequency t)) at speed omega_const; sun load T_c / ratio"/>
          <Code value="7" name="coupled" description="Carrier torque T_in and sun load T_gen as inputs; rigid-body motion integrated from the initial carrier speed omega_in"/>
          <Code value="8" name="shaft_coupled" description="Rotor speed omega_rotor through the main shaft (k_lss, c_lss) on the carrier; the generator rotor (J_gen) rigidly on the sun through hss_ratio, loaded by its torque T_em; rigid-body motion integrated from the initial carrier speed omega_in, the shaft starting twisted by the initial torque T_in; outputs T_c (main-shaft torque) and omega_gen"/>
        </Parameter>
        <Parameter name="solver">
          <Code value="1" name="adaptive" description="Embedded Dormand-Prince 5(4) with step-size control (rtol, max_step)"/>
          <Code value="2" name="rk4" description="Classical fourth-order Runge-Kutta with the fixed step rk4_step"/>
          <Code value="3" name="rk4_guarded" description="Classical fourth-order Runge-Kutta with the fixed step rk4_step while every mesh is firmly in contact; Dormand-Prince 5(4) (rtol, max_step) over the steps where a mesh may be near its backlash edges"/>
        </Parameter>
      </Codes>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- Parameters (spec section 3) and solver settings -->
    <!-- index 1 -->
    <ScalarVariable name="z_s" valueReference="0" description="Number of sun teeth" causality="parameter" variability="fixed" initial="exact">
      <Integer start="21" min="8" max="1000"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="z_p" valueReference="1" description="Number of planet teeth" causality="parameter" variability="fixed" initial="exact">
      <Integer start="39" min="8" max="1000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="z_r" valueReference="2" description="Number of ring teeth (internal gear, z_r = z_s + 2 z_p)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="99" min="20" max="3000"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="module" valueReference="3" description="Normal module m of all gears" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" start="0.015" min="1e-4" max="0.1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="pressure_angle" valueReference="4" description="Pressure angle alpha (20 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" start="0.3490658503988659" min="0.1745" max="0.6109"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="J_s" valueReference="5" description="Moment of inertia of the sun (with generator-side shaft)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" start="3.64" min="1e-6" max="1e6"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="J_p" valueReference="6" description="Moment of inertia of one planet about its own axis" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" start="18.7" min="1e-6" max="1e6"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="J_c" valueReference="7" description="Moment of inertia of the carrier (with rotor-side shaft), without the planets" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" start="417" min="1e-6" max="1e8"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="m_p" valueReference="8" description="Mass of one planet (adds N m_p a^2 to the carrier inertia)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" start="287" min="0" max="1e6"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="k_sp" valueReference="9" description="Mean sun-planet mesh stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Stiffness" start="1.21e9" min="1e3" max="1e12"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="ki" valueReference="10" description="Stiffness ratio k_rp / k_sp of the ring-planet to the sun-planet mesh" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.5" min="0.01" max="100"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="k_fluct" valueReference="11" description="Relative mesh stiffness fluctuation (k_max - k_min) / k_mean" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="harmonics" valueReference="12" description="Number of harmonics of the truncated Fourier series of the mesh stiffness" causality="parameter" variability="fixed" initial="exact">
      <Integer start="5" min="0" max="64"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="zeta" valueReference="13" description="Mesh damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" min="0" max="2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="b_sp" valueReference="14" description="Half backlash of the sun-planet meshes" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="100e-6" min="0" max="1e-2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="b_rp" valueReference="15" description="Half backlash of the ring-planet meshes" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="100e-6" min="0" max="1e-2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="E_sp" valueReference="16" description="Amplitude of the sinusoidal sun-planet mesh error" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="20e-6" min="0" max="1e-2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="E_rp" valueReference="17" description="Amplitude of the sinusoidal ring-planet mesh error" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="20e-6" min="0" max="1e-2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="gamma_rs" valueReference="18" description="Phase of the ring-planet relative to the sun-planet meshes, in mesh cycles [0, 1]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="weibull_k" valueReference="19" description="Shape parameter k of the Weibull wind distribution" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.5065" min="0.1" max="50"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="weibull_c" valueReference="20" description="Scale parameter c of the Weibull wind distribution" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" start="13.1485" min="0.01" max="100"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="wind_sample_period" valueReference="21" description="Time between independent Weibull wind samples (linear interpolation between them)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" start="1" min="1e-3" max="1e4"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="rho" valueReference="22" description="Air density" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Density" start="1.225" min="0.01" max="10"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="R" valueReference="23" description="Rotor radius" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" start="35" min="0.1" max="500"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="Cp" valueReference="24" description="Power coefficient of the rotor below rated wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.55" min="1e-3" max="0.5925925925925926"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="P_rated" valueReference="25" description="Rated power of the turbine" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Power" start="1.5e6" min="1" max="1e9"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="omega_rated" valueReference="26" description="Rated rotor (carrier) speed" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="2.1428" min="1e-3" max="1000"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="v_cut_in" valueReference="27" description="Cut-in wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" start="3" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="v_cut_out" valueReference="28" description="Cut-out wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" start="25" min="0.1" max="200"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="T_mean" valueReference="29" description="Mean carrier torque of the cyclic load source" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" start="700e3" min="0" max="1e9"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="cyclic_amplitude" valueReference="30" description="Relative torque amplitude a of the cyclic load source" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="cyclic_frequency" valueReference="31" description="Frequency f of the cyclic load source" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" start="1" min="0" max="1e4"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="omega_const" valueReference="32" description="Constant carrier speed of the cyclic load source" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" start="2.1428" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="seed" valueReference="33" description="Seed of the Weibull wind (the wind is a pure function of seed and time)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="load_source" valueReference="34" description="Load that drives the stage: 1 = weibull_wind, 2 = wind_input, 3 = torque_input, 4 = speed_input, 5 = torque_speed_input, 6 = cyclic, 7 = coupled, 8 = shaft_coupled" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="8"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="solver" valueReference="35" description="Integrator advancing the model between communication points: 1 = adaptive, 2 = rk4, 3 = rk4_guarded" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="3"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="rtol" valueReference="36" description="Relative tolerance of the adaptive solver (and of rk4_guarded near the backlash edges)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-6" min="1e-12" max="1e-2"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="max_step" valueReference="37" description="Largest step of the adaptive solver (and of rk4_guarded near the backlash edges)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" start="2.5e-4" min="1e-6" max="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="rk4_step" valueReference="38" description="Fixed step of the RK4 solver (and of rk4_guarded where every mesh is in contact)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" start="1e-4" min="1e-7" max="1e-2"/>
    </ScalarVariable>
    <!-- Inputs -->
    <!-- index 40 -->
    <ScalarVariable name="T_in" valueReference="100" description="Carrier (rotor) torque; used by load sources torque_input, torque_speed_input and coupled, and by shaft_coupled as the initial main-shaft torque" causality="input" variability="continuous">
      <Real declaredType="Torque" start="700000"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="omega_in" valueReference="101" description="Carrier (rotor) speed; used by speed_input and torque_speed_input, and as the initial carrier speed of coupled and shaft_coupled" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="2.1428"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="v_wind" valueReference="102" description="Wind speed; used by load source wind_input" causality="input" variability="continuous">
      <Real declaredType="Velocity" start="12"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="T_gen" valueReference="103" description="Generator (sun) load torque; used by load source coupled" causality="input" variability="continuous">
      <Real declaredType="Torque" start="122500"/>
    </ScalarVariable>
    <!-- Outputs -->
    <!-- index 44 -->
    <ScalarVariable name="x_sp1" valueReference="200" description="Relative displacement (dynamic transmission error) of sun-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="x_sp2" valueReference="201" description="Relative displacement (dynamic transmission error) of sun-planet mesh 2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="x_sp3" valueReference="202" description="Relative displacement (dynamic transmission error) of sun-planet mesh 3" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="x_rp1" valueReference="203" description="Relative displacement (dynamic transmission error) of ring-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="x_rp2" valueReference="204" description="Relative displacement (dynamic transmission error) of ring-planet mesh 2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="x_rp3" valueReference="205" description="Relative displacement (dynamic transmission error) of ring-planet mesh 3" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Displacement"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="F_sp1" valueReference="206" description="Dynamic force of sun-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="F_sp2" valueReference="207" description="Dynamic force of sun-planet mesh 2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="F_sp3" valueReference="208" description="Dynamic force of sun-planet mesh 3" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="F_rp1" valueReference="209" description="Dynamic force of ring-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="F_rp2" valueReference="210" description="Dynamic force of ring-planet mesh 2" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="F_rp3" valueReference="211" description="Dynamic force of ring-planet mesh 3" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="T_c" valueReference="212" description="Carrier (input) torque" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="T_s" valueReference="213" description="Sun (output, generator-side) load torque" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="omega_c" valueReference="214" description="Carrier speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="omega_s" valueReference="215" description="Sun speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="v" valueReference="216" description="Wind speed in use (0 for load sources without wind)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="f_mesh" valueReference="217" description="Mesh frequency z_r omega_c / (2 pi)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Frequency"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="k_sp1" valueReference="218" description="Current stiffness of sun-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Stiffness"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="k_rp1" valueReference="219" description="Current stiffness of ring-planet mesh 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Stiffness"/>
    </ScalarVariable>
    <!-- Calculated parameters -->
    <!-- index 64 -->
    <ScalarVariable name="eps_sp" valueReference="300" description="Contact ratio of the sun-planet meshes" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="eps_rp" valueReference="301" description="Contact ratio of the ring-planet meshes" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="ratio" valueReference="302" description="Transmission ratio carrier to sun, 1 + z_r / z_s" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="T_rated" valueReference="303" description="Rated carrier torque P_rated / omega_rated" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="v_rated" valueReference="304" description="Rated wind speed (2 P_rated / (rho pi R^2 Cp))^(1/3)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="omega_n" valueReference="305" description="Reference natural frequency sqrt(k_sp / m_e) of the dimensionless time" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="F_mesh_rated" valueReference="306" description="Static force per mesh at rated torque, T_rated / (2 N r_bc)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="c_sp" valueReference="307" description="Damping coefficient of the sun-planet meshes" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Damping"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="c_rp" valueReference="308" description="Damping coefficient of the ring-planet meshes" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Damping"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="I_c" valueReference="309" description="Carrier inertia including the planets' translation, J_c + N m_p a^2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Inertia"/>
    </ScalarVariable>
    <!-- Load sharing (spec section 5.1): planet position errors and load-sharing factors -->
    <!-- index 74 -->
    <ScalarVariable name="e_pos1" valueReference="39" description="Tangential position error of planet 1's pin, positive in the direction of carrier rotation; enters both meshes of planet 1 as e_pos1 cos(alpha)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="0" min="-1e-3" max="1e-3"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="e_pos2" valueReference="40" description="Tangential position error of planet 2's pin, positive in the direction of carrier rotation; enters both meshes of planet 2 as e_pos2 cos(alpha)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="0" min="-1e-3" max="1e-3"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="e_pos3" valueReference="41" description="Tangential position error of planet 3's pin, positive in the direction of carrier rotation; enters both meshes of planet 3 as e_pos3 cos(alpha)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Displacement" start="0" min="-1e-3" max="1e-3"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="K_gamma_sp" valueReference="220" description="Instantaneous load-sharing factor of the sun-planet meshes, N max_i F_spi / sum_i F_spi (0 where the sum is not positive)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="K_gamma_rp" valueReference="221" description="Instantaneous load-sharing factor of the ring-planet meshes, N max_i F_rpi / sum_i F_rpi (0 where the sum is not positive)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- A solver parameter, listed last so that the indices above stay as they were -->
    <!-- index 79 -->
    <ScalarVariable name="max_steps_per_call" valueReference="42" description="Budget of integrator steps (accepted and rejected) in one fmi2DoStep; when it is spent the step ends early with fmi2Discard at the time reached (fmi2LastSuccessfulTime)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="200000" min="1" max="100000000"/>
    </ScalarVariable>
    <!-- The drivetrain of load source shaft_coupled, listed last so that the indices above stay as they were -->
    <!-- index 80 -->
    <ScalarVariable name="k_lss" valueReference="43" description="Main-shaft torsional stiffness between rotor and carrier (load source shaft_coupled; WindPACT 1.5 MW DTTorSpr)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorsionalStiffness" start="5.6e9" min="1" max="1e13"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="c_lss" valueReference="44" description="Main-shaft torsional damping between rotor and carrier (load source shaft_coupled; WindPACT 1.5 MW DTTorDmp)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorsionalDamping" start="1e7" min="0" max="1e11"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="J_gen" valueReference="45" description="Inertia of the generator rotor, on the high-speed shaft; rigidly on the sun through hss_ratio (load source shaft_coupled; WindPACT 1.5 MW GenIner)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" start="53.036" min="0" max="1e6"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="hss_ratio" valueReference="46" description="Speed ratio of the generator to the sun through the rigid stages after this one (load source shaft_coupled; WindPACT 1.5 MW GBRatio 87.965 / ratio 120/21)" causality="parameter" variability="fixed" initial="exact">
      <Real start="15.393875" min="1e-3" max="1e3"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="omega_rotor" valueReference="104" description="Rotor speed at the rotor end of the main shaft; used by load source shaft_coupled" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" start="2.1428"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="T_em" valueReference="105" description="Electromagnetic (air-gap) torque of the generator on the high-speed shaft, against its rotation; the sun carries hss_ratio T_em; used by load source shaft_coupled" causality="input" variability="continuous">
      <Real declaredType="Torque" start="7957.710453021088"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="omega_gen" valueReference="222" description="Generator speed hss_ratio omega_s" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- Direct feedthrough at a communication point: the load terms of every source
         (union over load_source). Displacements and stiffnesses depend on the state only. -->
    <Outputs>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies="40 41 42"/>
      <Unknown index="51" dependencies="40 41 42"/>
      <Unknown index="52" dependencies="40 41 42"/>
      <Unknown index="53" dependencies="40 41 42"/>
      <Unknown index="54" dependencies="40 41 42"/>
      <Unknown index="55" dependencies="40 41 42"/>
      <Unknown index="56" dependencies="40 41 42 84"/>
      <Unknown index="57" dependencies="40 41 42 43 85"/>
      <Unknown index="58" dependencies="40 41 42"/>
      <Unknown index="59" dependencies="40 41 42"/>
      <Unknown index="60" dependencies="42"/>
      <Unknown index="61" dependencies="40 41 42"/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="77" dependencies="40 41 42"/>
      <Unknown index="78" dependencies="40 41 42"/>
      <Unknown index="86" dependencies="40 41 42"/>
    </Outputs>
    <!-- Outputs start in the quasi-static equilibrium of the initial load: they depend
         on (nearly) every parameter and input, so their dependencies are left unspecified. -->
    <InitialUnknowns>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64" dependencies="1 2 4 5"/>
      <Unknown index="65" dependencies="2 3 4 5"/>
      <Unknown index="66" dependencies="1 3"/>
      <Unknown index="67" dependencies="26 27"/>
      <Unknown index="68" dependencies="23 24 25 26"/>
      <Unknown index="69" dependencies="1 2 4 5 6 7 10"/>
      <Unknown index="70" dependencies="1 2 4 5 26 27"/>
      <Unknown index="71" dependencies="1 2 4 5 6 7 10 14"/>
      <Unknown index="72" dependencies="2 4 5 7 10 11 14"/>
      <Unknown index="73" dependencies="1 2 4 8 9"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="86"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
