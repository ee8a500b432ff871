<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CueingChain" guid="{2cf03cfc-1f89-3122-a871-a8d85c1a8d43}" description="Motion cueing (MotionCueing) and the SIMPRO platform with its controller (MotionSystem) closed inside one FMU: the cueing's references reach the controller every T_cueing whatever the master's communication step (docs/motion-cueing.md, issue 22)" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="CueingChain" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="f_x" valueReference="0" description="Specific force at the driver's head along x (forward), vehicle axes ISO 8855" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_y" valueReference="1" description="Specific force at the driver's head along y (left)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="f_z" valueReference="2" description="Specific force at the driver's head along z (up); +9.81 at rest" causality="input" variability="continuous">
      <Real unit="m/s2" start="9.80665"/>
    </ScalarVariable>
    <ScalarVariable name="omega_x" valueReference="3" description="Angular velocity of the vehicle about x (roll rate)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_y" valueReference="4" description="Angular velocity of the vehicle about y (pitch rate)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_z" valueReference="5" description="Angular velocity of the vehicle about z (yaw rate; the platform has no yaw)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="roll_ref" valueReference="6" description="Roll reference of the platform (about x backwards)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_ref" valueReference="7" description="Pitch reference of the platform (about y right); negative lowers the front" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_ref" valueReference="8" description="Heave reference of the platform, from home" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_tilt" valueReference="9" description="Tilt-coordination part of the roll reference, before the guard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_tilt" valueReference="10" description="Tilt-coordination part of the pitch reference, before the guard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="roll_rot" valueReference="11" description="Rotational (high-passed roll rate) part of the roll reference, before the guard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_rot" valueReference="12" description="Rotational (high-passed pitch rate) part of the pitch reference, before the guard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_washout" valueReference="13" description="Heave the washout asks for, before the guard" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="solver_fallbacks" valueReference="14" description="Predictive cueing (algorithm 2): re-plans whose QP solve gave no plan within its iteration budget, each replaced by the shifted previous plan (then a return home); the first is logged. 0 for the classical washout" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="guard_scale" valueReference="15" description="1 where the workspace guard passed the reference unchanged; below 1 where it scaled it back" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="f_sim_x" valueReference="16" description="Specific force the references give at the driver's head, x (forward)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="f_sim_y" valueReference="17" description="Specific force the references give at the driver's head, y (left)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="f_sim_z" valueReference="18" description="Specific force the references give at the driver's head, z (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_sim_x" valueReference="19" description="Angular velocity the references give, about x (forward)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_sim_y" valueReference="20" description="Angular velocity the references give, about y (left)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_sim_z" valueReference="21" description="Angular velocity the references give, about z (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="algorithm" valueReference="22" description="The cueing algorithm: 1 the classical washout (Reid &amp; Nahon; the parameters k_* to omega_heave_break), 2 (the default) predictive (issue 22: every 10 ms a model-predictive planner chooses the references over the next 1.09 s against the driver's perceived error through the vestibular models, with strokes and stroke rates as hard constraints; without preview it extrapolates the cues so far: each axis's cue decays, the longer the more it has kept its sign (forecast_decay*, forecast_growth*), and the plane forces' trend is carried forward (forecast_trend*); washout_tilt and washout_heave pull its plan home). Both keep the workspace guard as the last line" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="preview" valueReference="23" description="Predictive cueing: plan against the drive packed into the FMU as resources/preview.csv (a scripted or recorded drive, the vehicle-cue CSV time,f_x,f_y,f_z,omega_x,omega_y,omega_z of `platform cueing --vehicle`; `platform-cosim cueing preview-fmu` packs one), the future cues known over the horizon, instead of the decaying forecast. The file is read at initialization; a missing or bad file is an error there. The washout ignores the drive" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="preview_start" valueReference="24" description="Predictive cueing with preview: the simulation time of the drive's time 0 (before it the planner forecasts as without preview; past the drive's end its last cue is held)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_decay" valueReference="25" description="Predictive cueing without preview: the base time constant with which the planner expects the vehicle's longitudinal specific force f_x now to decay to rest over its horizon (f_y: forecast_decay_lateral; the rates: forecast_decay_rate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.8374"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_decay_heave" valueReference="26" description="Predictive cueing: the same for the vertical specific force f_z (road inputs are short)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.006334"/>
    </ScalarVariable>
    <ScalarVariable name="washout_tilt" valueReference="27" description="Predictive cueing: the weight that pulls the planned roll and pitch home: the cost of 1 rad^2 held for 1 s, where a perceived error of one threshold (0.1 m/s2, 3 deg/s) held for 1 s costs 1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" start="13.66"/>
    </ScalarVariable>
    <ScalarVariable name="washout_heave" valueReference="28" description="Predictive cueing: the weight that pulls the planned heave home: the cost of 1 m^2 held for 1 s, on the same scale" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" start="2.361"/>
    </ScalarVariable>
    <ScalarVariable name="smoothing_tilt" valueReference="29" description="Predictive cueing: the weight on the planned roll and pitch accelerations: the cost of 1 (rad/s2)^2 held for 1 s, on the same scale (lower: the plan tilts harder for a cue it expects to pass)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000000" start="0.006464"/>
    </ScalarVariable>
    <ScalarVariable name="smoothing_heave" valueReference="30" description="Predictive cueing: the weight on the planned heave acceleration: the cost of 1 (m/s2)^2 held for 1 s, on the same scale" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000000" start="0.002666"/>
    </ScalarVariable>
    <ScalarVariable name="k_f" valueReference="31" description="Scale of the longitudinal and lateral specific force" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="0.6204"/>
    </ScalarVariable>
    <ScalarVariable name="k_z" valueReference="32" description="Scale of the vertical specific force (heave channel)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="0.7632"/>
    </ScalarVariable>
    <ScalarVariable name="k_omega" valueReference="33" description="Scale of the roll and pitch rates" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_tilt" valueReference="34" description="Natural frequency of the tilt-coordination low-pass w^2/(s^2 + 2 zeta w s + w^2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100000" start="7.978"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_tilt" valueReference="35" description="Damping of the tilt-coordination low-pass" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tilt_rate_max" valueReference="36" description="Tilt rate limit (below the perception threshold of rotation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="1e-6" max="10" start="0.09316"/>
    </ScalarVariable>
    <ScalarVariable name="tilt_acceleration_max" valueReference="37" description="Tilt acceleration limit, so that the rate limit does not jerk" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="1e-6" max="1000" start="0.6976"/>
    </ScalarVariable>
    <ScalarVariable name="tilt_max" valueReference="38" description="Tilt angle limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="1e-6" max="0.99" start="0.3473"/>
    </ScalarVariable>
    <ScalarVariable name="omega_roll" valueReference="39" description="Natural frequency of the roll-rate high-pass s^2/(s^2 + 2 zeta w s + w^2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100000" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_pitch" valueReference="40" description="Natural frequency of the pitch-rate high-pass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100000" start="0.8366"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_rotation" valueReference="41" description="Damping of the rotation high-passes" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_heave" valueReference="42" description="Natural frequency of the heave high-pass s^2/(s^2 + 2 zeta w s + w^2) * s/(s + w_b)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100000" start="1.435"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_heave" valueReference="43" description="Damping of the heave high-pass" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="omega_heave_break" valueReference="44" description="Break frequency w_b of the heave high-pass's first-order part (returns the heave home)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100000" start="0.612"/>
    </ScalarVariable>
    <ScalarVariable name="T_cueing" valueReference="45" description="Sample period of the washout's own clock (Tustin with pre-warping)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.00001" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="stroke_margin" valueReference="46" description="The references keep every nominal stroke within [stroke_margin, stroke - stroke_margin]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="1" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="v_max" valueReference="47" description="Piston speed limit of the platform" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.001" max="100" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rate_fraction" valueReference="48" description="The references keep every stroke rate within rate_fraction * v_max" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="guard_knee" valueReference="49" description="Fraction of the way to the workspace boundary that passes unchanged; beyond it the reference is scaled back smoothly" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="0.99" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="50" description="Gravity in the vehicle model's specific force: a vehicle at rest reads f_z = gravity (set it to the vehicle model's value)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="9" max="10.5" start="9.80665"/>
    </ScalarVariable>
    <ScalarVariable name="head_height" valueReference="51" description="Height of the driver's head above the platform centre, where the simulator cues are computed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-5" max="5" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="base_radius" valueReference="52" description="Nominal radius of the circle of base joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="platform_radius" valueReference="53" description="Nominal radius of the circle of platform joints" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[1]" valueReference="54" description="Azimuth of leg 1 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[2]" valueReference="55" description="Azimuth of leg 2 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth[3]" valueReference="56" description="Azimuth of leg 3 about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="l_min" valueReference="57" description="Nominal pin-to-pin length at zero stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="stroke" valueReference="58" description="Piston stroke" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="home_stroke" valueReference="59" description="Stroke of every leg at the home pose (heave = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_decay_lateral" valueReference="60" description="Predictive cueing without preview: the base time constant with which the planner expects the lateral specific force f_y now to decay to rest" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.2786"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_decay_rate" valueReference="61" description="Predictive cueing without preview: the same for the roll and pitch rates omega_x, omega_y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_growth" valueReference="62" description="Predictive cueing without preview: how f_x's decay grows with the time a the cue has kept its sign above its perception threshold, T = min(forecast_decay + forecast_growth * a^3, 3 s) (a cue held is expected to last)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" max="1000" start="3.435"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_growth_lateral" valueReference="63" description="Predictive cueing without preview: the same for f_y and the rates (from forecast_decay_lateral, forecast_decay_rate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" max="1000" start="0.1948"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_trend" valueReference="64" description="Predictive cueing without preview: the share of the rate now of f_x and f_y (filtered, 50 ms) that the planner carries forward, fading with forecast_trend_decay, so that it sees a reversal coming (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="0.6724"/>
    </ScalarVariable>
    <ScalarVariable name="forecast_trend_decay" valueReference="65" description="Predictive cueing without preview: the time constant with which the carried-forward trend of f_x and f_y fades" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100" start="0.2761"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="66" description="Valve command of actuator 1, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="67" description="Valve command of actuator 2, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="68" description="Valve command of actuator 3, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="69" description="Stroke set-point of actuator 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="70" description="Stroke set-point of actuator 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="71" description="Stroke set-point of actuator 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_c" valueReference="72" description="Task-space command x_c: roll (the reference in joint mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_c" valueReference="73" description="Task-space command x_c: pitch" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_c" valueReference="74" description="Task-space command x_c: heave" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="75" description="Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, and every leg following one reference model with the actuator's inverse fed forward, so one axis's reference moves no other axis)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[1]" valueReference="76" description="Task integral gain of roll, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[2]" valueReference="77" description="Task integral gain of pitch, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="K_I[3]" valueReference="78" description="Task integral gain of heave, eq. (14)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="T_inner" valueReference="79" description="Sample period of the joint controllers" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="T_outer" valueReference="80" description="Sample period of the task loop; a whole multiple of T_inner" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="81" description="Valve command limit |u| &lt;= u_max; the joint integrators stop winding up there" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[1]" valueReference="82" description="Gain of joint controller 1, eq. (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="265"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[2]" valueReference="83" description="Gain of joint controller 2, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_gain[3]" valueReference="84" description="Gain of joint controller 3, eq. (8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="32"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[1]" valueReference="85" description="Numerator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[2]" valueReference="86" description="Numerator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b1[3]" valueReference="87" description="Numerator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="7.726"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[1]" valueReference="88" description="Numerator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[2]" valueReference="89" description="Numerator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_num_b0[3]" valueReference="90" description="Numerator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[1]" valueReference="91" description="Real zero of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[2]" valueReference="92" description="Real zero of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_zero[3]" valueReference="93" description="Real zero of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.03"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[1]" valueReference="94" description="Denominator s coefficient of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[2]" valueReference="95" description="Denominator s coefficient of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a1[3]" valueReference="96" description="Denominator s coefficient of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="146.7"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[1]" valueReference="97" description="Denominator constant of joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[2]" valueReference="98" description="Denominator constant of joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="jc_den_a0[3]" valueReference="99" description="Denominator constant of joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="6267"/>
    </ScalarVariable>
    <ScalarVariable name="design" valueReference="100" description="Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin &gt;= 45 deg and gain margin &gt;= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[1]" valueReference="101" description="Gain of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[2]" valueReference="102" description="Gain of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_gain[3]" valueReference="103" description="Gain of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" start="850"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[1]" valueReference="104" description="Numerator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="8.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[2]" valueReference="105" description="Numerator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b1[3]" valueReference="106" description="Numerator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[1]" valueReference="107" description="Numerator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="121"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[2]" valueReference="108" description="Numerator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_num_b0[3]" valueReference="109" description="Numerator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" start="676"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[1]" valueReference="110" description="Real zero of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[2]" valueReference="111" description="Real zero of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_zero[3]" valueReference="112" description="Real zero of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[1]" valueReference="113" description="Denominator s coefficient of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="220"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[2]" valueReference="114" description="Denominator s coefficient of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a1[3]" valueReference="115" description="Denominator s coefficient of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="260"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[1]" valueReference="116" description="Denominator constant of robust joint controller 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="12100"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[2]" valueReference="117" description="Denominator constant of robust joint controller 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="rjc_den_a0[3]" valueReference="118" description="Denominator constant of robust joint controller 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="67600"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[1]" valueReference="119" description="Set-point speed fed forward to valve 1 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="1.0284552845528456"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[2]" valueReference="120" description="Set-point speed fed forward to valve 2 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_velocity_gain[3]" valueReference="121" description="Set-point speed fed forward to valve 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" min="0" max="1000" start="0.671812749003984"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[1]" valueReference="122" description="Set-point acceleration fed forward to valve 1 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.03142276422764228"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[2]" valueReference="123" description="Set-point acceleration fed forward to valve 2 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_acceleration_gain[3]" valueReference="124" description="Set-point acceleration fed forward to valve 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" min="0" max="1000" start="0.0036254980079681275"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[1]" valueReference="125" description="Set-point jerk fed forward to valve 1 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.0040650406504065045"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[2]" valueReference="126" description="Set-point jerk fed forward to valve 2 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="ff_jerk_gain[3]" valueReference="127" description="Set-point jerk fed forward to valve 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s3/m" min="0" max="1000" start="0.00049800796812749"/>
    </ScalarVariable>
    <ScalarVariable name="payload" valueReference="128" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="reference_bandwidth" valueReference="129" description="Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="1" max="10000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[1]" valueReference="130" description="Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[2]" valueReference="131" description="Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="reference_speed_limit[3]" valueReference="132" description="Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="1000000" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[1]" valueReference="133" description="Largest roll acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[2]" valueReference="134" description="Largest pitch acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="reference_acceleration_limit[3]" valueReference="135" description="Largest heave acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="1000000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[1]" valueReference="136" description="Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[2]" valueReference="137" description="Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="0" max="1000000" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="reference_jerk_limit[3]" valueReference="138" description="Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s3" min="0" max="1000000" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_speed_limit" valueReference="139" description="Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="set_point_acceleration_limit" valueReference="140" description="Largest acceleration of the robust design's shaped set-point in joint and cascade mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="141" description="Stroke of actuator 1 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="142" description="Stroke of actuator 2 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="143" description="Stroke of actuator 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll" valueReference="144" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch" valueReference="145" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave" valueReference="146" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="roll_true" valueReference="147" description="True roll of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_true" valueReference="148" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heave_true" valueReference="149" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="150" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[1]" valueReference="151" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[2]" valueReference="152" description="As-built leg-length offset of leg 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="leg_length_offset[3]" valueReference="153" description="As-built leg-length offset of leg 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[1]" valueReference="154" description="As-built displacement of platform joint b_1 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[2]" valueReference="155" description="As-built displacement of platform joint b_2 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_x[3]" valueReference="156" description="As-built displacement of platform joint b_3 along x'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[1]" valueReference="157" description="As-built displacement of platform joint b_1 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[2]" valueReference="158" description="As-built displacement of platform joint b_2 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="platform_joint_offset_y[3]" valueReference="159" description="As-built displacement of platform joint b_3 along y'" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[1]" valueReference="160" description="Stroke of actuator 1 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[2]" valueReference="161" description="Stroke of actuator 2 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="initial_stroke[3]" valueReference="162" description="Stroke of actuator 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="b0[1]" valueReference="163" description="Gain b0 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="246"/>
    </ScalarVariable>
    <ScalarVariable name="b0[2]" valueReference="164" description="Gain b0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="b0[3]" valueReference="165" description="Gain b0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(V.s3)" min="0" start="2008"/>
    </ScalarVariable>
    <ScalarVariable name="c1[1]" valueReference="166" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.73"/>
    </ScalarVariable>
    <ScalarVariable name="c1[2]" valueReference="167" description="Damping coefficient c1 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c1[3]" valueReference="168" description="Damping coefficient c1 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" start="7.28"/>
    </ScalarVariable>
    <ScalarVariable name="c0[1]" valueReference="169" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="253"/>
    </ScalarVariable>
    <ScalarVariable name="c0[2]" valueReference="170" description="Stiffness coefficient c0 of actuator 2, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="c0[3]" valueReference="171" description="Stiffness coefficient c0 of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" start="1349"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_roll" valueReference="172" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_pitch" valueReference="173" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="K_M_heave" valueReference="174" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_roll" valueReference="175" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_pitch" valueReference="176" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_heave" valueReference="177" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_q" valueReference="178" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_period" valueReference="179" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="180" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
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
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
