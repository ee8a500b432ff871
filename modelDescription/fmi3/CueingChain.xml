<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CueingChain" instantiationToken="{6ec4a640-2683-041f-f328-07e690631aca}" description="Motion cueing (MotionCueing) and the SIMPRO platform with its controller (MotionSystem) closed inside one FMU: the cueing's references reach the controller every T_cueing whatever the master's communication step (docs/motion-cueing.md, issue 22)" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="CueingChain" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="181" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="f_x" valueReference="0" description="Specific force at the driver's head along x (forward), vehicle axes ISO 8855" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_y" valueReference="1" description="Specific force at the driver's head along y (left)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f_z" valueReference="2" description="Specific force at the driver's head along z (up); +9.81 at rest" causality="input" variability="continuous" unit="m/s2" start="9.80665"/>
    <Float64 name="omega_x" valueReference="3" description="Angular velocity of the vehicle about x (roll rate)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="omega_y" valueReference="4" description="Angular velocity of the vehicle about y (pitch rate)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="omega_z" valueReference="5" description="Angular velocity of the vehicle about z (yaw rate; the platform has no yaw)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="roll_ref" valueReference="6" description="Roll reference of the platform (about x backwards)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_ref" valueReference="7" description="Pitch reference of the platform (about y right); negative lowers the front" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_ref" valueReference="8" description="Heave reference of the platform, from home" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="roll_tilt" valueReference="9" description="Tilt-coordination part of the roll reference, before the guard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_tilt" valueReference="10" description="Tilt-coordination part of the pitch reference, before the guard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="roll_rot" valueReference="11" description="Rotational (high-passed roll rate) part of the roll reference, before the guard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_rot" valueReference="12" description="Rotational (high-passed pitch rate) part of the pitch reference, before the guard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_washout" valueReference="13" description="Heave the washout asks for, before the guard" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="solver_fallbacks" valueReference="14" description="Predictive cueing (algorithm 2): re-plans whose QP solve gave no plan within its iteration budget, each replaced by the shifted previous plan (then a return home); the first is logged. 0 for the classical washout" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="guard_scale" valueReference="15" description="1 where the workspace guard passed the reference unchanged; below 1 where it scaled it back" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="f_sim_x" valueReference="16" description="Specific force the references give at the driver's head, x (forward)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="f_sim_y" valueReference="17" description="Specific force the references give at the driver's head, y (left)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="f_sim_z" valueReference="18" description="Specific force the references give at the driver's head, z (up)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="omega_sim_x" valueReference="19" description="Angular velocity the references give, about x (forward)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="omega_sim_y" valueReference="20" description="Angular velocity the references give, about y (left)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="omega_sim_z" valueReference="21" description="Angular velocity the references give, about z (up)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Int32 name="algorithm" valueReference="22" description="The cueing algorithm: 1 the classical washout (Reid &amp; Nahon; the parameters k_* to omega_heave_break), 2 (the default) predictive (issue 22: every 10 ms a model-predictive planner chooses the references over the next 1.09 s against the driver's perceived error through the vestibular models, with strokes and stroke rates as hard constraints; without preview it extrapolates the cues so far: each axis's cue decays, the longer the more it has kept its sign (forecast_decay*, forecast_growth*), and the plane forces' trend is carried forward (forecast_trend*); washout_tilt and washout_heave pull its plan home). Both keep the workspace guard as the last line" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="2"/>
    <Boolean name="preview" valueReference="23" description="Predictive cueing: plan against the drive packed into the FMU as resources/preview.csv (a scripted or recorded drive, the vehicle-cue CSV time,f_x,f_y,f_z,omega_x,omega_y,omega_z of `platform cueing --vehicle`; `platform-cosim cueing preview-fmu` packs one), the future cues known over the horizon, instead of the decaying forecast. The file is read at initialization; a missing or bad file is an error there. The washout ignores the drive" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="preview_start" valueReference="24" description="Predictive cueing with preview: the simulation time of the drive's time 0 (before it the planner forecasts as without preview; past the drive's end its last cue is held)" causality="parameter" variability="fixed" initial="exact" unit="s" start="0"/>
    <Float64 name="forecast_decay" valueReference="25" description="Predictive cueing without preview: the base time constant with which the planner expects the vehicle's longitudinal specific force f_x now to decay to rest over its horizon (f_y: forecast_decay_lateral; the rates: forecast_decay_rate)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.8374"/>
    <Float64 name="forecast_decay_heave" valueReference="26" description="Predictive cueing: the same for the vertical specific force f_z (road inputs are short)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.006334"/>
    <Float64 name="washout_tilt" valueReference="27" description="Predictive cueing: the weight that pulls the planned roll and pitch home: the cost of 1 rad^2 held for 1 s, where a perceived error of one threshold (0.1 m/s2, 3 deg/s) held for 1 s costs 1" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000" start="13.66"/>
    <Float64 name="washout_heave" valueReference="28" description="Predictive cueing: the weight that pulls the planned heave home: the cost of 1 m^2 held for 1 s, on the same scale" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000" start="2.361"/>
    <Float64 name="smoothing_tilt" valueReference="29" description="Predictive cueing: the weight on the planned roll and pitch accelerations: the cost of 1 (rad/s2)^2 held for 1 s, on the same scale (lower: the plan tilts harder for a cue it expects to pass)" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000000" start="0.006464"/>
    <Float64 name="smoothing_heave" valueReference="30" description="Predictive cueing: the weight on the planned heave acceleration: the cost of 1 (m/s2)^2 held for 1 s, on the same scale" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000000" start="0.002666"/>
    <Float64 name="k_f" valueReference="31" description="Scale of the longitudinal and lateral specific force" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0.6204"/>
    <Float64 name="k_z" valueReference="32" description="Scale of the vertical specific force (heave channel)" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0.7632"/>
    <Float64 name="k_omega" valueReference="33" description="Scale of the roll and pitch rates" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="1"/>
    <Float64 name="omega_tilt" valueReference="34" description="Natural frequency of the tilt-coordination low-pass w^2/(s^2 + 2 zeta w s + w^2)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100000" start="7.978"/>
    <Float64 name="zeta_tilt" valueReference="35" description="Damping of the tilt-coordination low-pass" causality="parameter" variability="fixed" initial="exact" min="0.001" max="10" start="1"/>
    <Float64 name="tilt_rate_max" valueReference="36" description="Tilt rate limit (below the perception threshold of rotation)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="1e-6" max="10" start="0.09316"/>
    <Float64 name="tilt_acceleration_max" valueReference="37" description="Tilt acceleration limit, so that the rate limit does not jerk" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="1e-6" max="1000" start="0.6976"/>
    <Float64 name="tilt_max" valueReference="38" description="Tilt angle limit" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="1e-6" max="0.99" start="0.3473"/>
    <Float64 name="omega_roll" valueReference="39" description="Natural frequency of the roll-rate high-pass s^2/(s^2 + 2 zeta w s + w^2)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100000" start="0.2"/>
    <Float64 name="omega_pitch" valueReference="40" description="Natural frequency of the pitch-rate high-pass" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100000" start="0.8366"/>
    <Float64 name="zeta_rotation" valueReference="41" description="Damping of the rotation high-passes" causality="parameter" variability="fixed" initial="exact" min="0.001" max="10" start="1"/>
    <Float64 name="omega_heave" valueReference="42" description="Natural frequency of the heave high-pass s^2/(s^2 + 2 zeta w s + w^2) * s/(s + w_b)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100000" start="1.435"/>
    <Float64 name="zeta_heave" valueReference="43" description="Damping of the heave high-pass" causality="parameter" variability="fixed" initial="exact" min="0.001" max="10" start="0.5"/>
    <Float64 name="omega_heave_break" valueReference="44" description="Break frequency w_b of the heave high-pass's first-order part (returns the heave home)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100000" start="0.612"/>
    <Float64 name="T_cueing" valueReference="45" description="Sample period of the washout's own clock (Tustin with pre-warping)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.00001" max="0.1" start="0.001"/>
    <Float64 name="stroke_margin" valueReference="46" description="The references keep every nominal stroke within [stroke_margin, stroke - stroke_margin]" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="1" start="0.01"/>
    <Float64 name="v_max" valueReference="47" description="Piston speed limit of the platform" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.001" max="100" start="0.6"/>
    <Float64 name="rate_fraction" valueReference="48" description="The references keep every stroke rate within rate_fraction * v_max" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1" start="0.8"/>
    <Float64 name="guard_knee" valueReference="49" description="Fraction of the way to the workspace boundary that passes unchanged; beyond it the reference is scaled back smoothly" causality="parameter" variability="fixed" initial="exact" min="0.01" max="0.99" start="0.7"/>
    <Float64 name="gravity" valueReference="50" description="Gravity in the vehicle model's specific force: a vehicle at rest reads f_z = gravity (set it to the vehicle model's value)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="9" max="10.5" start="9.80665"/>
    <Float64 name="head_height" valueReference="51" description="Height of the driver's head above the platform centre, where the simulator cues are computed" causality="parameter" variability="fixed" initial="exact" unit="m" min="-5" max="5" start="0.6"/>
    <Float64 name="base_radius" valueReference="52" description="Nominal radius of the circle of base joints" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.55"/>
    <Float64 name="platform_radius" valueReference="53" description="Nominal radius of the circle of platform joints" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="azimuth" valueReference="54" description="Azimuth of leg 1, 2, 3 about z" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="3.141592653589793 1.0471975511965976 -1.0471975511965976">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="l_min" valueReference="57" description="Nominal pin-to-pin length at zero stroke" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.65"/>
    <Float64 name="stroke" valueReference="58" description="Piston stroke" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.5"/>
    <Float64 name="home_stroke" valueReference="59" description="Stroke of every leg at the home pose (heave = 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25"/>
    <Float64 name="forecast_decay_lateral" valueReference="60" description="Predictive cueing without preview: the base time constant with which the planner expects the lateral specific force f_y now to decay to rest" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.2786"/>
    <Float64 name="forecast_decay_rate" valueReference="61" description="Predictive cueing without preview: the same for the roll and pitch rates omega_x, omega_y" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.02"/>
    <Float64 name="forecast_growth" valueReference="62" description="Predictive cueing without preview: how f_x's decay grows with the time a the cue has kept its sign above its perception threshold, T = min(forecast_decay + forecast_growth * a^3, 3 s) (a cue held is expected to last)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" max="1000" start="3.435"/>
    <Float64 name="forecast_growth_lateral" valueReference="63" description="Predictive cueing without preview: the same for f_y and the rates (from forecast_decay_lateral, forecast_decay_rate)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" max="1000" start="0.1948"/>
    <Float64 name="forecast_trend" valueReference="64" description="Predictive cueing without preview: the share of the rate now of f_x and f_y (filtered, 50 ms) that the planner carries forward, fading with forecast_trend_decay, so that it sees a reversal coming (0: none)" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0.6724"/>
    <Float64 name="forecast_trend_decay" valueReference="65" description="Predictive cueing without preview: the time constant with which the carried-forward trend of f_x and f_y fades" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="100" start="0.2761"/>
    <Float64 name="u" valueReference="66" description="Valve command of actuator 1, 2, 3, relative to the valve's neutral point" causality="output" variability="continuous" initial="calculated" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_ref" valueReference="69" description="Stroke set-point of actuator 1, 2, 3" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll_c" valueReference="72" description="Task-space command x_c: roll (the reference in joint mode)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_c" valueReference="73" description="Task-space command x_c: pitch" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_c" valueReference="74" description="Task-space command x_c: heave" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="mode" valueReference="75" description="Which loops the controller closes: 1 joint (joint control only, q_ref = IK(y_ref) every inner sample; paper Fig. 5), 2 cascade (the paper's task integrator, eq. 16, q_ref = IK(x_c)), 3 cascade_ff (ours: the reference plus the integrated mismatch, shaped per axis, and every leg following one reference model with the actuator's inverse fed forward, so one axis's reference moves no other axis)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="2"/>
    <Float64 name="K_I" valueReference="76" description="Task integral gain of roll, pitch, heave, eq. (14)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" start="3 3 3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="T_inner" valueReference="79" description="Sample period of the joint controllers" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.001"/>
    <Float64 name="T_outer" valueReference="80" description="Sample period of the task loop; a whole multiple of T_inner" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.06"/>
    <Float64 name="u_max" valueReference="81" description="Valve command limit |u| &lt;= u_max; the joint integrators stop winding up there" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" start="5"/>
    <Float64 name="jc_gain" valueReference="82" description="Gain of joint controller 1, eq. (7); 2, eq. (8); 3, eq. (8)" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="0" start="265 32 32">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_num_b1" valueReference="85" description="Numerator s coefficient of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="7.726 7.726 7.726">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_num_b0" valueReference="88" description="Numerator constant of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" start="253 1349 1349">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_zero" valueReference="91" description="Real zero of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="3.03 3.03 3.03">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_den_a1" valueReference="94" description="Denominator s coefficient of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="146.7 146.7 146.7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jc_den_a0" valueReference="97" description="Denominator constant of joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="6267 6267 6267">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="design" valueReference="100" description="Joint-controller design: 1 paper (eq. 7, 8: cancels the identified actuator poles; loses its margins at payload 1.5, unstable at 2), 2 robust (ours: rjc_* controllers with phase margin &gt;= 45 deg and gain margin &gt;= 6 dB at every payload 0.5-2; in joint and cascade mode on a speed- and acceleration-limited set-point with its speed fed forward, in cascade_ff on the reference model)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="rjc_gain" valueReference="101" description="Gain of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="0" start="850 850 850">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_num_b1" valueReference="104" description="Numerator s coefficient of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="8.8 13 13">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_num_b0" valueReference="107" description="Numerator constant of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" start="121 676 676">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_zero" valueReference="110" description="Real zero of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0.8 0.6 0.6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_den_a1" valueReference="113" description="Denominator s coefficient of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="220 260 260">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rjc_den_a0" valueReference="116" description="Denominator constant of robust joint controller 1, 2, 3" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="12100 67600 67600">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_velocity_gain" valueReference="119" description="Set-point speed fed forward to valve 1, 2, 3 (cascade_ff, and the robust design in joint and cascade mode): c0/b0 of the actuator model, which the payload does not change; 0 switches it off" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" min="0" max="1000" start="1.0284552845528456 0.671812749003984 0.671812749003984">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_acceleration_gain" valueReference="122" description="Set-point acceleration fed forward to valve 1, 2, 3 (cascade_ff): c1/b0 of the actuator model, which the payload does not change" causality="parameter" variability="fixed" initial="exact" unit="V.s2/m" min="0" max="1000" start="0.03142276422764228 0.0036254980079681275 0.0036254980079681275">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="ff_jerk_gain" valueReference="125" description="Set-point jerk fed forward to valve 1, 2, 3 (cascade_ff): 1/b0 of the actuator model at payload 1, multiplied by payload" causality="parameter" variability="fixed" initial="exact" unit="V.s3/m" min="0" max="1000" start="0.0040650406504065045 0.00049800796812749 0.00049800796812749">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="payload" valueReference="128" description="Moving-mass ratio m, within min and max (1 = the rig the models (4), (5) were identified on; max = a driver and a cabin mock-up): the plant's actuators run with b0/m, c1/m, c0/m; the controller's cascade_ff feeds the jerk forward with m/b0 (docs/specification.md §11)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="2" start="1"/>
    <Float64 name="reference_bandwidth" valueReference="129" description="Bandwidth w of the reference model w^3/(s + w)^3 every leg follows in cascade_ff (delay 3/w)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="1" max="10000" start="400"/>
    <Float64 name="reference_speed_limit[1]" valueReference="130" description="Fastest roll rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    <Float64 name="reference_speed_limit[2]" valueReference="131" description="Fastest pitch rate of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" max="1000000" start="0.8"/>
    <Float64 name="reference_speed_limit[3]" valueReference="132" description="Fastest heave speed of the reference cascade_ff follows (a step becomes a move no faster)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="1000000" start="0.4"/>
    <Float64 name="reference_acceleration_limit[1]" valueReference="133" description="Largest roll acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    <Float64 name="reference_acceleration_limit[2]" valueReference="134" description="Largest pitch acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" displayUnit="deg/s2" min="0" max="1000000" start="10"/>
    <Float64 name="reference_acceleration_limit[3]" valueReference="135" description="Largest heave acceleration of the reference cascade_ff follows" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" max="1000000" start="5"/>
    <Float64 name="reference_jerk_limit[1]" valueReference="136" description="Largest roll jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="rad/s3" min="0" max="1000000" start="600"/>
    <Float64 name="reference_jerk_limit[2]" valueReference="137" description="Largest pitch jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="rad/s3" min="0" max="1000000" start="600"/>
    <Float64 name="reference_jerk_limit[3]" valueReference="138" description="Largest heave jerk of the reference cascade_ff follows: bounds what its feedforward asks of the valves" causality="parameter" variability="fixed" initial="exact" unit="m/s3" min="0" max="1000000" start="300"/>
    <Float64 name="set_point_speed_limit" valueReference="139" description="Fastest set-point speed of the robust design in joint and cascade mode: its shaped set-point moves no faster (the piston's v_max is 0.6 m/s)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="0.6"/>
    <Float64 name="set_point_acceleration_limit" valueReference="140" description="Largest acceleration of the robust design's shaped set-point in joint and cascade mode" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" start="1.5"/>
    <Float64 name="q" valueReference="141" description="Stroke of actuator 1, 2, 3 as its linear potentiometer reads it" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll" valueReference="144" description="Roll as the IMU measures it (K_M_roll * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch" valueReference="145" description="Pitch as the IMU measures it (K_M_pitch * true + noise)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave" valueReference="146" description="Heave from home as the encoder measures it (K_M_heave * true + noise)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="roll_true" valueReference="147" description="True roll of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="pitch_true" valueReference="148" description="True pitch of the platform" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heave_true" valueReference="149" description="True heave of the platform centre from home" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z0" valueReference="150" description="Height of the platform centre at the home pose" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="leg_length_offset" valueReference="151" description="As-built leg-length offset of leg 1: true length = l_min + stroke + offset; 2; 3" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.006 0.003 0.004">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_x" valueReference="154" description="As-built displacement of platform joint b_1, 2, 3 along x'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.008 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="platform_joint_offset_y" valueReference="157" description="As-built displacement of platform joint b_1, 2, 3 along y'" causality="parameter" variability="fixed" initial="exact" unit="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="initial_stroke" valueReference="160" description="Stroke of actuator 1, 2, 3 at the start, at rest (set it together with home_stroke to start away from the home pose)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.25 0.25 0.25">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="b0" valueReference="163" description="Gain b0 of actuator 1, eq. (4); 2, eq. (5); 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="m/(V.s3)" min="0" start="246 2008 2008">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c1" valueReference="166" description="Damping coefficient c1 = 2 xi wn of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="7.73 7.28 7.28">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="c0" valueReference="169" description="Stiffness coefficient c0 = wn^2 of actuator 1, eq. (4); of actuator 2, eq. (5); of actuator 3, eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="0" start="253 1349 1349">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="K_M_roll" valueReference="172" description="Measuring gain of the IMU roll" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_pitch" valueReference="173" description="Measuring gain of the IMU pitch" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="K_M_heave" valueReference="174" description="Measuring gain of the heave encoder" causality="parameter" variability="tunable" initial="exact" start="1"/>
    <Float64 name="sigma_roll" valueReference="175" description="Standard deviation of the roll noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_pitch" valueReference="176" description="Standard deviation of the pitch noise" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="sigma_heave" valueReference="177" description="Standard deviation of the heave noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sigma_q" valueReference="178" description="Standard deviation of the stroke-sensor noise" causality="parameter" variability="tunable" initial="exact" unit="m" min="0" start="0"/>
    <Float64 name="sensor_period" valueReference="179" description="Period at which the sensor noise is redrawn and held; the true values are read at every communication point" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.001"/>
    <Int32 name="noise_seed" valueReference="180" description="Seed of the sensor noise: the same seed, the same run" causality="parameter" variability="fixed" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="66" dependencies=""/>
    <Output valueReference="69" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <Output valueReference="74" dependencies=""/>
    <Output valueReference="141" dependencies=""/>
    <Output valueReference="144" dependencies=""/>
    <Output valueReference="145" dependencies=""/>
    <Output valueReference="146" dependencies=""/>
    <Output valueReference="147" dependencies=""/>
    <Output valueReference="148" dependencies=""/>
    <Output valueReference="149" dependencies=""/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="141"/>
    <InitialUnknown valueReference="144"/>
    <InitialUnknown valueReference="145"/>
    <InitialUnknown valueReference="146"/>
    <InitialUnknown valueReference="147"/>
    <InitialUnknown valueReference="148"/>
    <InitialUnknown valueReference="149"/>
    <InitialUnknown valueReference="150"/>
  </ModelStructure>
</fmiModelDescription>
