<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MotionSystem" guid="{f6560427-e6ca-e340-2fe6-ea085ad1a055}" description="SIMPRO 3-DOF pneumatic motion platform with its kinematic task-space cascade controller, closed inside one FMU: the joint loops run at T_inner whatever the master's communication step (docs/specification.md §8)" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MotionSystem" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logCalls" description="One line per FMI function call, with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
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
    <ScalarVariable name="u[1]" valueReference="3" description="Valve command of actuator 1, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="4" description="Valve command of actuator 2, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="5" description="Valve command of actuator 3, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="6" description="Stroke set-point of actuator 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="7" description="Stroke set-point of actuator 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="8" description="Stroke set-point of actuator 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_c" valueReference="9" description="Task-space command x_c: roll (the reference in joint mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_c" valueReference="10" description="Task-space command x_c: pitch" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_c" valueReference="11" description="Task-space command x_c: heave" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="12" description="Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, and every leg following one reference model with the actuator's inverse fed forward, so one axis's reference moves no other axis)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[1]" valueReference="13" description="Task integral gain of roll, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[2]" valueReference="14" description="Task integral gain of pitch, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[3]" valueReference="15" description="Task integral gain of heave, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="T_inner" valueReference="16" description="Sample period of the joint controllers" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="T_outer" valueReference="17" description="Sample period of the task loop; a whole multiple of T_inner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="18" description="Valve command limit |u| &lt;= u_max; the joint integrators stop winding up there" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[1]" valueReference="19" description="Gain of joint controller 1, eq. (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="265"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[2]" valueReference="20" description="Gain of joint controller 2, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[3]" valueReference="21" description="Gain of joint controller 3, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[1]" valueReference="22" description="Numerator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[2]" valueReference="23" description="Numerator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[3]" valueReference="24" description="Numerator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[1]" valueReference="25" description="Numerator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[2]" valueReference="26" description="Numerator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[3]" valueReference="27" description="Numerator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[1]" valueReference="28" description="Real zero of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[2]" valueReference="29" description="Real zero of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[3]" valueReference="30" description="Real zero of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[1]" valueReference="31" description="Denominator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[2]" valueReference="32" description="Denominator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[3]" valueReference="33" description="Denominator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[1]" valueReference="34" description="Denominator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[2]" valueReference="35" description="Denominator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[3]" valueReference="36" description="Denominator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="design" valueReference="37" description="Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin &gt;= 45 deg and gain margin &gt;= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[1]" valueReference="38" description="Gain of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[2]" valueReference="39" description="Gain of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[3]" valueReference="40" description="Gain of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[1]" valueReference="41" description="Numerator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="8.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[2]" valueReference="42" description="Numerator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[3]" valueReference="43" description="Numerator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[1]" valueReference="44" description="Numerator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="121"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[2]" valueReference="45" description="Numerator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[3]" valueReference="46" description="Numerator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[1]" valueReference="47" description="Real zero of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[2]" valueReference="48" description="Real zero of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[3]" valueReference="49" description="Real zero of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[1]" valueReference="50" description="Denominator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="220"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[2]" valueReference="51" description="Denominator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[3]" valueReference="52" description="Denominator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[1]" valueReference="53" description="Denominator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="12100"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[2]" valueReference="54" description="Denominator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[3]" valueReference="55" description="Denominator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[1]" valueReference="56" description="Set-point speed fed forward to valve 1 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="1.0284552845528456"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[2]" valueReference="57" description="Set-point speed fed forward to valve 2 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[3]" valueReference="58" description="Set-point speed fed forward to valve 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[1]" valueReference="59" description="Set-point acceleration fed forward to valve 1 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.03142276422764228"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[2]" valueReference="60" description="Set-point acceleration fed forward to valve 2 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[3]" valueReference="61" description="Set-point acceleration fed forward to valve 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[1]" valueReference="62" description="Set-point jerk fed forward to valve 1 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.0040650406504065045"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[2]" valueReference="63" description="Set-point jerk fed forward to valve 2 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[3]" valueReference="64" description="Set-point jerk fed forward to valve 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="payload" valueReference="65" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="reference_bandwidth" valueReference="66" description="Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="1" max="10000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[1]" valueReference="67" description="Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[2]" valueReference="68" description="Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[3]" valueReference="69" description="Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="1000000" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[1]" valueReference="70" description="Largest roll acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[2]" valueReference="71" description="Largest pitch acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[3]" valueReference="72" description="Largest heave acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="1000000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[1]" valueReference="73" description="Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[2]" valueReference="74" description="Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[3]" valueReference="75" description="Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s3" min="0" max="1000000" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_speed_limit" valueReference="76" description="Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_acceleration_limit" valueReference="77" description="Largest acceleration of the robust design's shaped set-point in joint and cascade mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="base_radius" valueReference="78" description="Nominal radius of the circle of base joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="platform_radius" valueReference="79" description="Nominal radius of the circle of platform joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[1]" valueReference="80" description="Azimuth of leg 1 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[2]" valueReference="81" description="Azimuth of leg 2 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[3]" valueReference="82" description="Azimuth of leg 3 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="l_min" valueReference="83" description="Nominal pin-to-pin length at zero stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="stroke" valueReference="84" description="Piston stroke; set-points are clamped to [0, stroke]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="home_stroke" valueReference="85" description="Stroke of every leg at the home pose (heave = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="86" description="Stroke of actuator 1 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="87" description="Stroke of actuator 2 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="88" description="Stroke of actuator 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll" valueReference="89" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="90" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="91" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_true" valueReference="92" description="True roll of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_true" valueReference="93" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_true" valueReference="94" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="95" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[1]" valueReference="96" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[2]" valueReference="97" description="As-built leg-length offset of leg 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[3]" valueReference="98" description="As-built leg-length offset of leg 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[1]" valueReference="99" description="As-built displacement of platform joint b_1 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[2]" valueReference="100" description="As-built displacement of platform joint b_2 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[3]" valueReference="101" description="As-built displacement of platform joint b_3 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[1]" valueReference="102" description="As-built displacement of platform joint b_1 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[2]" valueReference="103" description="As-built displacement of platform joint b_2 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[3]" valueReference="104" description="As-built displacement of platform joint b_3 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[1]" valueReference="105" description="Stroke of actuator 1 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[2]" valueReference="106" description="Stroke of actuator 2 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[3]" valueReference="107" description="Stroke of actuator 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="b0[1]" valueReference="108" description="Gain b0 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="246"/>
    </ScalarVariable>
    <ScalarVariable name="b0[2]" valueReference="109" description="Gain b0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="b0[3]" valueReference="110" description="Gain b0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="c1[1]" valueReference="111" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.73"/>
    </ScalarVariable>
    <ScalarVariable name="c1[2]" valueReference="112" description="Damping coefficient c1 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c1[3]" valueReference="113" description="Damping coefficient c1 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c0[1]" valueReference="114" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="c0[2]" valueReference="115" description="Stiffness coefficient c0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="c0[3]" valueReference="116" description="Stiffness coefficient c0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="v_max" valueReference="117" description="Piston speed limit |dy/dt| &lt;= v_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_roll" valueReference="118" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_pitch" valueReference="119" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_heave" valueReference="120" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_roll" valueReference="121" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_pitch" valueReference="122" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_heave" valueReference="123" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_q" valueReference="124" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_period" valueReference="125" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="126" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact">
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
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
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
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
