<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MotionSystem" instantiationToken="{1d8eaef1-d784-a991-c85d-93e8065329bc}" description="SIMPRO 3-DOF pneumatic motion platform with its kinematic task-space cascade controller, closed inside one FMU: the joint loops run at T_inner whatever the master's communication step (docs/specification.md §8)" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="MotionSystem" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="V/m">
      <BaseUnit kg="1" m="1" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="V.s2/m">
      <BaseUnit kg="1" m="1" s="-1" A="-1"/>
    </Unit>
    <Unit name="V.s3/m">
      <BaseUnit kg="1" m="1" A="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="127" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="roll_ref" valueReference="0" description="Roll reference" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="pitch_ref" valueReference="1" description="Pitch reference" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="heave_ref" valueReference="2" description="Heave reference, from home" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="u" valueReference="3" description="Valve command of actuator 1, 2, 3, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_ref" valueReference="6" description="Stroke set-point of actuator 1, 2, 3" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll_c" valueReference="9" description="Task-space command x_c: roll (the reference in joint mode)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_c" valueReference="10" description="Task-space command x_c: pitch" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_c" valueReference="11" description="Task-space command x_c: heave" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="mode" valueReference="12" description="Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, and every leg following one reference model with the actuator's inverse fed forward, so one axis's reference moves no other axis)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="2"/>
    <Float64 name="K_I" valueReference="13" description="Task integral gain of roll, pitch, heave, eq. (14)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="3 3 3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="T_inner" valueReference="16" description="Sample period of the joint controllers" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.001"/>
    <Float64 name="T_outer" valueReference="17" description="Sample period of the task loop; a whole multiple of T_inner" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.06"/>
    <Float64 name="u_max" valueReference="18" description="Valve command limit |u| &lt;= u_max; the joint integrators stop winding up there" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" start="5"/>
    <Float64 name="jc_gain" valueReference="19" description="Gain of joint controller 1, eq. (7); 2, eq. (8); 3, eq. (8)" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="0" start="265 32 32">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_num_b1" valueReference="22" description="Numerator s coefficient of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="7.726 7.726 7.726">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_num_b0" valueReference="25" description="Numerator constant of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" start="253 1349 1349">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_zero" valueReference="28" description="Real zero of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="3.03 3.03 3.03">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_den_a1" valueReference="31" description="Denominator s coefficient of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="146.7 146.7 146.7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_den_a0" valueReference="34" description="Denominator constant of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="6267 6267 6267">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="design" valueReference="37" description="Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin &gt;= 45 deg and gain margin &gt;= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="rjc_gain" valueReference="38" description="Gain of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="0" start="850 850 850">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_num_b1" valueReference="41" description="Numerator s coefficient of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="8.8 13 13">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_num_b0" valueReference="44" description="Numerator constant of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" start="121 676 676">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_zero" valueReference="47" description="Real zero of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0.8 0.6 0.6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_den_a1" valueReference="50" description="Denominator s coefficient of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="220 260 260">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_den_a0" valueReference="53" description="Denominator constant of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="12100 67600 67600">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_velocity_gain" valueReference="56" description="Set-point speed fed forward to valve 1, 2, 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" min="0" max="1000" start="1.0284552845528456 0.671812749003984 0.671812749003984">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_acceleration_gain" valueReference="59" description="Set-point acceleration fed forward to valve 1, 2, 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact" unit="V.s2/m" min="0" max="1000" start="0.03142276422764228 0.0036254980079681275 0.0036254980079681275">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_jerk_gain" valueReference="62" description="Set-point jerk fed forward to valve 1, 2, 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact" unit="V.s3/m" min="0" max="1000" start="0.0040650406504065045 0.00049800796812749 0.00049800796812749">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="payload" valueReference="65" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="2" start="1"/>
    <Float64 name="reference_bandwidth" valueReference="66" description="Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="1" max="10000" start="400"/>
    <Float64 name="reference_speed_limit[1]" valueReference="67" description="Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    <Float64 name="reference_speed_limit[2]" valueReference="68" description="Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    <Float64 name="reference_speed_limit[3]" valueReference="69" description="Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="1000000" start="0.4"/>
    <Float64 name="reference_acceleration_limit[1]" valueReference="70" description="Largest roll acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    <Float64 name="reference_acceleration_limit[2]" valueReference="71" description="Largest pitch acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    <Float64 name="reference_acceleration_limit[3]" valueReference="72" description="Largest heave acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" max="1000000" start="5"/>
    <Float64 name="reference_jerk_limit[1]" valueReference="73" description="Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="rad/s3" min="0" max="1000000" start="600"/>
    <Float64 name="reference_jerk_limit[2]" valueReference="74" description="Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="rad/s3" min="0" max="1000000" start="600"/>
    <Float64 name="reference_jerk_limit[3]" valueReference="75" description="Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="m/s3" min="0" max="1000000" start="300"/>
    <Float64 name="set_point_speed_limit" valueReference="76" description="Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="0.6"/>
    <Float64 name="set_point_acceleration_limit" valueReference="77" description="Largest acceleration of the robust design's shaped set-point in joint and cascade mode" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" start="1.5"/>
    <Float64 name="base_radius" valueReference="78" description="Nominal radius of the circle of base joints" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.55"/>
    <Float64 name="platform_radius" valueReference="79" description="Nominal radius of the circle of platform joints" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="azimuth" valueReference="80" description="Azimuth of leg 1, 2, 3 about z" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="3.141592653589793 1.0471975511965976 -1.0471975511965976">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="l_min" valueReference="83" description="Nominal pin-to-pin length at zero stroke" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.65"/>
    <Float64 name="stroke" valueReference="84" description="Piston stroke; set-points are clamped to [0, stroke]" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="home_stroke" valueReference="85" description="Stroke of every leg at the home pose (heave = 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25"/>
    <Float64 name="q" valueReference="86" description="Stroke of actuator 1, 2, 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll" valueReference="89" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch" valueReference="90" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave" valueReference="91" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="roll_true" valueReference="92" description="True roll of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_true" valueReference="93" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_true" valueReference="94" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z0" valueReference="95" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="leg_length_offset" valueReference="96" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset; 2; 3" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.006 0.003 0.004">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_x" valueReference="99" description="As-built displacement of platform joint b_1, 2, 3 along x'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.008 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_y" valueReference="102" description="As-built displacement of platform joint b_1, 2, 3 along y'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="initial_stroke" valueReference="105" description="Stroke of actuator 1, 2, 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25 0.25 0.25">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="b0" valueReference="108" description="Gain b0 of actuator 1, eq. (4); 2, eq. (5); 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="m/(V.s3)" min="0" start="246 2008 2008">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c1" valueReference="111" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="7.73 7.28 7.28">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c0" valueReference="114" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="253 1349 1349">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v_max" valueReference="117" description="Piston speed limit |dy/dt| &lt;= v_max" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="0.6"/>
    <Float64 name="K_M_roll" valueReference="118" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_pitch" valueReference="119" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_heave" valueReference="120" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="sigma_roll" valueReference="121" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_pitch" valueReference="122" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_heave" valueReference="123" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sigma_q" valueReference="124" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sensor_period" valueReference="125" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.001"/>
    <Int32 name="noise_seed" valueReference="126" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
    <Output valueReference="89" dependencies=""/>
    <Output valueReference="90" dependencies=""/>
    <Output valueReference="91" dependencies=""/>
    <Output valueReference="92" dependencies=""/>
    <Output valueReference="93" dependencies=""/>
    <Output valueReference="94" dependencies=""/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
  </ModelStructure>
</fmiModelDescription>
