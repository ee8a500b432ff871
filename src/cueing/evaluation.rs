//! A manoeuvre through the whole chain, in process: the vehicle's cues (from an external
//! vehicle model, recorded) → the washout → the closed loop of plant and controller at 1 ms
//! (what `MotionSystem` computes) → the cues the platform's true motion gives at the head,
//! measured against the vehicle's through the vestibular models (SPEC §9).

use serde::Serialize;

use super::head::HeadKinematics;
use super::metrics::{perceived, AxisCueing, FALSE_CUE_FORCE, FALSE_CUE_RATE};

/// The perception thresholds of the axes of [`super::metrics::AXES`].
pub const THRESHOLDS: [f64; 5] = [
    FALSE_CUE_FORCE,
    FALSE_CUE_FORCE,
    FALSE_CUE_FORCE,
    FALSE_CUE_RATE,
    FALSE_CUE_RATE,
];
use super::algorithm::Cueing;
use super::params::CueingParams;
use super::washout::VehicleCues;
use crate::closed_loop::ClosedLoop;
use crate::control::{CascadeParams, FineInterpolator};
use crate::plant::PlantParams;

/// Leg speeds are judged over this many samples either side (see
/// [`ManoeuvreMetrics::leg_speed_violations`]).
pub const SPEED_HALF_SPAN: usize = 5;

/// A recorded vehicle manoeuvre: cues at increasing times (s), each held until the next.
#[derive(Clone, Debug, PartialEq)]
pub struct Manoeuvre {
    pub name: String,
    pub samples: Vec<(f64, VehicleCues)>,
}

impl Manoeuvre {
    /// The cue in force at `t`: the last sample at or before it (the first before the first).
    pub(crate) fn at(&self, t: f64, cursor: &mut usize) -> VehicleCues {
        while *cursor + 1 < self.samples.len() && self.samples[*cursor + 1].0 <= t + 1e-12 {
            *cursor += 1;
        }
        self.samples.get(*cursor).map_or(VehicleCues::REST, |s| s.1)
    }

    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.0)
    }
}

/// What a manoeuvre gives on the simulator, and without motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ManoeuvreMetrics {
    pub name: String,
    pub duration: f64,
    /// Per axis of [`super::metrics::AXES`], with the platform moving as cued.
    pub cueing: Vec<AxisCueing>,
    /// The same with the platform at rest at home ("no motion"), what the cueing is
    /// measured against.
    pub no_motion: Vec<AxisCueing>,
    /// The largest stroke excursion from home over the legs, m, and as a fraction of the
    /// distance from home to the nearer end stop.
    pub peak_stroke_used: f64,
    pub peak_stroke_fraction: f64,
    /// The largest heave excursion of the platform's true pose from where the run starts, m:
    /// how much of the heave the washout uses.
    pub peak_heave_used: f64,
    /// Time the workspace guard scaled the references back, s, and its share of the run.
    pub guard_active_time: f64,
    pub guard_active_fraction: f64,
    /// Samples at which a piston touched an end stop (must be 0).
    pub end_stop_contacts: u32,
    /// Samples (per leg) at which a true stroke was within the cueing's `stroke_margin` of an
    /// end stop, and at which a true leg speed exceeded `rate_fraction · v_max` (must be 0:
    /// the workspace the cueing promises, through the platform). Speeds are central
    /// differences over ±[`SPEED_HALF_SPAN`] samples, as the bound's verification judges
    /// them (python/platform_cosim/cueing/optimal/verify.py).
    pub stroke_margin_violations: u64,
    pub leg_speed_violations: u64,
    /// Predictive cueing: re-plans whose solve gave no plan (the fallback ran); 0 for the
    /// washout.
    pub solver_fallbacks: u64,
}

impl ManoeuvreMetrics {
    /// The summed RMS perceived error over the axes, with motion and without, each axis
    /// in units of its perception threshold (0.1 m/s², 3°/s: the false-cue thresholds), so
    /// that specific force and rotation weigh alike.
    pub fn summed_error(&self) -> (f64, f64) {
        let sum = |axes: &[AxisCueing]| {
            axes.iter()
                .zip(THRESHOLDS)
                .map(|(a, threshold)| a.rms_perceived_error / threshold)
                .sum()
        };
        (sum(&self.cueing), sum(&self.no_motion))
    }
}

/// The chain's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain {
    pub cueing: CueingParams,
    pub plant: PlantParams,
    pub controller: CascadeParams,
    /// Seconds run with the manoeuvre's first cue before it is recorded: the plant starts
    /// at its initial strokes, which are not the as-built home, and settles there first (the
    /// FMU chain does the same).
    pub warmup: f64,
}

/// The warm-up of the FMU chain (`python/platform_cosim/cueing/chain.py`), s.
pub const WARMUP: f64 = 3.0;

/// The cues at the driver's head of "no motion" for a manoeuvre (see [`held_at_home`]):
/// what [`evaluate`] measures the cueing against. They depend on the plant, the controller,
/// the warm-up and the washout's period, head height and gravity, not on its gains, so a
/// search over the gains computes them once per manoeuvre ([`NoMotion::fits`]) and passes
/// them to [`evaluate_against`].
#[derive(Clone, Debug, PartialEq)]
pub struct NoMotion {
    chain: Chain,
    steps: u64,
    cues: Vec<VehicleCues>,
}

impl NoMotion {
    /// No motion for `manoeuvre` on `chain`.
    pub fn of(manoeuvre: &Manoeuvre, chain: &Chain) -> Result<Self, String> {
        let steps = steps_of(manoeuvre, chain);
        Ok(Self {
            chain: *chain,
            steps,
            cues: held_at_home(chain, steps)?,
        })
    }

    /// Whether these cues are those of no motion for `manoeuvre` on `chain`: everything
    /// they depend on is the same.
    pub fn fits(&self, manoeuvre: &Manoeuvre, chain: &Chain) -> bool {
        let (a, b) = (&self.chain, chain);
        self.steps == steps_of(manoeuvre, chain)
            && a.plant == b.plant
            && a.controller == b.controller
            && a.warmup == b.warmup
            && a.cueing.period == b.cueing.period
            && a.cueing.head_height == b.cueing.head_height
            && a.cueing.gravity == b.cueing.gravity
    }
}

fn steps_of(manoeuvre: &Manoeuvre, chain: &Chain) -> u64 {
    (manoeuvre.duration() / chain.cueing.period).floor() as u64
}

/// "No motion": the platform held at home by its controller (references 0) for `steps`
/// samples, as the driver feels it. As built it rests slightly tilted and the controller
/// levels it: both runs share that, so it is not charged to the cueing.
fn held_at_home(chain: &Chain, steps: u64) -> Result<Vec<VehicleCues>, String> {
    let period = chain.cueing.period;
    let mut platform =
        ClosedLoop::new(chain.plant, chain.controller, period).map_err(|e| e.to_string())?;
    for _ in 0..(chain.warmup / period).round() as u64 {
        platform
            .step(crate::kinematics::Pose::HOME)
            .map_err(|e| e.to_string())?;
    }
    let start = platform.plant().outputs().true_pose;
    let mut head = HeadKinematics::at_rest(
        start,
        period,
        chain.cueing.head_height,
        chain.cueing.gravity,
    );
    (0..steps)
        .map(|k| {
            platform
                .step(crate::kinematics::Pose::HOME)
                .map_err(|e| format!("no motion, sample {k}: {e}"))?;
            Ok(head.next(&platform.plant().outputs().true_pose))
        })
        .collect()
}

/// Runs `manoeuvre` through the chain at the washout's period.
pub fn evaluate(manoeuvre: &Manoeuvre, chain: &Chain) -> Result<ManoeuvreMetrics, String> {
    evaluate_against(manoeuvre, chain, &NoMotion::of(manoeuvre, chain)?)
}

/// [`evaluate`] with no motion's cues computed already (by [`NoMotion::of`] on a chain that
/// [`NoMotion::fits`] this one); the same metrics, bit for bit, without running no motion
/// again. Cues that do not fit are an error.
pub fn evaluate_against(
    manoeuvre: &Manoeuvre,
    chain: &Chain,
    no_motion: &NoMotion,
) -> Result<ManoeuvreMetrics, String> {
    if !no_motion.fits(manoeuvre, chain) {
        return Err(format!(
            "{}: the no-motion cues given are of another chain or manoeuvre",
            manoeuvre.name
        ));
    }
    evaluate_with(manoeuvre, chain, no_motion, false)
}

/// [`evaluate_against`], the predictive planner given the drive ahead as its preview when
/// `preview` (a scripted or recorded drive; the washout ignores it).
pub fn evaluate_with(
    manoeuvre: &Manoeuvre,
    chain: &Chain,
    no_motion: &NoMotion,
    preview: bool,
) -> Result<ManoeuvreMetrics, String> {
    evaluate_master_chained(manoeuvre, chain, no_motion, preview, 1)
}

/// [`evaluate_with`] with the references reaching the platform once every `master_samples`
/// samples, as when `MotionCueing.fmu` and `MotionSystem.fmu` are chained by a master whose
/// step is that many cueing periods (see [`run`]); 1 is the chain at the cueing's period,
/// what `CueingChain.fmu` computes at any master step. Scored at every sample, as the chain
/// at 1 ms.
pub fn evaluate_master_chained(
    manoeuvre: &Manoeuvre,
    chain: &Chain,
    no_motion: &NoMotion,
    preview: bool,
    master_samples: u64,
) -> Result<ManoeuvreMetrics, String> {
    if !no_motion.fits(manoeuvre, chain) {
        return Err(format!(
            "{}: the no-motion cues given are of another chain or manoeuvre",
            manoeuvre.name
        ));
    }
    let period = chain.cueing.period;
    let run = run(manoeuvre, chain, preview, master_samples)?;
    let steps = run.vehicle.len() as u64;
    let at_home = &no_motion.cues;
    let duration = steps as f64 * period;
    Ok(ManoeuvreMetrics {
        name: manoeuvre.name.clone(),
        duration,
        cueing: perceived(&run.vehicle, &run.simulator, period, chain.cueing.gravity),
        no_motion: perceived(&run.vehicle, at_home, period, chain.cueing.gravity),
        peak_stroke_used: run.peak_stroke,
        peak_stroke_fraction: run.peak_stroke / run.reach,
        peak_heave_used: run.peak_heave,
        guard_active_time: run.guard_samples as f64 * period,
        guard_active_fraction: run.guard_samples as f64 / steps.max(1) as f64,
        end_stop_contacts: run.contacts,
        stroke_margin_violations: run.margin_violations,
        leg_speed_violations: run.speed_violations,
        solver_fallbacks: run.solver_fallbacks,
    })
}

/// A manoeuvre through the chain, sample by sample (after the warm-up).
pub(crate) struct ChainRun {
    pub vehicle: Vec<VehicleCues>,
    pub simulator: Vec<VehicleCues>,
    /// The platform's true pose after every sample, warm-up included (what the composed
    /// FMU's tests compare with the FMUs, `src/fmus/cueing_chain_fmu.rs`).
    #[cfg_attr(not(test), allow(dead_code))]
    pub poses: Vec<crate::kinematics::Pose>,
    peak_stroke: f64,
    reach: f64,
    peak_heave: f64,
    guard_samples: u64,
    contacts: u32,
    margin_violations: u64,
    speed_violations: u64,
    solver_fallbacks: u64,
}

/// Runs `manoeuvre` through the chain at the cueing's period, the references reaching the
/// platform every `master_samples` samples: a master's Gauss-Seidel step of that many
/// periods, the cueing first (it runs the step's samples with the cue at the step's start and
/// gives the references at the step's end), then MotionSystem over the same step with those
/// references held (in `cascade_ff` moved towards across the step, as MotionSystem does, see
/// [`FineInterpolator`]). With 1, the chain at the cueing's period, one sample at a time.
pub(crate) fn run(
    manoeuvre: &Manoeuvre,
    chain: &Chain,
    preview: bool,
    master_samples: u64,
) -> Result<ChainRun, String> {
    if master_samples == 0 {
        return Err("a master step of 0 samples".into());
    }
    let period = chain.cueing.period;
    let mut cueing = Cueing::new(chain.cueing, 0.0).map_err(|e| e.to_string())?;
    let mut platform =
        ClosedLoop::new(chain.plant, chain.controller, period).map_err(|e| e.to_string())?;
    let steps = (manoeuvre.duration() / period).floor() as u64;
    let warmup = (chain.warmup / period).round() as u64;
    if preview {
        cueing.set_preview(
            Some(std::sync::Arc::new(manoeuvre.clone())),
            warmup as f64 * period,
        );
    }
    let interpolates = chain.controller.mode.interpolates_held_reference();
    let mut hold = FineInterpolator::default();
    let mut held = crate::kinematics::Pose::HOME;
    let first = manoeuvre.samples.first().map_or(VehicleCues::REST, |s| s.1);
    let mut poses = Vec::with_capacity((warmup + steps) as usize);
    let (mut vehicle, mut simulator) = (Vec::new(), Vec::new());
    let (mut peak, mut guard_samples, mut contacts) = (0.0f64, 0u64, 0u32);
    let mut peak_heave = 0.0f64;
    let (margin, speed_limit) = (
        chain.cueing.stroke_margin,
        chain.cueing.rate_fraction * chain.cueing.v_max,
    );
    let (mut margin_violations, mut speed_violations) = (0u64, 0u64);
    // The last 2·SPEED_HALF_SPAN + 1 true strokes, oldest first once full.
    let span = 2 * SPEED_HALF_SPAN;
    let mut recent: std::collections::VecDeque<[f64; 3]> =
        std::collections::VecDeque::with_capacity(span + 1);
    let mut cursor = 0;
    let mut head = None;
    let mut start_pose = crate::kinematics::Pose::HOME;
    let stroke = chain.plant.geometry.stroke;
    let home = chain.plant.geometry.home_stroke;
    let reach = home.min(stroke - home);
    for k in 0..warmup + steps {
        if k == warmup {
            start_pose = platform.plant().outputs().true_pose;
            head = Some(HeadKinematics::at_rest(
                start_pose,
                period,
                chain.cueing.head_height,
                chain.cueing.gravity,
            ));
        }
        let recorded = k >= warmup;
        if k % master_samples == 0 || k == warmup {
            // A master step begins: the cueing runs its samples with the cue at its start.
            let end = if k < warmup { warmup } else { warmup + steps };
            let samples = master_samples.min(end - k);
            let cue = if recorded {
                manoeuvre.at((k - warmup) as f64 * period, &mut cursor)
            } else {
                first
            };
            for j in 0..samples {
                cueing.do_step((k + j) as f64 * period, period, &cue);
                if recorded && cueing.outputs().guard_scale < 1.0 {
                    guard_samples += 1;
                }
                if recorded {
                    vehicle.push(cue);
                }
            }
            held = cueing.outputs().reference;
            hold.begin(samples);
        }
        let taken = if interpolates && master_samples > 1 {
            hold.next(&held)
        } else {
            held
        };
        platform.step(taken).map_err(|e| {
            if recorded {
                format!("t = {} s: {e}", (k - warmup) as f64 * period)
            } else {
                format!("warm-up, t = {} s: {e}", k as f64 * period)
            }
        })?;
        let plant = platform.plant().outputs();
        poses.push(plant.true_pose);
        if let Some(head) = head.as_mut() {
            let strokes = plant.true_strokes;
            for s in strokes {
                peak = peak.max((s - home).abs());
                if s <= 1e-9 || s >= stroke - 1e-9 {
                    contacts += 1;
                }
                if s < margin || s > stroke - margin {
                    margin_violations += 1;
                }
            }
            if recent.len() > span {
                recent.pop_front();
            }
            recent.push_back(strokes);
            if recent.len() > span {
                for (now, before) in recent[span].iter().zip(&recent[0]) {
                    if (now - before).abs() / (span as f64 * period) > speed_limit {
                        speed_violations += 1;
                    }
                }
            }
            peak_heave = peak_heave.max((plant.true_pose.heave - start_pose.heave).abs());
            simulator.push(head.next(&plant.true_pose));
        }
    }
    Ok(ChainRun {
        vehicle,
        simulator,
        poses,
        peak_stroke: peak,
        reach,
        peak_heave,
        guard_samples,
        contacts,
        margin_violations,
        speed_violations,
        solver_fallbacks: cueing.solver_fallbacks(),
    })
}

/// The columns of a vehicle-cue CSV file, in this order (SI units, ISO 8855 axes).
pub const VEHICLE_CSV_HEADER: &str = "time,f_x,f_y,f_z,omega_x,omega_y,omega_z";

impl Manoeuvre {
    /// Reads a manoeuvre written as [`VEHICLE_CSV_HEADER`] rows. The error names the line
    /// and what is wrong with it.
    pub fn from_csv(name: &str, text: &str) -> Result<Manoeuvre, String> {
        let mut lines = text.lines().enumerate();
        let header = lines.next().map(|(_, l)| l.trim()).unwrap_or_default();
        if header != VEHICLE_CSV_HEADER {
            return Err(format!(
                "line 1: the header is '{header}', not '{VEHICLE_CSV_HEADER}'"
            ));
        }
        let mut samples: Vec<(f64, VehicleCues)> = Vec::new();
        for (index, line) in lines {
            let line_number = index + 1;
            if line.trim().is_empty() {
                continue;
            }
            let values: Result<Vec<f64>, _> =
                line.split(',').map(|v| v.trim().parse::<f64>()).collect();
            let values = values.map_err(|e| format!("line {line_number}: {e}"))?;
            let [t, fx, fy, fz, wx, wy, wz] = values[..] else {
                return Err(format!(
                    "line {line_number}: {} values, not 7",
                    values.len()
                ));
            };
            if !values.iter().all(|v| v.is_finite()) {
                return Err(format!("line {line_number}: a value is not finite"));
            }
            if samples.last().is_some_and(|(last, _)| t <= *last) {
                return Err(format!("line {line_number}: time {t} does not increase"));
            }
            samples.push((
                t,
                VehicleCues {
                    specific_force: [fx, fy, fz],
                    angular_velocity: [wx, wy, wz],
                },
            ));
        }
        if samples.len() < 2 {
            return Err("fewer than two samples".into());
        }
        Ok(Manoeuvre {
            name: name.to_owned(),
            samples,
        })
    }
}
