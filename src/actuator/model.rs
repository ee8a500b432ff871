//! One actuator: the linear model stepped exactly, with its limits handled as events.

use serde::{Deserialize, Serialize};

use super::error::ActuatorError;
use super::events::{Event, EventKind, Limits, Segment};
use super::params::ActuatorParams;
use super::propagator::{Dynamics, Motion, StepMatrix};
use super::state::{ActuatorMode, ActuatorState, Direction, EndStop};
use crate::params::{element_name, ParamError};

/// Limit transitions one step may take. With the drive held there are at most about five
/// (speed limit out and back, then an end stop and the other one); the cap only turns a
/// would-be endless loop into an error.
const MAX_EVENTS_PER_STEP: usize = 16;

/// One electro-pneumatic actuator: `Y/U = b0 / (s (s² + c1 s + c0))` inside its physical
/// limits (SPEC §4).
///
/// * The valve command is clamped to `|u| ≤ u_max`.
/// * Inside the limits the step is the exact discretisation of the linear model (zero-order
///   hold: `u` is held over the step).
/// * The limits are events located inside the step, so the result does not depend on how the
///   master slices time. When `|v|` reaches `v_max` the piston runs at `±v_max` (`a = 0`) for
///   as long as the drive would push it faster; when it reaches 0 or `stroke` it stops there
///   (`v = a = 0`, an inelastic stop) and stays while the drive pushes into the stop.
///
/// Serialized as its parameters and index only: deserializing validates them again and
/// rebuilds the derived constants, and the step cache is never stored.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "ActuatorConfig", into = "ActuatorConfig")]
pub struct Actuator {
    params: ActuatorParams,
    index: usize,
    dynamics: Dynamics,
    /// The exact step map for the last step size, which the master almost always repeats.
    cache: Option<CachedStep>,
}

/// What an [`Actuator`] is serialized as.
#[derive(Clone, Serialize, Deserialize)]
struct ActuatorConfig {
    params: ActuatorParams,
    index: usize,
}

#[derive(Clone, Copy, Debug)]
struct CachedStep {
    h: f64,
    matrix: StepMatrix,
}

impl TryFrom<ActuatorConfig> for Actuator {
    type Error = ParamError;
    fn try_from(config: ActuatorConfig) -> Result<Self, ParamError> {
        Actuator::new(config.params, config.index)
    }
}

impl From<Actuator> for ActuatorConfig {
    fn from(actuator: Actuator) -> Self {
        Self {
            params: actuator.params,
            index: actuator.index,
        }
    }
}

impl Actuator {
    /// Validates `params` for actuator `index` (0-based; errors name e.g. `b0[2]`).
    pub fn new(params: ActuatorParams, index: usize) -> Result<Self, ParamError> {
        params.validate(index)?;
        let dynamics = Dynamics::new(params.c1, params.c0);
        if !dynamics.is_finite() {
            return Err(ParamError::new(
                element_name("c1", index),
                params.c1,
                "too large: the characteristic roots overflow",
            ));
        }
        let drive = params.b0 * params.u_max;
        if !(drive.is_finite() && (drive / params.c0).is_finite()) {
            return Err(ParamError::new(
                element_name("b0", index),
                params.b0,
                "too large: b0·u_max/c0 overflows",
            ));
        }
        Ok(Self {
            params,
            index,
            dynamics,
            cache: None,
        })
    }

    pub fn params(&self) -> &ActuatorParams {
        &self.params
    }

    /// Checks that `state` is one this actuator can be in: finite, `0 ≤ position ≤ stroke`,
    /// `|velocity| ≤ v_max`, and a mode that matches the values (`SpeedLimited`: velocity
    /// exactly `±v_max`, acceleration 0; `AtEndStop`: exactly at the stop, at rest).
    pub fn validate_state(&self, state: &ActuatorState) -> Result<(), ActuatorError> {
        let p = &self.params;
        let invalid = |what, value| Err(ActuatorError::InvalidState { what, value });
        if !(state.position >= 0.0 && state.position <= p.stroke) {
            return invalid(
                "position must be finite and within [0, stroke]",
                state.position,
            );
        }
        if state.velocity.is_nan() || state.velocity.abs() > p.v_max {
            return invalid("velocity must be finite and within ±v_max", state.velocity);
        }
        if !state.acceleration.is_finite() {
            return invalid("acceleration must be finite", state.acceleration);
        }
        match state.mode {
            ActuatorMode::Linear => Ok(()),
            ActuatorMode::SpeedLimited(d) => {
                if state.velocity != d.sign() * p.v_max {
                    invalid("speed-limited velocity must be ±v_max", state.velocity)
                } else if state.acceleration != 0.0 {
                    invalid("speed-limited acceleration must be 0", state.acceleration)
                } else {
                    Ok(())
                }
            }
            ActuatorMode::AtEndStop(stop) => {
                if state.position != self.stop_position(stop) {
                    invalid("end-stop position must be the stop", state.position)
                } else if state.velocity != 0.0 || state.acceleration != 0.0 {
                    invalid("at an end stop the piston must be at rest", state.velocity)
                } else {
                    Ok(())
                }
            }
        }
    }

    /// The state `h` seconds after `state` with the valve command `u` held (clamped to
    /// `±u_max`).
    ///
    /// Pure in the state: the result is returned, `state` is untouched, so a caller that
    /// rejects the step keeps the old state (rollback). `&mut self` is only for the step-map
    /// cache, which does not change any result. Errors: `u` not finite, `h` not finite or
    /// `≤ 0`, an invalid `state` (see [`validate_state`](Self::validate_state)).
    #[inline]
    pub fn advance(
        &mut self,
        state: &ActuatorState,
        u: f64,
        h: f64,
    ) -> Result<ActuatorState, ActuatorError> {
        if let Some(end) = self.advance_freely(state, u, h) {
            return Ok(end);
        }
        self.advance_checked(state, u, h)
    }

    /// The step a master takes almost every time, inlined into the plant's step: a piston
    /// moving freely (accelerating, so [`settle`](Self::settle) keeps it linear) over the
    /// cached step size, clearly crossing no limit. The same arithmetic as
    /// [`advance_checked`](Self::advance_checked), whose checks it makes in one pass: a
    /// cached `h` has passed them already, and a linear state with `a ≠ 0` inside the range
    /// is a valid one. `None` sends the step down the general path.
    #[inline]
    fn advance_freely(&self, state: &ActuatorState, u: f64, h: f64) -> Option<ActuatorState> {
        let cache = self.cache.as_ref()?;
        let p = &self.params;
        let free = state.mode == ActuatorMode::Linear
            && cache.h.to_bits() == h.to_bits()
            && u.is_finite()
            && state.position >= 0.0
            && state.position <= p.stroke
            && state.velocity.abs() <= p.v_max
            && state.acceleration != 0.0
            && state.acceleration.is_finite();
        if !free {
            return None;
        }
        let w = p.b0 * u.clamp(-p.u_max, p.u_max);
        let start = Motion::of(state);
        let end = cache.matrix.apply(&start, w);
        self.clearly_no_event(&start, &end, w, h)
            .then(|| ActuatorState::linear(end))
    }

    /// [`advance`](Self::advance) with every check, for every step.
    #[inline(never)]
    fn advance_checked(
        &mut self,
        state: &ActuatorState,
        u: f64,
        h: f64,
    ) -> Result<ActuatorState, ActuatorError> {
        if !u.is_finite() {
            return Err(ActuatorError::NonFiniteCommand { u });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(ActuatorError::InvalidStepSize { h });
        }
        self.validate_state(state)?;
        let w = self.params.b0 * u.clamp(-self.params.u_max, self.params.u_max);
        let settled = self.settle(*state, w);
        if settled.mode == ActuatorMode::Linear {
            let start = Motion::of(&settled);
            let end = self.cached_step(h).apply(&start, w);
            if self.clearly_no_event(&start, &end, w, h) {
                return Ok(ActuatorState::linear(end));
            }
        }
        self.advance_through_events(settled, w, h)
    }

    /// The exact step map for `h`, from the cache when `h` is the last step size.
    fn cached_step(&mut self, h: f64) -> StepMatrix {
        match self.cache {
            Some(c) if c.h.to_bits() == h.to_bits() => c.matrix,
            _ => {
                let matrix = StepMatrix::at(&self.dynamics, h);
                self.cache = Some(CachedStep { h, matrix });
                matrix
            }
        }
    }

    fn limits(&self) -> Limits {
        Limits {
            v_max: self.params.v_max,
            stroke: self.params.stroke,
        }
    }

    /// The quick proof that a linear step from `start` to `end` crossed no limit: the end is
    /// inside, and either `a` and then `v` keep their sign over a step shorter than the
    /// sub-interval bound (so `v`, then `y`, are monotone), or the energy bounds hold.
    fn clearly_no_event(&self, start: &Motion, end: &Motion, w: f64, h: f64) -> bool {
        let p = &self.params;
        let end_inside =
            end.v.abs() <= p.v_max && end.y >= 0.0 && end.y <= p.stroke && end.a.is_finite();
        if !end_inside {
            return false;
        }
        let short = h <= self.dynamics.sub_interval;
        let velocity_monotone = short && start.a * end.a > 0.0;
        if velocity_monotone && start.v * end.v > 0.0 {
            return true;
        }
        let segment = Segment::new(&self.dynamics, self.limits(), *start, w);
        (velocity_monotone || segment.speed_limit_unreachable_from(start))
            && segment.position_stays_inside_from(start, h)
    }

    /// The general step: alternate linear segments and limit regimes until `h` is used up.
    fn advance_through_events(
        &self,
        state: ActuatorState,
        w: f64,
        h: f64,
    ) -> Result<ActuatorState, ActuatorError> {
        let mut state = state;
        let mut remaining = h;
        for _ in 0..MAX_EVENTS_PER_STEP {
            state = self.settle(state, w);
            match state.mode {
                ActuatorMode::AtEndStop(_) => return Ok(state),
                ActuatorMode::SpeedLimited(direction) => {
                    return Ok(self.run_at_speed_limit(&state, direction, remaining))
                }
                ActuatorMode::Linear => {
                    let segment =
                        Segment::new(&self.dynamics, self.limits(), Motion::of(&state), w);
                    let event = segment
                        .first_event(remaining)
                        .map_err(|_| ActuatorError::StepTooLong { h })?;
                    match event {
                        None => return self.finish_linear(segment.at(remaining)),
                        Some(event) => {
                            state = self.state_at_event(&segment, &event);
                            remaining -= event.time;
                            if remaining <= 0.0 {
                                return Ok(self.settle(state, w));
                            }
                        }
                    }
                }
            }
        }
        Err(ActuatorError::StepTooLong { h })
    }

    /// A linear end state that the search proved inside the limits; the clamp only removes
    /// rounding at a limit the solution just touches.
    fn finish_linear(&self, end: Motion) -> Result<ActuatorState, ActuatorError> {
        if !end.is_finite() {
            return Err(ActuatorError::NumericalFailure);
        }
        let p = &self.params;
        Ok(ActuatorState::linear(Motion {
            y: end.y.clamp(0.0, p.stroke),
            v: end.v.clamp(-p.v_max, p.v_max),
            a: end.a,
        }))
    }

    /// The state just after the linear solution reaches a limit.
    fn state_at_event(&self, segment: &Segment, event: &Event) -> ActuatorState {
        match event.kind {
            EventKind::SpeedLimit(direction) => ActuatorState {
                position: segment.at(event.time).y.clamp(0.0, self.params.stroke),
                velocity: direction.sign() * self.params.v_max,
                acceleration: 0.0,
                mode: ActuatorMode::Linear,
            },
            EventKind::EndStop(stop) => ActuatorState::at_rest(self.stop_position(stop)),
        }
    }

    /// At `±v_max` for `duration`, or until the end stop ahead (where the drive, which keeps
    /// the piston at the speed limit, also holds it).
    fn run_at_speed_limit(
        &self,
        state: &ActuatorState,
        direction: Direction,
        duration: f64,
    ) -> ActuatorState {
        let stop = direction.stop();
        let bound = self.stop_position(stop);
        let time_to_stop = (bound - state.position) / state.velocity;
        if time_to_stop <= duration {
            return ActuatorState {
                mode: ActuatorMode::AtEndStop(stop),
                ..ActuatorState::at_rest(bound)
            };
        }
        ActuatorState {
            position: (state.position + state.velocity * duration).clamp(0.0, self.params.stroke),
            ..*state
        }
    }

    /// The regime `state` is in under the drive `w` (constant for the whole step): leave a
    /// limit the drive no longer pushes against, enter one it pushes into.
    fn settle(&self, state: ActuatorState, w: f64) -> ActuatorState {
        let p = &self.params;
        match state.mode {
            ActuatorMode::AtEndStop(stop) => {
                if Self::pushes_into(stop, w) {
                    state
                } else {
                    ActuatorState::at_rest(state.position)
                }
            }
            ActuatorMode::SpeedLimited(direction) => {
                if self.pushes_past_speed_limit(direction, w) {
                    state
                } else {
                    ActuatorState {
                        mode: ActuatorMode::Linear,
                        ..state
                    }
                }
            }
            ActuatorMode::Linear => {
                if state.acceleration != 0.0 {
                    return state;
                }
                if state.velocity == 0.0 {
                    for stop in [EndStop::Lower, EndStop::Upper] {
                        if state.position == self.stop_position(stop) && Self::pushes_into(stop, w)
                        {
                            return ActuatorState {
                                mode: ActuatorMode::AtEndStop(stop),
                                ..state
                            };
                        }
                    }
                } else if state.velocity.abs() == p.v_max {
                    let direction = Direction::of(state.velocity);
                    if self.pushes_past_speed_limit(direction, w) {
                        return ActuatorState {
                            mode: ActuatorMode::SpeedLimited(direction),
                            ..state
                        };
                    }
                }
                state
            }
        }
    }

    /// At `v = ±v_max`, `a = 0` the jerk is `w ∓ c0·v_max`: the drive holds the piston at the
    /// limit exactly when that jerk points further out.
    fn pushes_past_speed_limit(&self, direction: Direction, w: f64) -> bool {
        direction.sign() * w > self.params.c0 * self.params.v_max
    }

    /// At rest against a stop the jerk is `w`: it holds the piston there when it points into
    /// the stop.
    fn pushes_into(stop: EndStop, w: f64) -> bool {
        match stop {
            EndStop::Lower => w < 0.0,
            EndStop::Upper => w > 0.0,
        }
    }

    fn stop_position(&self, stop: EndStop) -> f64 {
        match stop {
            EndStop::Lower => 0.0,
            EndStop::Upper => self.params.stroke,
        }
    }
}

impl Motion {
    fn of(state: &ActuatorState) -> Self {
        Motion {
            y: state.position,
            v: state.velocity,
            a: state.acceleration,
        }
    }
}

impl ActuatorState {
    fn linear(m: Motion) -> Self {
        Self {
            position: m.y,
            velocity: m.v,
            acceleration: m.a,
            mode: ActuatorMode::Linear,
        }
    }
}
