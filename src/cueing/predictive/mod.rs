//! Predictive motion cueing (issue 22, MotionCueing `algorithm` = 2): every 10 ms a
//! model-predictive planner chooses the platform's motion over the next 1.09 s so that the
//! driver perceives what the vehicle's driver would, with the workspace as hard constraints.
//!
//! - [`model`]: the prediction model (platform reference, linearised head cues, vestibular
//!   organs) and its exact discretisation;
//! - [`qp`]: the quadratic program as written down (the blocks, the weights, the workspace;
//!   its sparse form the reference of the condensed one);
//! - [`condensed`]: the same program with the states eliminated and the blocks' end rates
//!   as its variables, built once, of which each update rewrites only the linear cost and
//!   the right-hand sides;
//! - [`solver`]: Clarabel, built once, updated in place;
//! - [`forecast`]: the cues expected over the horizon (preview, or extrapolated from the
//!   cues so far);
//! - [`fallback`]: the shifted previous plan, then a return home, when the solver gives none;
//! - this module: the planner on its sample clock, between re-plans running the plan's
//!   accelerations exactly, the model's state tracked with the cues that came, the existing
//!   workspace guard as the last line.

mod condensed;
mod fallback;
mod forecast;
mod model;
mod qp;
mod solver;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use self::condensed::{Condensed, FollowerRoom};
use self::fallback::ReturnHome;
use self::model::{Continuous, Discrete, HEAVE, NU, NW, NX, PITCH, ROLL};
use self::qp::{blocks_of, Weights, Workspace};
use self::solver::QpSolver;
use super::evaluation::{Manoeuvre, THRESHOLDS};
use super::guard::{Guard, STROKE_ACCELERATION};
use super::head::HeadKinematics;
use super::params::CueingParams;
use super::washout::{CueingOutputs, VehicleCues};
use crate::control::SampleClock;
use crate::kinematics::{Geometry, Pose};
use crate::params::{require_finite, ParamError};

pub use self::solver::{SolveFailure, ITERATION_BUDGET};

/// The plan keeps every stroke this much further from its limits than the guard's margin:
/// the strokes are linear in the pose only at home. On the linearised boundary the
/// curvature uses 0.11 mm of it (sampled by the test `the_linearised_workspace_is_inside`);
/// the rest covers the plan between block ends (constrained only there) and the solver's
/// tolerance.
pub const LINEARISATION_MARGIN: f64 = 0.005;
/// The plan's stroke rates stay within this fraction of the guard's rate limit. The
/// previewed bump runs at this limit through its fastest part (±3 m/s² over 0.4 s want
/// 0.38 m/s): 0.9 cued it 0.170, 1 cues it 0.145. At 1 without the guard's followers (see
/// `guard::SUSTAINED_RATE_SHARE`), plans that held the full rate for most of a second left
/// the legs behind, and the catching up exceeded the leg speed: 45 violations in 3 minutes
/// of the random drive (`platform cueing --random-drive 1 --duration 180 --set
/// gravity=9.81 --set algorithm=2`), 252 in 30 minutes (0 with 0.9). With the followers'
/// bound in the plan's stroke rows, a plan uses the full rate in bursts only.
pub const RATE_SHARE: f64 = 1.0;
/// How much of the otoliths' perceived error after the horizon the plan counts
/// ([`qp::terminal_weight`]; 1 is all of it, were the cue difference zero after the
/// horizon), for the tilt channels and for heave. Measured (`platform cueing --set
/// gravity=9.81 --set algorithm=2 --preview`, the previewed bump's summed ratio, with the
/// canals' part too, a rate share of 1 and no preview lead): tilt 0 → 0.192, 1 → 0.177, 2 →
/// 0.163, 3 → 0.152, 5 → 0.162, 10 → 0.184. What it cues is the drive's constant f_x
/// (−0.012 m/s², rolling resistance; perceived f_x error 0.0040 → 0.0004 m/s²): with the
/// error after the horizon in sight the plan holds the tilt that gives it from the drive's
/// start on; before, it changed the tilt when the preview began, and the metric's organs,
/// which start settled on the drive's first sample, kept that first millisecond's pitch
/// acceleration (r·θ̈ ≈ 0.01 m/s²) as an error for seconds. That part is a property of
/// the drive's first samples and may not carry to other drives. Braking, lane change and step
/// steer move by at most 0.003 with preview; without, 0.403 / 0.794 / 0.391 → 0.403 / 0.801 /
/// 0.385 (the lane change 0.007 worse, within its target) and the bump 0.364 → 0.318. The
/// cost: the seeded 30-minute random drive (no preview) 0.858 → 0.871 (f_x RMS perceived
/// error 2.18 → 2.24 m/s²; there the cue difference after the horizon is not zero), 0
/// contacts, margin or leg-speed violations and 0 fallbacks either way. Heave
/// gets none: within a bump the vertical cue goes on beyond the horizon, so the error there
/// is no free decay (heave 1 with tilt 1: the bump 0.222, f_z 0.0124 → 0.0163; 0.1 with
/// tilt 3: 0.158 against 0.152).
pub const TERMINAL_TILT: f64 = 3.0;
pub const TERMINAL_HEAVE: f64 = 0.0;
/// The guard's knee for predictive cueing: the plan is inside already, so the guard is the
/// last line only and should not reshape it (the classical washout's knee, 0.7, would pull
/// in every plan that uses the outer 30 % of the workspace).
pub const GUARD_KNEE: f64 = 0.98;

/// The program's weights: the perceived errors in threshold units, the washout and the
/// accelerations' weights from the parameters (the ones the tuning moves: they matter), small
/// fixed penalties on the rates (keeping the plan smooth; a tenfold change moved no
/// manoeuvre's ratio by more than 0.02, docs/cueing-tuning.md).
fn weights(params: &CueingParams) -> Weights {
    Weights {
        error: THRESHOLDS.map(|t| 1.0 / (t * t)),
        tilt: params.washout_tilt,
        heave: params.washout_heave,
        tilt_rate: 1.0,
        heave_rate: 10.0,
        tilt_acceleration: params.smoothing_tilt,
        heave_acceleration: params.smoothing_heave,
        terminal: TERMINAL_TILT,
        terminal_heave: TERMINAL_HEAVE,
    }
}

/// What a planner is doing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Mode {
    /// Running its plan (the latest solved, or after a failed solve the one before).
    Plan,
    /// Returning home, its plan run out after failed solves.
    Returning(ReturnHome),
    /// At home, at rest, until a solve succeeds.
    Home,
}

/// Everything a planner remembers (its FMU state); the model, program and solver are
/// derived from the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    params: CueingParams,
    clock: SampleClock,
    /// The model's state: poses, rates, perceived-error organs.
    x: [f64; NX],
    /// The plan: accelerations per block, the block running and the samples run in it.
    plan: Vec<[f64; NU]>,
    block: usize,
    in_block: u32,
    mode: Mode,
    /// Samples until the next re-plan.
    until_replan: u32,
    /// Solves that gave no plan, and solves in all.
    fallbacks: u64,
    solves: u64,
    /// Interior-point iterations of the last solve.
    iterations: u32,
    last_reference: Pose,
    history_strokes: [f64; 3],
    /// The guard's followers (see `guard::SUSTAINED_RATE_SHARE`).
    followers: [f64; 3],
    head: HeadKinematics,
    outputs: CueingOutputs,
    /// Where in the preview the last re-plan looked (samples are searched from there).
    preview_cursor: usize,
    /// What the forecast without preview remembers of the cues so far.
    cue_history: forecast::CueHistory,
}

/// Built from the parameters alone.
struct Derived {
    step: Discrete,
    program: Condensed,
    solver: QpSolver,
    guard: Guard,
    block_samples: Vec<u32>,
    /// The strokes at home (nominal inverse kinematics), m.
    home_strokes: [f64; 3],
    #[cfg(test)]
    guard_geometry: Geometry,
    /// The slack the last successful solve used (see [`condensed::SLACK_LINEAR`]).
    #[cfg(test)]
    last_slack: f64,
    /// Scratch: the linear cost, the right-hand side and the forecast (allocated once).
    q: Vec<f64>,
    b: Vec<f64>,
    forecast: Vec<[f64; NW]>,
    shape: forecast::Shape,
}

impl Derived {
    fn new(params: &CueingParams) -> Result<Derived, ParamError> {
        let geometry = params.geometry.build()?;
        let model = Continuous::new(params.gravity, params.head_height);
        let rate_limit = params.rate_fraction * params.v_max;
        let guard = Guard::new(
            geometry,
            params.stroke_margin,
            rate_limit,
            STROKE_ACCELERATION,
            params.period,
            GUARD_KNEE,
        );
        // The plan keeps the guard's limits (not the looser ones of the parameters), so that
        // the guard does not reshape it.
        let rate_limit = guard.rate(params.period);
        let workspace =
            linearised_workspace(&guard.geometry, guard.margin(), RATE_SHARE * rate_limit);
        let (block_samples, lengths) = blocks_of(params.period);
        let program = Condensed::new(&model, &weights(params), &workspace, lengths);
        let solver = solver_of(&program, ITERATION_BUDGET)
            .map_err(|e| ParamError::new("algorithm", 2.0, e))?;
        Ok(Derived {
            step: model.hold(params.period),
            q: vec![0.0; program.variables()],
            b: vec![0.0; program.constraints()],
            forecast: vec![[0.0; NW]; program.blocks()],
            shape: forecast::Shape::of(params),
            home_strokes: guard.strokes(&Pose::HOME),
            program,
            solver,
            guard,
            block_samples,
            #[cfg(test)]
            guard_geometry: params.geometry.build()?,
            #[cfg(test)]
            last_slack: 0.0,
        })
    }
}

impl Derived {
    /// The room the guard's followers leave the plan's strokes, from home.
    fn follower_room(&self, followers: &[f64; 3], period: f64) -> FollowerRoom {
        let bound = self.guard.follower_bound(followers, period);
        let home = &self.home_strokes;
        FollowerRoom {
            up: std::array::from_fn(|i| bound.followers[i] + bound.budget - home[i]),
            down: std::array::from_fn(|i| home[i] - bound.followers[i] + bound.budget),
            rate: bound.rate,
        }
    }
}

/// Clarabel for `program` with `budget` iterations per solve (the vectors are the update's).
fn solver_of(program: &Condensed, budget: u32) -> Result<QpSolver, String> {
    QpSolver::new(
        &program.p,
        &vec![0.0; program.variables()],
        &program.a,
        &vec![0.0; program.constraints()],
        &program.cones,
        budget,
    )
}

#[cfg(test)]
impl Derived {
    fn geometry_for_tests(&self) -> Geometry {
        self.guard_geometry
    }
}

/// The strokes' Jacobian at home (central differences of the inverse kinematics) and the
/// room to the limits less [`LINEARISATION_MARGIN`].
fn linearised_workspace(geometry: &Geometry, margin: f64, rate_limit: f64) -> Workspace {
    let home = geometry.strokes(&Pose::HOME);
    let d = 1e-6;
    let mut jacobian = [[0.0; 3]; 3];
    for axis in 0..3 {
        let offset = |sign: f64| {
            let mut p = [0.0; 3];
            p[axis] = sign * d;
            geometry.strokes(&Pose::new(p[0], p[1], p[2]))
        };
        let (plus, minus) = (offset(1.0), offset(-1.0));
        for leg in 0..3 {
            jacobian[leg][axis] = (plus[leg] - minus[leg]) / (2.0 * d);
        }
    }
    let low = margin + LINEARISATION_MARGIN;
    let high = geometry.stroke - margin - LINEARISATION_MARGIN;
    Workspace {
        jacobian,
        room_up: home.map(|s| (high - s).max(0.0)),
        room_down: home.map(|s| (s - low).max(0.0)),
        rate_limit,
    }
}

/// What one FMU step of the planner gives beyond its references.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Samples run.
    pub samples: u64,
    /// The first solve of this run that gave no plan, described (logged once).
    pub first_fallback: Option<String>,
}

/// The predictive planner with its model, program, solver and guard.
pub struct PredictiveCueing {
    state: State,
    derived: Option<Derived>,
    /// The drive's cues ahead, if known, and the clock time of the drive's time 0 (in
    /// process only: not part of the FMU state).
    preview: Option<(Arc<Manoeuvre>, f64)>,
}

impl std::fmt::Debug for PredictiveCueing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PredictiveCueing")
            .field("state", &self.state)
            .field(
                "preview",
                &self.preview.as_ref().map(|p| (p.0.name.clone(), p.1)),
            )
            .finish()
    }
}

impl Clone for PredictiveCueing {
    /// A copy with a solver of its own (built again from the parameters: Clarabel's solver
    /// is not copied, and holds nothing a solve depends on, no warm start).
    fn clone(&self) -> Self {
        PredictiveCueing {
            state: self.state.clone(),
            derived: Derived::new(&self.state.params).ok(),
            preview: self.preview.clone(),
        }
    }
}

impl PartialEq for PredictiveCueing {
    fn eq(&self, other: &Self) -> bool {
        self.state == other.state
    }
}

impl Serialize for PredictiveCueing {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.state.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for PredictiveCueing {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let state = State::deserialize(deserializer)?;
        Ok(PredictiveCueing {
            derived: Derived::new(&state.params).ok(),
            state,
            preview: None,
        })
    }
}

/// No model state or plan of a run goes beyond this (cues are bounded, the organs stable).
const STATE_BOUND: f64 = 1e12;

impl PredictiveCueing {
    pub fn new(params: CueingParams, start_time: f64) -> Result<Self, ParamError> {
        params.validate()?;
        require_finite("startTime", start_time)?;
        let derived = Derived::new(&params)?;
        let home = Pose::HOME;
        let state = State {
            params,
            clock: SampleClock::new(start_time, params.period),
            x: [0.0; NX],
            plan: vec![[0.0; NU]; derived.program.blocks()],
            block: derived.program.blocks(),
            in_block: 0,
            mode: Mode::Home,
            until_replan: 0,
            fallbacks: 0,
            solves: 0,
            iterations: 0,
            last_reference: home,
            history_strokes: derived.guard.strokes(&home),
            followers: derived.guard.strokes(&home),
            head: HeadKinematics::at_rest(home, params.period, params.head_height, params.gravity),
            outputs: CueingOutputs {
                reference: home,
                tilt: [0.0; 2],
                rotation: [0.0; 2],
                heave: 0.0,
                guard_scale: 1.0,
            },
            preview_cursor: 0,
            cue_history: forecast::CueHistory::REST,
        };
        Ok(PredictiveCueing {
            state,
            derived: Some(derived),
            preview: None,
        })
    }

    /// Gives the planner the drive's cues ahead: `preview`'s time 0 is the clock time
    /// `start` (the in-process chain starts the drive after its warm-up).
    pub fn set_preview(&mut self, preview: Option<Arc<Manoeuvre>>, start: f64) {
        self.preview = preview.map(|p| (p, start));
        self.state.preview_cursor = 0;
    }

    /// [`PredictiveCueing::set_preview`] for a planner restored from an FMU state, which
    /// holds where in the preview it looked but not the preview (a constant of the FMU
    /// instance): the cursor is kept, and must point into `preview`.
    pub fn restore_preview(
        &mut self,
        preview: Option<Arc<Manoeuvre>>,
        start: f64,
    ) -> Result<(), String> {
        let cursor = self.state.preview_cursor;
        let samples = preview.as_ref().map_or(0, |p| p.samples.len());
        if cursor != 0 && cursor >= samples {
            return Err(format!(
                "the state looked at sample {cursor} of a preview, which has {samples}"
            ));
        }
        self.preview = preview.map(|p| (p, start));
        Ok(())
    }

    pub fn params(&self) -> &CueingParams {
        &self.state.params
    }

    pub fn outputs(&self) -> &CueingOutputs {
        &self.state.outputs
    }

    pub fn simulator(&self) -> VehicleCues {
        self.state.head.cues_at(&self.state.last_reference)
    }

    /// Solves that gave no plan (each replaced by the fallback), and solves in all.
    pub fn fallbacks(&self) -> u64 {
        self.state.fallbacks
    }

    pub fn solves(&self) -> u64 {
        self.state.solves
    }

    /// The interior-point iterations of the last solve.
    pub fn iterations(&self) -> u32 {
        self.state.iterations
    }

    /// The references' strokes (nominal inverse kinematics), m.
    pub fn strokes(&self) -> [f64; 3] {
        self.state.history_strokes
    }

    /// Whether a decoded planner can run: valid parameters, a model, finite numbers within
    /// what a run produces, and the last reference inside with its strokes.
    pub fn check_consistent(&self) -> Result<(), String> {
        let s = &self.state;
        s.params
            .validate()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        let derived = self
            .derived
            .as_ref()
            .ok_or("its parameters build no planner")?;
        let fresh = SampleClock::new(s.clock.start(), s.params.period);
        if !s.clock.start().is_finite() || !s.clock.has_instants_of(&fresh) {
            return Err("its clock is not the one its parameters give".into());
        }
        let bounded = |x: &f64| x.is_finite() && x.abs() <= STATE_BOUND;
        if !s.x.iter().all(bounded) || !s.plan.iter().flatten().all(bounded) {
            return Err("its model state or plan is not finite or beyond any run's".into());
        }
        if s.plan.len() != derived.program.blocks()
            || s.block > s.plan.len()
            || s.block < s.plan.len() && s.in_block >= derived.block_samples[s.block]
            || s.until_replan > derived.block_samples[0]
        {
            return Err("its plan is not one of its program".into());
        }
        if !s.cue_history.is_plausible() {
            return Err("its cue history is not one a run can hold".into());
        }
        if let Mode::Returning(back) = &s.mode {
            if !back.is_finite() {
                return Err("its return home is not finite".into());
            }
        }
        let p = &s.params;
        if !s.head.is_plausible(p.period, p.head_height, p.gravity) {
            return Err("its head-cue history is not one the planner can hold".into());
        }
        let o = &s.outputs;
        let finite = [
            o.reference.roll,
            o.reference.pitch,
            o.reference.heave,
            o.heave,
            o.guard_scale,
        ]
        .iter()
        .chain(&o.tilt)
        .chain(&o.rotation)
        .all(|x| x.is_finite());
        if !finite {
            return Err("an output is not finite".into());
        }
        if !derived.guard.inside(&s.last_reference)
            || derived.guard.strokes(&s.last_reference) != s.history_strokes
        {
            return Err("its last reference is not inside the workspace with its strokes".into());
        }
        if !derived.guard.followers_valid(&s.followers) {
            return Err("its guard's followers are not strokes".into());
        }
        Ok(())
    }

    /// Runs every sample instant in `[t, t + h)` with `cues` held.
    pub fn do_step(&mut self, t: f64, h: f64, cues: &VehicleCues) -> StepReport {
        let due = self.state.clock.due(t, h);
        let mut report = StepReport {
            samples: due.end - due.start,
            first_fallback: None,
        };
        if let Some(derived) = self.derived.as_mut() {
            if cues.is_finite() {
                for n in due.clone() {
                    let time = self.state.clock.time_of(n);
                    let preview = self.preview.as_ref().map(|(p, start)| (&**p, time - start));
                    let fallback = sample(&mut self.state, derived, preview, time, cues);
                    if let (Some(message), None) = (fallback, &report.first_fallback) {
                        report.first_fallback = Some(message);
                    }
                }
            }
        }
        self.state.clock.advance_to(due.end);
        report
    }
}

/// One sample: re-plan when due, run the plan (or the fallback), guard, remember. The
/// description of the failure if this sample's solve was the run's first to fail.
fn sample(
    s: &mut State,
    d: &mut Derived,
    preview: Option<(&Manoeuvre, f64)>,
    time: f64,
    cues: &VehicleCues,
) -> Option<String> {
    let p = s.params;
    let w = forecast::disturbance(cues, p.gravity);
    let slope = s.cue_history.push(&w, p.period);
    let mut first_failure = None;
    if s.until_replan == 0 {
        s.until_replan = d.block_samples[0];
        // A drive is previewed from its start on (before it, in the chain's warm-up, the
        // platform settles as it would without: a drive known ahead does not move it before
        // the run is measured).
        match preview.filter(|&(_, drive_time)| drive_time >= 0.0) {
            Some((drive, drive_time)) => forecast::previewed(
                drive,
                drive_time,
                p.gravity,
                &d.program.lengths,
                &mut s.preview_cursor,
                &mut d.forecast,
            ),
            None => forecast::extrapolated(
                &w,
                &slope,
                &s.cue_history,
                &d.shape,
                &d.program.lengths,
                &mut d.forecast,
            ),
        }
        let followers = d.follower_room(&s.followers, p.period);
        d.program
            .write(&mut d.q, &mut d.b, &s.x, &d.forecast, &followers);
        s.solves += 1;
        match d.solver.solve(&d.q, &d.b) {
            Ok(z) => {
                #[cfg(test)]
                {
                    d.last_slack = z[d.program.variables() - 1];
                }
                for (k, u) in s.plan.iter_mut().enumerate() {
                    *u = d.program.accelerations(z, k);
                }
                s.block = 0;
                s.in_block = 0;
                s.mode = Mode::Plan;
            }
            Err(failure) => {
                s.fallbacks += 1;
                if s.fallbacks == 1 {
                    first_failure = Some(format!(
                        "predictive cueing: at t = {time} s {failure}; the references follow \
                         the previous plan, then return home, until a solve succeeds (every \
                         such solve is counted in solver_fallbacks)"
                    ));
                }
            }
        }
        s.iterations = d.solver.iterations();
    }
    s.until_replan -= 1;
    // The plan's acceleration now, or the return home.
    if s.mode == Mode::Plan && s.block >= s.plan.len() {
        let from = Pose::new(s.x[ROLL], s.x[PITCH], s.x[HEAVE]);
        let home = d.guard.strokes(&Pose::HOME);
        let now = d.guard.strokes(&s.last_reference);
        let change = (0..3).map(|i| (now[i] - home[i]).abs()).fold(0.0, f64::max);
        // At the rate the platform sustains (the return may be long): the guard's followers
        // never hold it back.
        let rate = d.guard.sustained_rate(p.period);
        s.mode = Mode::Returning(ReturnHome::new(from, change, rate));
    }
    match &mut s.mode {
        Mode::Plan => {
            let u = s.plan[s.block];
            s.x = d.step.step(&s.x, &u, &w);
            s.in_block += 1;
            if s.in_block >= d.block_samples[s.block] {
                s.block += 1;
                s.in_block = 0;
            }
        }
        Mode::Returning(back) => {
            let (pose, rate, acceleration, done) = back.step(p.period);
            s.x = d.step.step(&s.x, &acceleration, &w);
            set_motion(&mut s.x, &pose, rate);
            if done {
                s.mode = Mode::Home;
            }
        }
        Mode::Home => {
            s.x = d.step.step(&s.x, &[0.0; NU], &w);
            set_motion(&mut s.x, &Pose::HOME, [0.0; 3]);
        }
    }
    let wanted = Pose::new(s.x[ROLL], s.x[PITCH], s.x[HEAVE]);
    let before = d.guard.strokes(&s.head.last());
    // What was wanted a sample ago (the guard follows its rate).
    let o = &s.outputs;
    let wanted_before = Pose::new(o.tilt[0], o.tilt[1], o.heave);
    let (reference, strokes, guard_scale) = d.guard.apply(
        wanted,
        &wanted_before,
        &s.last_reference,
        &s.history_strokes,
        &before,
        &mut s.followers,
    );
    if reference != wanted {
        // The model follows what the platform is sent.
        let last = s.last_reference;
        let rate = [
            (reference.pitch - last.pitch) / p.period,
            (reference.roll - last.roll) / p.period,
            (reference.heave - last.heave) / p.period,
        ];
        set_motion(&mut s.x, &reference, rate);
    }
    s.head.push(s.last_reference);
    s.last_reference = reference;
    s.history_strokes = strokes;
    s.outputs = CueingOutputs {
        reference,
        tilt: [wanted.roll, wanted.pitch],
        rotation: [0.0; 2],
        heave: wanted.heave,
        guard_scale,
    };
    first_failure
}

/// Sets the model's poses and rates (`rate` as `[pitch, roll, heave]`).
fn set_motion(x: &mut [f64; NX], pose: &Pose, rate: [f64; 3]) {
    x[PITCH] = pose.pitch;
    x[ROLL] = pose.roll;
    x[HEAVE] = pose.heave;
    x[PITCH + 1] = rate[0];
    x[ROLL + 1] = rate[1];
    x[HEAVE + 1] = rate[2];
}

#[cfg(test)]
mod tests;
