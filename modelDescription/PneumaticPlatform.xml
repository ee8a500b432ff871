<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PneumaticPlatform" guid="{7200f4f6-24d8-de12-6fcd-c28184950872}" description="SIMPRO 3-DOF pneumatic motion platform (RPSU-2SPS: roll, pitch, heave): three electro-pneumatic actuators (4)/(5) with valve saturation, speed limit and end stops, the as-built mechanism, and its stroke, IMU and encoder sensors" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PneumaticPlatform" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logCalls" description="One line per FMI function call, with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="u[1]" valueReference="0" description="Valve command of actuator 1, relative to the valve's neutral point" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="1" description="Valve command of actuator 2, relative to the valve's neutral point" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="2" description="Valve command of actuator 3, relative to the valve's neutral point" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="3" description="Stroke of actuator 1 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="4" description="Stroke of actuator 2 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="5" description="Stroke of actuator 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll" valueReference="6" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="7" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="8" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_true" valueReference="9" description="True roll of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_true" valueReference="10" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_true" valueReference="11" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="base_radius" valueReference="12" description="Radius of the circle of base joints a_i" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="platform_radius" valueReference="13" description="Radius of the circle of platform joints b_i" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[1]" valueReference="14" description="Azimuth of leg 1 about z (180 deg: front, on the longitudinal axis)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[2]" valueReference="15" description="Azimuth of leg 2 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[3]" valueReference="16" description="Azimuth of leg 3 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="l_min" valueReference="17" description="Pin-to-pin length of a leg at zero stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="stroke" valueReference="18" description="Piston stroke; the end stops are at 0 and stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="home_stroke" valueReference="19" description="Stroke of every leg at the home pose, which defines heave = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="20" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[1]" valueReference="21" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[2]" valueReference="22" description="As-built leg-length offset of leg 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[3]" valueReference="23" description="As-built leg-length offset of leg 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[1]" valueReference="24" description="As-built displacement of platform joint b_1 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[2]" valueReference="25" description="As-built displacement of platform joint b_2 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[3]" valueReference="26" description="As-built displacement of platform joint b_3 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[1]" valueReference="27" description="As-built displacement of platform joint b_1 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[2]" valueReference="28" description="As-built displacement of platform joint b_2 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[3]" valueReference="29" description="As-built displacement of platform joint b_3 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[1]" valueReference="30" description="Stroke of actuator 1 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[2]" valueReference="31" description="Stroke of actuator 2 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[3]" valueReference="32" description="Stroke of actuator 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="b0[1]" valueReference="33" description="Gain b0 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="246"/>
    </ScalarVariable>
    <ScalarVariable name="b0[2]" valueReference="34" description="Gain b0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="b0[3]" valueReference="35" description="Gain b0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="c1[1]" valueReference="36" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.73"/>
    </ScalarVariable>
    <ScalarVariable name="c1[2]" valueReference="37" description="Damping coefficient c1 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c1[3]" valueReference="38" description="Damping coefficient c1 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c0[1]" valueReference="39" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="c0[2]" valueReference="40" description="Stiffness coefficient c0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="c0[3]" valueReference="41" description="Stiffness coefficient c0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="42" description="Valve command saturation |u| &lt;= u_max (MPYE-5: 0-10 V around 5 V)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="v_max" valueReference="43" description="Piston speed limit |dy/dt| &lt;= v_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="payload" valueReference="44" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_roll" valueReference="45" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_pitch" valueReference="46" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_heave" valueReference="47" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_roll" valueReference="48" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_pitch" valueReference="49" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_heave" valueReference="50" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_q" valueReference="51" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_period" valueReference="52" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="53" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
