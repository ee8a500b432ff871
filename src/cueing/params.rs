//! The motion-cueing parameters (SPEC §9), their defaults and their validation.

use serde::{Deserialize, Serialize};

use crate::kinematics::GeometryParams;
use crate::params::{ParamError, Range};

/// Standard gravity, m/s²: the specific force of a vehicle at rest is `+G` up.
pub const G: f64 = 9.80665;

/// The range of `T_cueing`, s.
pub const RANGE_PERIOD: (f64, f64) = (1e-5, 0.1);
/// The highest filter frequency a user may choose, rad/s (and at most half Nyquist).
pub const RANGE_FREQUENCY: f64 = 1e5;

/// Which cueing algorithm turns the vehicle's cues into references (issue 22).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algorithm {
    /// The classical washout (Reid & Nahon).
    Classical,
    /// Predictive: a model-predictive planner against the driver's perception, with the
    /// workspace as hard constraints (src/cueing/predictive/). The default since it cues
    /// every manoeuvre better than the washout, with and without preview, and its steps
    /// allocate nothing after initialisation (issue 22).
    #[default]
    Predictive,
}

impl Algorithm {
    /// The FMI Integer's values, `[min, max]`.
    pub const FMI_RANGE: (i32, i32) = (1, 2);

    pub fn to_fmi(self) -> i32 {
        match self {
            Algorithm::Classical => 1,
            Algorithm::Predictive => 2,
        }
    }

    pub fn from_fmi(value: i32) -> Option<Algorithm> {
        match value {
            1 => Some(Algorithm::Classical),
            2 => Some(Algorithm::Predictive),
            _ => None,
        }
    }
}

/// Every gain, frequency and limit of the washout, SI units (angles in rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CueingParams {
    /// The algorithm (the washout's parameters below serve the classical one; the guard's,
    /// the period, head height and gravity both).
    pub algorithm: Algorithm,
    /// Predictive: the base time constant, s, with which the planner expects the vehicle's
    /// cue now to decay to rest when it has no preview of the drive: for f_x, and for f_z
    /// (road inputs are short: a bump's cue is over in a few tenths of a second); f_y's and
    /// the rates' are `forecast_decay_lateral` and `forecast_decay_rate` (see
    /// src/cueing/predictive/forecast.rs).
    pub forecast_decay: f64,
    pub forecast_decay_heave: f64,
    /// Predictive: the weights that pull the plan home (washout), per rad² of roll and pitch
    /// and per m² of heave per second, beside the perceived errors' (1 per threshold² per s).
    pub washout_tilt: f64,
    pub washout_heave: f64,
    /// Predictive: the weights on the planned accelerations, per (rad/s²)² of roll and pitch
    /// and per (m/s²)² of heave per second, on the same scale: they decide how hard the plan
    /// tilts for a cue it expects to pass (measured: issue 22's tuning, docs/cueing-tuning.md).
    pub smoothing_tilt: f64,
    pub smoothing_heave: f64,
    /// Predictive, without preview: the base decay of f_y and of the rates, s.
    pub forecast_decay_lateral: f64,
    pub forecast_decay_rate: f64,
    /// Predictive, without preview: how the decay grows with the time `a` the cue has kept
    /// its sign above its perception threshold, `T = min(T₀ + γ·a³, 3 s)`, γ in s per s³ (1/s²):
    /// for f_x, and for f_y and the rates (a cue held is expected to last).
    pub forecast_growth: f64,
    pub forecast_growth_lateral: f64,
    /// Predictive, without preview: the share of f_x's and f_y's rate now that the planner
    /// carries forward, and the time constant, s, with which that trend fades (a reversal
    /// seen coming).
    pub forecast_trend: f64,
    pub forecast_trend_decay: f64,
    /// Scale of the longitudinal and lateral specific force.
    pub k_f: f64,
    /// Scale of the vertical specific force (heave channel).
    pub k_z: f64,
    /// Scale of the roll and pitch rates.
    pub k_omega: f64,
    /// Tilt-coordination low-pass: natural frequency, rad/s, and damping.
    pub omega_tilt: f64,
    pub zeta_tilt: f64,
    /// Tilt rate limit, rad/s (below the perception threshold of rotation).
    pub tilt_rate_max: f64,
    /// Tilt acceleration limit, rad/s², so that the rate limit does not jerk.
    pub tilt_acceleration_max: f64,
    /// Tilt angle limit, rad.
    pub tilt_max: f64,
    /// Rotation high-pass: natural frequencies of roll and pitch, rad/s, and damping.
    pub omega_roll: f64,
    pub omega_pitch: f64,
    pub zeta_rotation: f64,
    /// Heave high-pass: second-order natural frequency and damping, and the first-order
    /// break frequency that makes the heave return home after a sustained input, rad/s.
    pub omega_heave: f64,
    pub zeta_heave: f64,
    pub omega_heave_break: f64,
    /// Sample period of the washout's own clock, s.
    pub period: f64,
    /// The nominal geometry whose workspace the references stay in.
    pub geometry: GeometryParams,
    /// Strokes stay within `[margin, stroke − margin]`, m.
    pub stroke_margin: f64,
    /// Stroke rates stay within `rate_fraction · v_max`.
    pub v_max: f64,
    pub rate_fraction: f64,
    /// Where the guard starts scaling back: the fraction of the distance to the workspace
    /// boundary (along the ray from home) that passes unchanged.
    pub guard_knee: f64,
    /// Height of the driver's head above the platform centre, along z', m: where the
    /// simulator cues are computed.
    pub head_height: f64,
    /// The gravity the vehicle model's specific force includes, m/s²: a vehicle at rest
    /// reads `f_z = gravity`. Set it to the vehicle model's value (9.81 in many) so that the
    /// washout sees no vertical input at rest.
    pub gravity: f64,
}

/// The defaults are the literature's starting values (SPEC §9) tuned for SIMPRO's workspace
/// on the four manoeuvres of the vehicle model by the Nelder–Mead search `platform cueing
/// --tune` had then (see `docs/motion-cueing.md`; since issue 20 the search is the campaign
/// `campaigns/cueing_tuning.toml`, CMA-ES on the same objective, `docs/cueing-tuning.md`),
/// first for issue 11, then again for issue 18 once `cascade_ff` moved the platform's axes
/// independently (a heave no longer pitches it), starting from issue 11's values
/// ([`CueingParams::issue_11`]) and rounded to four significant digits: 1600 evaluations from
/// issue 11's values on the four manoeuvres. A faster and larger tilt than the literature's 3°/s and
/// 10° (5.3°/s, 19.9°: the canal model charges for the rotation it lets the driver feel, and
/// still prefers it), full rotation with a slow roll washout (0.2 rad/s, the bound: the
/// vehicle body's own roll in a turn, 3.6° in the step steer, is on the side of the tilt, so
/// the driver is given it), and a heave channel that cues the bump (`k_z` 0.76, 1.44 rad/s,
/// ζ 0.5, break 0.61 rad/s). Re-tuned in session 28 (issue 22, item 6) by the same campaign
/// from the values of issue 18, once the workspace guard limited the references' stroke
/// acceleration: with issue 18's values the guard shaped 18 % of the step steer against the
/// objective's 5 % budget (objective 1.3108); these (1607 evaluations, σ 0.01, rounded to four
/// digits) bring it to 4.8 % (objective 0.8178) for a bump cued slightly worse (summed ratio
/// 0.484 → 0.497, step steer 0.5450 → 0.5461, braking and lane change unchanged; the
/// knobs that moved most: `omega_heave_break` 0.533 → 0.612, `omega_pitch` 0.913 → 0.837).
impl Default for CueingParams {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Predictive,
            k_f: 0.6204,
            k_z: 0.7632,
            k_omega: 1.0,
            omega_tilt: 7.978,
            zeta_tilt: 1.0,
            tilt_rate_max: 0.09316,
            tilt_acceleration_max: 0.6976,
            tilt_max: 0.3473,
            omega_roll: 0.2,
            omega_pitch: 0.8366,
            zeta_rotation: 1.0,
            omega_heave: 1.435,
            zeta_heave: 0.5,
            omega_heave_break: 0.6120,
            // Predictive cueing's, tuned by `campaigns/predictive_tuning.toml` over all twelve
            // knobs (issue 22, item 6; session 28, docs/cueing-tuning.md): the mean ratio over
            // the four manoeuvres without preview, each held to the washout's, 100 evaluations
            // from session 27's values (a scan for the forecast's, the earlier campaign for the
            // rest); shipped is the best evaluated point that meets every no-preview target of
            // issue 22 (the campaign's own best gave up the step steer's, 0.427 > 0.4096),
            // rounded to four digits. Against session 27's values without preview: braking
            // 0.403 → 0.387, lane change 0.794 → 0.742, step steer 0.391 → 0.400, bump 0.364 →
            // 0.341; with preview no manoeuvre worse (the bump 0.217 → 0.208). What moved: a
            // longer f_x decay growing faster with the cue's age, a shorter f_y decay growing
            // more slowly, more of the trend carried forward, a tilt-acceleration weight twice
            // session 27's.
            forecast_decay: 0.8374,
            forecast_decay_heave: 0.006334,
            washout_tilt: 13.66,
            washout_heave: 2.361,
            smoothing_heave: 0.002666,
            smoothing_tilt: 0.006464,
            forecast_decay_lateral: 0.2786,
            // At its lower bound (0.02 s), as in the five best points that meet the targets: the
            // roll and pitch rates are expected to be gone within two re-plans.
            forecast_decay_rate: 0.02,
            forecast_growth: 3.435,
            forecast_growth_lateral: 0.1948,
            forecast_trend: 0.6724,
            forecast_trend_decay: 0.2761,
            ..Self::issue_11()
        }
    }
}

impl CueingParams {
    /// The defaults of issue 11 (tuned when a fast heave still pitched the platform, so
    /// almost without heave): where issue 18's tuning started, and what its figures are
    /// compared with.
    pub fn issue_11() -> CueingParams {
        CueingParams {
            algorithm: Algorithm::Classical,
            // Predictive cueing's first, hand-set values (issue 22, before its tuning; the
            // shipped defaults override them): a longer decay cues the braking and the step
            // steer better and the lane change worse (0.3 s balanced them); a bump is over at
            // once (0.02 s), and a light heave washout (3) leaves it its cue; the acceleration
            // weights were the planner's fixed 0.01.
            forecast_decay: 0.3,
            forecast_decay_heave: 0.02,
            washout_tilt: 10.0,
            washout_heave: 3.0,
            smoothing_tilt: 0.01,
            smoothing_heave: 0.01,
            // The forecast of then: every axis but f_z decaying with forecast_decay, no
            // growth, no trend.
            forecast_decay_lateral: 0.3,
            forecast_decay_rate: 0.3,
            forecast_growth: 0.0,
            forecast_growth_lateral: 0.0,
            forecast_trend: 0.0,
            forecast_trend_decay: 0.2,
            k_f: 0.62,
            k_z: 0.005,
            k_omega: 1.0,
            omega_tilt: 8.0,
            zeta_tilt: 1.0,
            tilt_rate_max: 0.0834,
            tilt_acceleration_max: 0.698,
            tilt_max: 0.337,
            omega_roll: 1.0,
            omega_pitch: 0.8,
            zeta_rotation: 1.0,
            omega_heave: 10.0,
            zeta_heave: 1.0,
            omega_heave_break: 1.0,
            period: 1e-3,
            geometry: GeometryParams::nominal(),
            stroke_margin: 0.01,
            v_max: 0.6,
            rate_fraction: 0.8,
            guard_knee: 0.7,
            head_height: 0.6,
            gravity: G,
        }
    }

    // The range of each parameter, as `validate` checks it and the FMU declares it (min/max).
    /// Why a frequency above half the Nyquist frequency of `T_cueing` is refused, as the
    /// message says it (the documentation's rule for every `omega_*` matches it).
    pub const BELOW_NYQUIST: &'static str = "at most half the Nyquist frequency of T_cueing";
    /// Why a `stroke_margin` that leaves no room for the home stroke is refused.
    pub const HOME_INSIDE_MARGINS: &'static str = "must leave the home stroke";
    /// `k_f`, `k_z`, `k_omega`.
    pub const SCALE: Range = Range::closed(0.0, 10.0);
    /// Every filter frequency, rad/s; `validate` also keeps it at most half the Nyquist
    /// frequency of `T_cueing` (a rule between two parameters, which no `max` can declare).
    pub const FREQUENCY: Range = Range::closed(1e-3, RANGE_FREQUENCY);
    /// Every damping ratio.
    pub const DAMPING: Range = Range::closed(1e-3, 10.0);
    /// `tilt_rate_max`, rad/s.
    pub const TILT_RATE: Range = Range::closed(1e-6, 10.0);
    /// `tilt_acceleration_max`, rad/s².
    pub const TILT_ACCELERATION: Range = Range::closed(1e-6, 1e3);
    /// `tilt_max`, rad.
    pub const TILT_ANGLE: Range = Range::closed(1e-6, 0.99);
    /// `T_cueing`, s.
    pub const PERIOD: Range = Range::closed(RANGE_PERIOD.0, RANGE_PERIOD.1);
    /// `stroke_margin`, m; `validate` also keeps the home stroke inside the margins.
    pub const STROKE_MARGIN: Range = Range::closed(0.0, 1.0);
    /// `v_max`, m/s.
    pub const SPEED: Range = Range::closed(1e-3, 100.0);
    /// `rate_fraction`.
    pub const RATE_FRACTION: Range = Range::closed(1e-3, 1.0);
    /// `guard_knee`.
    pub const GUARD_KNEE: Range = Range::closed(0.01, 0.99);
    /// `head_height`, m.
    pub const HEAD_HEIGHT: Range = Range::closed(-5.0, 5.0);
    /// `gravity`, m/s².
    pub const GRAVITY: Range = Range::closed(9.0, 10.5);
    /// `forecast_decay`, `forecast_decay_heave`, `forecast_decay_lateral`,
    /// `forecast_decay_rate`, `forecast_trend_decay`, s.
    pub const FORECAST_DECAY: Range = Range::closed(1e-3, 100.0);
    /// `forecast_growth`, `forecast_growth_lateral`, s per s³.
    pub const FORECAST_GROWTH: Range = Range::closed(0.0, 1e3);
    /// `forecast_trend`.
    pub const FORECAST_TREND: Range = Range::closed(0.0, 10.0);
    /// `washout_tilt`, `washout_heave`.
    pub const WASHOUT_WEIGHT: Range = Range::closed(0.0, 1e6);
    /// `smoothing_tilt`, `smoothing_heave`: above 0, which keeps the program strictly convex
    /// in the accelerations.
    pub const SMOOTHING_WEIGHT: Range = Range::closed(1e-6, 1e6);

    /// The range each parameter must lie in, `(name, value, min, max)`: wide enough for any
    /// washout a user means, narrow enough that no filter, limit or finite difference can
    /// overflow (a damping of 1e300 rounds a Tustin denominator to 0; a period of 1e-12 s
    /// makes a heave acceleration infinite). The FMU declares the same ranges as min/max.
    pub fn ranges(&self) -> [(&'static str, f64, f64, f64); 33] {
        let nyquist_half = 0.5 * std::f64::consts::PI / self.period.max(RANGE_PERIOD.0);
        let fixed = |name, value, range: Range| {
            (
                name,
                value,
                range.min.unwrap_or(f64::NEG_INFINITY),
                range.max.unwrap_or(f64::INFINITY),
            )
        };
        // A frequency's upper bound is the lower of its own and half the Nyquist frequency.
        let frequency = |name, value| {
            let (name, value, min, max) = fixed(name, value, Self::FREQUENCY);
            (name, value, min, max.min(nyquist_half))
        };
        [
            fixed("k_f", self.k_f, Self::SCALE),
            fixed("k_z", self.k_z, Self::SCALE),
            fixed("k_omega", self.k_omega, Self::SCALE),
            frequency("omega_tilt", self.omega_tilt),
            fixed("zeta_tilt", self.zeta_tilt, Self::DAMPING),
            fixed("tilt_rate_max", self.tilt_rate_max, Self::TILT_RATE),
            fixed(
                "tilt_acceleration_max",
                self.tilt_acceleration_max,
                Self::TILT_ACCELERATION,
            ),
            fixed("tilt_max", self.tilt_max, Self::TILT_ANGLE),
            frequency("omega_roll", self.omega_roll),
            frequency("omega_pitch", self.omega_pitch),
            fixed("zeta_rotation", self.zeta_rotation, Self::DAMPING),
            frequency("omega_heave", self.omega_heave),
            fixed("zeta_heave", self.zeta_heave, Self::DAMPING),
            frequency("omega_heave_break", self.omega_heave_break),
            fixed("T_cueing", self.period, Self::PERIOD),
            fixed("stroke_margin", self.stroke_margin, Self::STROKE_MARGIN),
            fixed("v_max", self.v_max, Self::SPEED),
            fixed("rate_fraction", self.rate_fraction, Self::RATE_FRACTION),
            fixed("guard_knee", self.guard_knee, Self::GUARD_KNEE),
            fixed("head_height", self.head_height, Self::HEAD_HEIGHT),
            fixed("gravity", self.gravity, Self::GRAVITY),
            fixed("forecast_decay", self.forecast_decay, Self::FORECAST_DECAY),
            fixed(
                "forecast_decay_heave",
                self.forecast_decay_heave,
                Self::FORECAST_DECAY,
            ),
            fixed("washout_tilt", self.washout_tilt, Self::WASHOUT_WEIGHT),
            fixed("washout_heave", self.washout_heave, Self::WASHOUT_WEIGHT),
            fixed(
                "smoothing_tilt",
                self.smoothing_tilt,
                Self::SMOOTHING_WEIGHT,
            ),
            fixed(
                "smoothing_heave",
                self.smoothing_heave,
                Self::SMOOTHING_WEIGHT,
            ),
            fixed(
                "forecast_decay_lateral",
                self.forecast_decay_lateral,
                Self::FORECAST_DECAY,
            ),
            fixed(
                "forecast_decay_rate",
                self.forecast_decay_rate,
                Self::FORECAST_DECAY,
            ),
            fixed(
                "forecast_growth",
                self.forecast_growth,
                Self::FORECAST_GROWTH,
            ),
            fixed(
                "forecast_growth_lateral",
                self.forecast_growth_lateral,
                Self::FORECAST_GROWTH,
            ),
            fixed("forecast_trend", self.forecast_trend, Self::FORECAST_TREND),
            fixed(
                "forecast_trend_decay",
                self.forecast_trend_decay,
                Self::FORECAST_DECAY,
            ),
        ]
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value, min, max) in self.ranges() {
            if !(value >= min && value <= max) {
                // Only a frequency above half the Nyquist frequency breaks that rule; one
                // below its own min breaks its declared range.
                let why = if name.starts_with("omega") && max < RANGE_FREQUENCY && value > max {
                    format!(
                        "must lie in [{min}, {max}] ({} = {} s)",
                        Self::BELOW_NYQUIST,
                        self.period
                    )
                } else {
                    format!("must lie in [{min}, {max}]")
                };
                return Err(ParamError::new(name, value, why));
            }
        }
        let geometry = self.geometry.build()?;
        let home = self.geometry.home_stroke;
        if !(home > self.stroke_margin && home < geometry.stroke - self.stroke_margin) {
            return Err(ParamError::new(
                "stroke_margin",
                self.stroke_margin,
                format!(
                    "{} {home} m inside [margin, stroke - margin]",
                    Self::HOME_INSIDE_MARGINS
                ),
            ));
        }
        Ok(())
    }
}
