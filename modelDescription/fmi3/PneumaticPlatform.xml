<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PneumaticPlatform" instantiationToken="{73673b4b-5198-68ca-0b53-c9a68a7b1e3d}" description="SIMPRO 3-DOF pneumatic motion platform (RPSU-2SPS: roll, pitch, heave): three electro-pneumatic actuators (4)/(5) with valve saturation, speed limit and end stops, the as-built mechanism, and its stroke, IMU and encoder sensors" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PneumaticPlatform" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="m/(V.s3)">
      <BaseUnit kg="-1" m="-1" A="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events inside the model worth a line, such as a command clamped to the workspace"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logCalls" description="One line per FMI function call, with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="54" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="0" description="Valve command of actuator 1, 2, 3, relative to the valve's neutral point" causality="input" variability="continuous" unit="V" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="3" description="Stroke of actuator 1, 2, 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll" valueReference="6" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch" valueReference="7" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave" valueReference="8" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="roll_true" valueReference="9" description="True roll of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_true" valueReference="10" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_true" valueReference="11" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="base_radius" valueReference="12" description="Radius of the circle of base joints a_i" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.55"/>
    <Float64 name="platform_radius" valueReference="13" description="Radius of the circle of platform joints b_i" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="azimuth" valueReference="14" description="Azimuth of leg 1 about z (180 deg: front, on the longitudinal axis); 2 about z; 3 about z" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="3.141592653589793 1.0471975511965976 -1.0471975511965976">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="l_min" valueReference="17" description="Pin-to-pin length of a leg at zero stroke" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.65"/>
    <Float64 name="stroke" valueReference="18" description="Piston stroke; the end stops are at 0 and stroke" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="home_stroke" valueReference="19" description="Stroke of every leg at the home pose, which defines heave = 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25"/>
    <Float64 name="z0" valueReference="20" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="leg_length_offset" valueReference="21" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset; 2; 3" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.006 0.003 0.004">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_x" valueReference="24" description="As-built displacement of platform joint b_1, 2, 3 along x'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.008 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_y" valueReference="27" description="As-built displacement of platform joint b_1, 2, 3 along y'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="initial_stroke" valueReference="30" description="Stroke of actuator 1, 2, 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25 0.25 0.25">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="b0" valueReference="33" description="Gain b0 of actuator 1, eq. (4); 2, eq. (5); 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="m/(V.s3)" min="0" start="246 2008 2008">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c1" valueReference="36" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="7.73 7.28 7.28">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c0" valueReference="39" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="253 1349 1349">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u_max" valueReference="42" description="Valve command saturation |u| &lt;= u_max (MPYE-5: 0-10 V around 5 V)" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" start="5"/>
    <Float64 name="v_max" valueReference="43" description="Piston speed limit |dy/dt| &lt;= v_max" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="0.6"/>
    <Float64 name="payload" valueReference="44" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="2" start="1"/>
    <Float64 name="K_M_roll" valueReference="45" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_pitch" valueReference="46" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_heave" valueReference="47" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="sigma_roll" valueReference="48" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_pitch" valueReference="49" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_heave" valueReference="50" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sigma_q" valueReference="51" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sensor_period" valueReference="52" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.001"/>
    <Int32 name="noise_seed" valueReference="53" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="20"/>
  </ModelStructure>
</fmiModelDescription>
