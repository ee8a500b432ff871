<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CascadeController" guid="{bd5afa05-93fd-4fd3-4771-07785aa85b51}" description="Kinematic task-space cascade controller of the SIMPRO platform (Izaguirre, Hernandez, Urquijo): decoupled joint controllers (7)/(8) every T_inner inside a task-space integral loop (16) every T_outer, with the nominal inverse kinematics" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="CascadeController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="roll_ref" valueReference="0" description="Roll reference" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_ref" valueReference="1" description="Pitch reference" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="heave_ref" valueReference="2" description="Heave reference, from home" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="3" description="Measured stroke of actuator 1" causality="input" variability="continuous">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="4" description="Measured stroke of actuator 2" causality="input" variability="continuous">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="5" description="Measured stroke of actuator 3" causality="input" variability="continuous">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="roll" valueReference="6" description="Measured roll (IMU)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="7" description="Measured pitch (IMU)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="8" description="Measured heave (encoder), from home" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="9" description="Valve command of actuator 1, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="10" description="Valve command of actuator 2, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="11" description="Valve command of actuator 3, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="12" description="Stroke set-point of actuator 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="13" description="Stroke set-point of actuator 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="14" description="Stroke set-point of actuator 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_c" valueReference="15" description="Task-space command x_c: roll (the reference in joint mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_c" valueReference="16" description="Task-space command x_c: pitch" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_c" valueReference="17" description="Task-space command x_c: heave" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="18" description="Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, and every leg following one reference model with the actuator's inverse fed forward, so one axis's reference moves no other axis)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[1]" valueReference="19" description="Task integral gain of roll, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[2]" valueReference="20" description="Task integral gain of pitch, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[3]" valueReference="21" description="Task integral gain of heave, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="T_inner" valueReference="22" description="Sample period of the joint controllers" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="T_outer" valueReference="23" description="Sample period of the task loop; a whole multiple of T_inner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="24" description="Valve command limit |u| &lt;= u_max; the joint integrators stop winding up there" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[1]" valueReference="25" description="Gain of joint controller 1, eq. (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="265"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[2]" valueReference="26" description="Gain of joint controller 2, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[3]" valueReference="27" description="Gain of joint controller 3, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[1]" valueReference="28" description="Numerator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[2]" valueReference="29" description="Numerator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[3]" valueReference="30" description="Numerator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[1]" valueReference="31" description="Numerator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[2]" valueReference="32" description="Numerator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[3]" valueReference="33" description="Numerator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[1]" valueReference="34" description="Real zero of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[2]" valueReference="35" description="Real zero of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[3]" valueReference="36" description="Real zero of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[1]" valueReference="37" description="Denominator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[2]" valueReference="38" description="Denominator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[3]" valueReference="39" description="Denominator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[1]" valueReference="40" description="Denominator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[2]" valueReference="41" description="Denominator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[3]" valueReference="42" description="Denominator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="design" valueReference="43" description="Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin &gt;= 45 deg and gain margin &gt;= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[1]" valueReference="44" description="Gain of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[2]" valueReference="45" description="Gain of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[3]" valueReference="46" description="Gain of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[1]" valueReference="47" description="Numerator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="8.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[2]" valueReference="48" description="Numerator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[3]" valueReference="49" description="Numerator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[1]" valueReference="50" description="Numerator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="121"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[2]" valueReference="51" description="Numerator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[3]" valueReference="52" description="Numerator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[1]" valueReference="53" description="Real zero of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[2]" valueReference="54" description="Real zero of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[3]" valueReference="55" description="Real zero of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[1]" valueReference="56" description="Denominator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="220"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[2]" valueReference="57" description="Denominator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[3]" valueReference="58" description="Denominator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[1]" valueReference="59" description="Denominator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="12100"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[2]" valueReference="60" description="Denominator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[3]" valueReference="61" description="Denominator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[1]" valueReference="62" description="Set-point speed fed forward to valve 1 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="1.0284552845528456"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[2]" valueReference="63" description="Set-point speed fed forward to valve 2 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[3]" valueReference="64" description="Set-point speed fed forward to valve 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[1]" valueReference="65" description="Set-point acceleration fed forward to valve 1 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.03142276422764228"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[2]" valueReference="66" description="Set-point acceleration fed forward to valve 2 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[3]" valueReference="67" description="Set-point acceleration fed forward to valve 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[1]" valueReference="68" description="Set-point jerk fed forward to valve 1 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.0040650406504065045"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[2]" valueReference="69" description="Set-point jerk fed forward to valve 2 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[3]" valueReference="70" description="Set-point jerk fed forward to valve 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="payload" valueReference="71" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="reference_bandwidth" valueReference="72" description="Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="1" max="10000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[1]" valueReference="73" description="Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[2]" valueReference="74" description="Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[3]" valueReference="75" description="Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="1000000" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[1]" valueReference="76" description="Largest roll acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[2]" valueReference="77" description="Largest pitch acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[3]" valueReference="78" description="Largest heave acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="1000000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[1]" valueReference="79" description="Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[2]" valueReference="80" description="Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[3]" valueReference="81" description="Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s3" min="0" max="1000000" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_speed_limit" valueReference="82" description="Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_acceleration_limit" valueReference="83" description="Largest acceleration of the robust design's shaped set-point in joint and cascade mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="base_radius" valueReference="84" description="Nominal radius of the circle of base joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="platform_radius" valueReference="85" description="Nominal radius of the circle of platform joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[1]" valueReference="86" description="Azimuth of leg 1 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[2]" valueReference="87" description="Azimuth of leg 2 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[3]" valueReference="88" description="Azimuth of leg 3 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="l_min" valueReference="89" description="Nominal pin-to-pin length at zero stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="stroke" valueReference="90" description="Piston stroke; set-points are clamped to [0, stroke]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="home_stroke" valueReference="91" description="Stroke of every leg at the home pose (heave = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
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
      <Unknown index="18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
