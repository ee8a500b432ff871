<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MotionCueing" instantiationToken="{1006d84f-c8e2-3ab3-7a53-7aa0e6d261ba}" description="Motion cueing for the SIMPRO roll-pitch-heave platform: from the vehicle's specific force and angular velocity at the driver's head to platform references inside the workspace (docs/specification.md §9), by a model-predictive planner against the driver's perceived error (algorithm 2, the default, issue 22; with or without a preview of the drive) or the classical washout (Reid &amp; Nahon; algorithm 1)" generationTool="pneumatic-platform 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="MotionCueing" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
    <Float64 name="time" valueReference="66" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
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
  </ModelStructure>
</fmiModelDescription>
