//! The classical washout (Reid & Nahon) for a roll-pitch-heave platform (SPEC §9): from the
//! vehicle's specific force and angular velocity at the driver's head to platform
//! references, on its own sample clock.

use serde::{Deserialize, Serialize};

use super::guard::{Guard, STROKE_ACCELERATION};
use super::head::HeadKinematics;
use super::params::{CueingParams, G};
use super::tilt::{TiltFollower, TiltLimits};
use super::tustin::{Cascade, Continuous};
use crate::control::SampleClock;
use crate::kinematics::{sin_cos, Pose};
use crate::params::{require_finite, ParamError};

/// The vehicle's motion at the driver's head, ISO 8855 vehicle axes (x forward, y left,
/// z up): specific force `a − g` (m/s², `+G` up at rest) and angular velocity (rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleCues {
    pub specific_force: [f64; 3],
    pub angular_velocity: [f64; 3],
}

impl VehicleCues {
    /// A vehicle at rest (or cruising straight at constant speed).
    pub const REST: VehicleCues = VehicleCues {
        specific_force: [0.0, 0.0, G],
        angular_velocity: [0.0; 3],
    };

    pub fn is_finite(&self) -> bool {
        self.specific_force
            .iter()
            .chain(&self.angular_velocity)
            .all(|x| x.is_finite())
    }
}

/// What one sample gives.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CueingOutputs {
    /// The platform references (SPEC §2 frame: x backwards), after the guard.
    pub reference: Pose,
    /// Before the guard: the tilt-coordination and rotational parts of roll and pitch, in
    /// the platform frame, and the heave.
    pub tilt: [f64; 2],
    pub rotation: [f64; 2],
    pub heave: f64,
    /// 1 where the guard passed the reference unchanged, less where it pulled it in.
    pub guard_scale: f64,
}

/// The washout with its filters, followers, guard and clock. Serialized without the guard,
/// which is derived from the parameters and built again when decoded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "Stored", into = "Stored")]
pub struct MotionCueing {
    params: CueingParams,
    clock: SampleClock,
    started: bool,
    tilt_filter: [Cascade; 2],
    rotation_filter: [Cascade; 2],
    heave_filter: Cascade,
    tilt: [TiltFollower; 2],
    /// Roll and pitch of the rotational channel (vehicle axes) and the Euler rates of the
    /// last sample, for the trapezoidal integration.
    rotation: [f64; 2],
    rotation_rate: [f64; 2],
    /// `None` only for decoded parameters that build no guard, which
    /// [`MotionCueing::check_consistent`] refuses.
    guard: Option<Guard>,
    /// `sin(tilt_max)`, the bound of a tilt's sine (derived, like the guard).
    tilt_bound: f64,
    /// The last reference and its strokes, for the guard's rate limit, and the guard's
    /// followers (strokes moving at the sustained rate, see `guard::SUSTAINED_RATE_SHARE`).
    last_reference: Pose,
    history_strokes: [f64; 3],
    followers: [f64; 3],
    /// The two references before the last, for the simulator cues.
    head: HeadKinematics,
    outputs: CueingOutputs,
}

/// [`MotionCueing`] as serialized: every field but the guard.
#[derive(Clone, Serialize, Deserialize)]
struct Stored {
    params: CueingParams,
    clock: SampleClock,
    started: bool,
    tilt_filter: [Cascade; 2],
    rotation_filter: [Cascade; 2],
    heave_filter: Cascade,
    tilt: [TiltFollower; 2],
    rotation: [f64; 2],
    rotation_rate: [f64; 2],
    last_reference: Pose,
    history_strokes: [f64; 3],
    followers: [f64; 3],
    head: HeadKinematics,
    outputs: CueingOutputs,
}

impl From<Stored> for MotionCueing {
    fn from(s: Stored) -> Self {
        MotionCueing {
            guard: MotionCueing::build_guard(&s.params).ok(),
            tilt_bound: libm::sin(s.params.tilt_max),
            params: s.params,
            clock: s.clock,
            started: s.started,
            tilt_filter: s.tilt_filter,
            rotation_filter: s.rotation_filter,
            heave_filter: s.heave_filter,
            tilt: s.tilt,
            rotation: s.rotation,
            rotation_rate: s.rotation_rate,
            last_reference: s.last_reference,
            history_strokes: s.history_strokes,
            followers: s.followers,
            head: s.head,
            outputs: s.outputs,
        }
    }
}

impl From<MotionCueing> for Stored {
    fn from(m: MotionCueing) -> Self {
        Stored {
            params: m.params,
            clock: m.clock,
            started: m.started,
            tilt_filter: m.tilt_filter,
            rotation_filter: m.rotation_filter,
            heave_filter: m.heave_filter,
            tilt: m.tilt,
            rotation: m.rotation,
            rotation_rate: m.rotation_rate,
            last_reference: m.last_reference,
            history_strokes: m.history_strokes,
            followers: m.followers,
            head: m.head,
            outputs: m.outputs,
        }
    }
}

impl MotionCueing {
    pub fn new(params: CueingParams, start_time: f64) -> Result<Self, ParamError> {
        params.validate()?;
        require_finite("startTime", start_time)?;
        let p = &params;
        let low_pass = |_: usize| {
            let w = p.omega_tilt;
            Cascade::tustin(
                &[(
                    Continuous::second_order(0.0, 0.0, w * w, 2.0 * p.zeta_tilt * w, w * w),
                    w,
                )],
                p.period,
            )
        };
        let high_pass = |w: f64| {
            Cascade::tustin(
                &[(
                    Continuous::second_order(1.0, 0.0, 0.0, 2.0 * p.zeta_rotation * w, w * w),
                    w,
                )],
                p.period,
            )
        };
        // Heave from acceleration: s²/(s² + 2ζω s + ω²) · s/(s + ω_b), integrated twice, is
        // s/((s² + 2ζω s + ω²)(s + ω_b)): proper, and zero for a sustained input.
        let (wz, wb) = (p.omega_heave, p.omega_heave_break);
        let heave_filter = Cascade::tustin(
            &[
                (
                    Continuous::second_order(0.0, 0.0, 1.0, 2.0 * p.zeta_heave * wz, wz * wz),
                    wz,
                ),
                (Continuous::first_order(1.0, 0.0, wb), wb),
            ],
            p.period,
        );
        let guard = Self::build_guard(&params)?;
        let home = Pose::HOME;
        let home_strokes = guard.strokes(&home);
        Ok(MotionCueing {
            params,
            clock: SampleClock::new(start_time, params.period),
            started: false,
            tilt_filter: [low_pass(0), low_pass(1)],
            rotation_filter: [high_pass(p.omega_roll), high_pass(p.omega_pitch)],
            heave_filter,
            tilt: [TiltFollower::default(); 2],
            rotation: [0.0; 2],
            rotation_rate: [0.0; 2],
            guard: Some(guard),
            tilt_bound: libm::sin(params.tilt_max),
            last_reference: home,
            history_strokes: home_strokes,
            followers: home_strokes,
            head: HeadKinematics::at_rest(home, params.period, params.head_height, params.gravity),
            outputs: CueingOutputs {
                reference: home,
                tilt: [0.0; 2],
                rotation: [0.0; 2],
                heave: 0.0,
                guard_scale: 1.0,
            },
        })
    }

    fn build_guard(params: &CueingParams) -> Result<Guard, ParamError> {
        Ok(Guard::new(
            params.geometry.build()?,
            params.stroke_margin,
            params.rate_fraction * params.v_max,
            STROKE_ACCELERATION,
            params.period,
            params.guard_knee,
        ))
    }

    /// Checks a washout decoded from serialized bytes: accepted only if running it cannot
    /// panic or output NaN: valid parameters (hence a guard), the clock of its period,
    /// finite filter states, tilts within their limits and the last reference inside the
    /// workspace with its own strokes.
    pub fn check_consistent(&self) -> Result<(), String> {
        self.params
            .validate()
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        let guard = self.guard.as_ref().ok_or("its parameters build no guard")?;
        if !self.clock.start().is_finite() {
            return Err("its clock's start is not finite".into());
        }
        // Everything derived from the parameters must be what they give.
        let fresh = MotionCueing::new(self.params, self.clock.start())
            .map_err(|e| format!("its parameters are invalid: {e}"))?;
        let same_filters = self
            .tilt_filter
            .iter()
            .chain(&self.rotation_filter)
            .chain(std::iter::once(&self.heave_filter))
            .zip(
                fresh
                    .tilt_filter
                    .iter()
                    .chain(&fresh.rotation_filter)
                    .chain(std::iter::once(&fresh.heave_filter)),
            )
            .all(|(a, b)| a.has_coefficients_of(b));
        if !same_filters || !self.clock.has_instants_of(&fresh.clock) {
            return Err("its filters or clock are not those its parameters give".into());
        }
        // Inputs are held within FORCE_BOUND and RATE_BOUND and scaled by at most 10, so
        // no run puts a filter state or rate beyond STATE_BOUND.
        let within = |c: &Cascade| c.is_within(STATE_BOUND);
        let filters_bounded = self.tilt_filter.iter().all(within)
            && self.rotation_filter.iter().all(within)
            && within(&self.heave_filter);
        let numbers_bounded = self
            .rotation
            .iter()
            .chain(&self.rotation_rate)
            .all(|x| x.abs() <= STATE_BOUND);
        if !(filters_bounded && numbers_bounded) {
            return Err("a filter state is beyond what any input can produce".into());
        }
        let limits_held = self.tilt.iter().all(|t| {
            t.angle.abs() <= self.params.tilt_max && t.rate.abs() <= self.params.tilt_rate_max
        });
        if !limits_held {
            return Err("a tilt is beyond its angle or rate limit".into());
        }
        let p = &self.params;
        if !self.head.is_plausible(p.period, p.head_height, p.gravity) {
            return Err("its head-cue history is not one the washout can hold".into());
        }
        let outputs = &self.outputs;
        let finite = [
            outputs.reference.roll,
            outputs.reference.pitch,
            outputs.reference.heave,
            outputs.heave,
            outputs.guard_scale,
        ]
        .iter()
        .chain(&outputs.tilt)
        .chain(&outputs.rotation)
        .all(|x| x.is_finite());
        if !finite {
            return Err("an output is not finite".into());
        }
        if !guard.inside(&self.last_reference)
            || guard.strokes(&self.last_reference) != self.history_strokes
        {
            return Err("its last reference is not inside the workspace with its strokes".into());
        }
        if !guard.followers_valid(&self.followers) {
            return Err("its guard's followers are not strokes".into());
        }
        Ok(())
    }

    pub fn params(&self) -> &CueingParams {
        &self.params
    }

    pub fn outputs(&self) -> &CueingOutputs {
        &self.outputs
    }

    /// The specific force and angular velocity the references give at the driver's head,
    /// in the vehicle axes of the inputs: computed when read (a diagnostic most masters do
    /// not read every step).
    pub fn simulator(&self) -> VehicleCues {
        self.head.cues_at(&self.last_reference)
    }

    /// The references' strokes (nominal inverse kinematics), m.
    pub fn strokes(&self) -> [f64; 3] {
        self.history_strokes
    }

    /// Runs every sample instant in `[t, t + h)` with `cues` held; returns how many ran.
    /// Non-finite cues run nothing (the FMI layer refuses them before).
    pub fn do_step(&mut self, t: f64, h: f64, cues: &VehicleCues) -> u64 {
        let due = self.clock.due(t, h);
        if cues.is_finite() {
            for _ in due.clone() {
                self.sample(cues);
            }
        }
        self.clock.advance_to(due.end);
        due.end - due.start
    }

    /// One sample of the washout.
    fn sample(&mut self, cues: &VehicleCues) {
        let p = self.params;
        // Finite but absurd cues (beyond 100 g or 100 rad/s) would overflow the filters:
        // they are held at those bounds, far beyond anything the tilt, rotation and guard
        // pass anyway.
        let [fx, fy, fz] = cues
            .specific_force
            .map(|f| f.clamp(-FORCE_BOUND, FORCE_BOUND));
        let [wx, wy, _] = cues
            .angular_velocity
            .map(|w| w.clamp(-RATE_BOUND, RATE_BOUND));
        let scaled_f = [p.k_f * fx, p.k_f * fy];
        let vertical = p.k_z * (fz - p.gravity);
        let scaled_w = [p.k_omega * wx, p.k_omega * wy];
        if !self.started {
            // Start at the steady state of the first input: no start transient.
            for axis in 0..2 {
                self.tilt_filter[axis].settle(scaled_f[axis]);
                self.rotation_filter[axis].settle(scaled_w[axis]);
            }
            self.heave_filter.settle(vertical);
            let target = tilt_targets(
                p.gravity,
                [
                    self.tilt_filter[0].step(scaled_f[0]),
                    self.tilt_filter[1].step(scaled_f[1]),
                ],
                self.tilt_bound,
            );
            self.tilt = [TiltFollower::at(target[0]), TiltFollower::at(target[1])];
            self.started = true;
        }
        let low = [
            self.tilt_filter[0].step(scaled_f[0]),
            self.tilt_filter[1].step(scaled_f[1]),
        ];
        let target = tilt_targets(p.gravity, low, self.tilt_bound);
        let limits = TiltLimits {
            rate_max: p.tilt_rate_max,
            acceleration_max: p.tilt_acceleration_max,
            follow: TILT_FOLLOW,
            angle_max: p.tilt_max,
        };
        // Vehicle axes: [pitch (nose down +), roll (right side down +)].
        let pitch_tilt = self.tilt[0].step(target[0], &limits, p.period);
        let roll_tilt = self.tilt[1].step(target[1], &limits, p.period);

        // Rotation: high-passed body rates as Euler rates, integrated by the trapezoidal
        // rule (Tustin's integrator).
        let high = [
            self.rotation_filter[0].step(scaled_w[0]),
            self.rotation_filter[1].step(scaled_w[1]),
        ];
        // The angles stay within ±ROTATION_BOUND, far beyond the platform's reach (the guard
        // scales them back long before), so that neither the Euler conversion's 1/cos nor
        // the integral can overflow whatever the gains and inputs.
        let roll_total = (roll_tilt + self.rotation[0]).clamp(-ROTATION_BOUND, ROTATION_BOUND);
        let (_, cos_roll) = sin_cos(roll_total);
        let euler = [high[0], high[1] / cos_roll];
        for ((angle, rate), last) in self.rotation.iter_mut().zip(euler).zip(self.rotation_rate) {
            *angle =
                (*angle + 0.5 * p.period * (rate + last)).clamp(-ROTATION_BOUND, ROTATION_BOUND);
        }
        self.rotation_rate = euler;

        let heave = self.heave_filter.step(vertical);
        // Vehicle axes to the platform's (x backwards, y right): roll and pitch change sign.
        let wanted = Pose::new(
            -(roll_tilt + self.rotation[0]),
            -(pitch_tilt + self.rotation[1]),
            heave,
        );
        let guard = match &self.guard {
            Some(guard) => guard,
            None => return,
        };
        let before = guard.strokes(&self.head.last());
        // What was wanted a sample ago, from its outputs (the guard follows its rate).
        let o = &self.outputs;
        let wanted_before = Pose::new(
            o.tilt[0] + o.rotation[0],
            o.tilt[1] + o.rotation[1],
            o.heave,
        );
        let (reference, strokes, guard_scale) = guard.apply(
            wanted,
            &wanted_before,
            &self.last_reference,
            &self.history_strokes,
            &before,
            &mut self.followers,
        );
        self.head.push(self.last_reference);
        self.last_reference = reference;
        self.history_strokes = strokes;
        self.outputs = CueingOutputs {
            reference,
            tilt: [-roll_tilt, -pitch_tilt],
            rotation: [-self.rotation[0], -self.rotation[1]],
            heave,
            guard_scale,
        };
    }
}

/// No filter state or rate of a run exceeds this: bounded inputs (10 · 1e3) through stable
/// filters stay orders of magnitude below it; a decoded state beyond it is refused.
const STATE_BOUND: f64 = 1e12;

/// The rotational channel's angles stay within this, rad.
const ROTATION_BOUND: f64 = std::f64::consts::FRAC_PI_4;

/// The cues the washout takes, m/s² and rad/s (larger ones are held at these).
pub const FORCE_BOUND: f64 = 1e3;
pub const RATE_BOUND: f64 = 1e2;

/// How fast a tilt follows its target near it, 1/s (far from it the rate limit rules).
const TILT_FOLLOW: f64 = 5.0;

/// The tilt angles (vehicle axes: pitch nose down, roll right side down) that turn gravity
/// into the low-passed specific force: `f_x = −g sin(pitch)`, `f_y = g cos(pitch) sin(roll)`,
/// each within `±limit`.
fn tilt_targets(g: f64, low_passed: [f64; 2], bound: f64) -> [f64; 2] {
    let sin_pitch = (-low_passed[0] / g).clamp(-bound, bound);
    let pitch = libm::asin(sin_pitch);
    // cos(asin x) = √(1 − x²), IEEE-exact on every platform (and no transcendental call).
    let roll_argument = low_passed[1] / (g * (1.0 - sin_pitch * sin_pitch).sqrt());
    let roll = libm::asin(roll_argument.clamp(-bound, bound));
    [pitch, roll]
}
