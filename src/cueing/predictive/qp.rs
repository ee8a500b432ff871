//! The planner's quadratic program as it is written down: the horizon's blocks, the cost on
//! the perceived errors and the workspace as linear constraints. The planner solves its
//! condensed form ([`super::condensed`], the states eliminated: the same optimum at a third
//! of the cost); the sparse form here is the reference the condensed one is tested against,
//! and this module holds what both share (the blocks, the weights, the workspace).
//!
//! Variables `z = [x₁ … x_N, u₀ … u_{N−1}]` (the sparse form: a banded KKT system of 615 for
//! 12 blocks, where the condensed one is 173 wide with its slack variable and row, and dense
//! within each channel in its 33 variables, the blocks' end rates; at this horizon the dense
//! one is the cheaper). Rows, in Clarabel's
//! `A z + s = b`:
//! - the dynamics `x_{k+1} − A_k x_k − B_k u_k = E_k w_k` (`+ A₀ x₀` for the first), zero cone;
//! - the platform at rest at the end of the horizon (`θ̇ = φ̇ = ḣ = 0`), zero cone: what makes
//!   the plan's tail a safe fallback (the shifted plan ends at rest, inside);
//! - per block end and leg, the stroke within `[low, high]` and the stroke rate within
//!   `±v_limit`, both through the strokes' Jacobian at home, nonnegative cone.
//!
//! The cost: per block, its length times the weighted perceived errors, washout and rates
//! at its end and its accelerations; at the horizon's end the otoliths' error still to come
//! ([`terminal_weight`]).

#[cfg(test)]
use clarabel::algebra::CscMatrix;
#[cfg(test)]
use clarabel::solver::SupportedConeT;

#[cfg(test)]
use super::condensed::FollowerRoom;

use nalgebra::{DMatrix, DVector};

use super::model::{Continuous, HEAVE, NU, NX, NY, PITCH, ROLL};
#[cfg(test)]
use super::model::{Discrete, NW};

/// The plan's blocks, `(count, length in s)`: 10 ms first (the re-planning period), coarser
/// further out (move blocking), 1.09 s in all (12 blocks: the solve time grows with
/// their number; 20 blocks over 1.2 s cued the four manoeuvres no better and took twice as long).
pub const BLOCKS: [(usize, f64); 4] = [(2, 0.01), (2, 0.03), (3, 0.07), (5, 0.16)];

/// The weights of the cost, per second of horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// The perceived errors, per axis, in units of their thresholds (squared).
    pub error: [f64; NY],
    /// Pose (washout towards home): roll and pitch per rad², heave per m².
    pub tilt: f64,
    pub heave: f64,
    /// Rates, per (rad/s)² and (m/s)².
    pub tilt_rate: f64,
    pub heave_rate: f64,
    /// Accelerations, per (rad/s²)² and (m/s²)².
    pub tilt_acceleration: f64,
    pub heave_acceleration: f64,
    /// The share of the otoliths' cost after the horizon counted ([`terminal_weight`]): of
    /// the tilt channels' and of the heave's.
    pub terminal: f64,
    pub terminal_heave: f64,
}

/// The workspace, linearised at home: per leg the stroke's change per (roll, pitch, heave),
/// the room from the home stroke to each limit, and the stroke-rate limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    pub jacobian: [[f64; 3]; 3],
    pub room_up: [f64; 3],
    pub room_down: [f64; 3],
    pub rate_limit: f64,
}

/// The cost's weight on a block's end state per second, `Q = Cᵀ W C` plus the washout and
/// rate weights on the diagonal (symmetric, full).
#[allow(clippy::needless_range_loop)]
pub fn state_weight(model: &Continuous, weights: &Weights) -> [[f64; NX]; NX] {
    let mut q = [[0.0; NX]; NX];
    for (axis, &w) in weights.error.iter().enumerate() {
        for i in 0..NX {
            for j in 0..NX {
                q[i][j] += w * model.c[(axis, i)] * model.c[(axis, j)];
            }
        }
    }
    q[PITCH][PITCH] += weights.tilt;
    q[ROLL][ROLL] += weights.tilt;
    q[HEAVE][HEAVE] += weights.heave;
    q[PITCH + 1][PITCH + 1] += weights.tilt_rate;
    q[ROLL + 1][ROLL + 1] += weights.tilt_rate;
    q[HEAVE + 1][HEAVE + 1] += weights.heave_rate;
    q
}

/// The otoliths' states (two per channel).
pub const OTOLITHS: [usize; 6] = [
    PITCH + 2,
    PITCH + 3,
    ROLL + 2,
    ROLL + 3,
    HEAVE + 2,
    HEAVE + 3,
];

/// The cost of the perceived errors the otoliths still carry at the horizon's end,
/// `x_Nᵀ P x_N`: `P = ∫₀^∞ e^{Aᵀt} Cᵀ W C e^{At} dt` over the otoliths' states, the platform
/// at rest and the cue difference zero after the horizon (the plan ends at rest; a
/// sustained cue is held by the tilt it has, so its difference is about zero). Why: the
/// otoliths keep an error for seconds (their 5.33 s pole) and the plan, which sees 1.09 s,
/// saw nothing of it once its horizon had passed. On the previewed bump the constant f_x of
/// the drive (−0.012 m/s²) was left a perceived error of 0.004 m/s² RMS, 0.046 of its summed
/// ratio (src/cueing/predictive/mod.rs, [`super::TERMINAL_TILT`]). The canals are left out:
/// with them the plans met their rows only to 9e-6 (the test
/// `the_plans_respect_the_constraints_on_random_cues`), their 30 s adaptation making the
/// weight large, and they cued no manoeuvre better (the bump 0.171 against 0.170 without).
/// Solved once, at initialisation: `Aᵀ P + P A + Cᵀ W C = 0` by its Kronecker form (36
/// unknowns; the otoliths are stable, so it has one solution). `None` if it had none.
pub fn terminal_weight(model: &Continuous, weights: &Weights) -> Option<[[f64; NX]; NX]> {
    let n = OTOLITHS.len();
    let a = DMatrix::from_fn(n, n, |i, j| model.a[(OTOLITHS[i], OTOLITHS[j])]);
    let mut cwc = DMatrix::<f64>::zeros(n, n);
    for (axis, &w) in weights.error.iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                cwc[(i, j)] += w * model.c[(axis, OTOLITHS[i])] * model.c[(axis, OTOLITHS[j])];
            }
        }
    }
    // vec(Aᵀ P + P A) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P), column-major vec.
    let identity = DMatrix::<f64>::identity(n, n);
    let at = a.transpose();
    let lyapunov = identity.kronecker(&at) + at.kronecker(&identity);
    let rhs = DVector::from_iterator(n * n, cwc.iter().map(|v| -v));
    let solution = lyapunov.lu().solve(&rhs)?;
    let mut p = [[0.0; NX]; NX];
    for i in 0..n {
        for j in 0..n {
            // Symmetrised (the solve's rounding).
            p[OTOLITHS[i]][OTOLITHS[j]] = 0.5 * (solution[i + j * n] + solution[j + i * n]);
        }
    }
    p.iter().flatten().all(|v| v.is_finite()).then_some(p)
}

/// [`terminal_weight`] times `weights.terminal` (the heave's part times
/// `weights.terminal_heave`); none if it had no solution, which the otoliths' fixed, stable
/// dynamics rule out (the test `the_terminal_weight_is_the_otoliths_cost_to_go`).
pub fn scaled_terminal_weight(model: &Continuous, weights: &Weights) -> [[f64; NX]; NX] {
    terminal_weight(model, weights)
        .map(|p| {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let share = if i >= HEAVE && j >= HEAVE {
                        weights.terminal_heave
                    } else {
                        weights.terminal
                    };
                    share * p[i][j]
                })
            })
        })
        .unwrap_or([[0.0; NX]; NX])
}

/// Each block's weight on its end state: `l_k Q`, and for the last block the
/// [`terminal_weight`] `P` too (scaled by `terminal`, 0 leaves it out).
pub fn block_weights(
    state: &[[f64; NX]; NX],
    terminal: &[[f64; NX]; NX],
    lengths: &[f64],
) -> Vec<[[f64; NX]; NX]> {
    let last = lengths.len().saturating_sub(1);
    lengths
        .iter()
        .enumerate()
        .map(|(k, &length)| {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let end = if k == last { terminal[i][j] } else { 0.0 };
                    length * state[i][j] + end
                })
            })
        })
        .collect()
}

/// The cost's weight on a block's accelerations per second (diagonal).
pub fn input_weight(weights: &Weights) -> [f64; NU] {
    [
        weights.tilt_acceleration,
        weights.tilt_acceleration,
        weights.heave_acceleration,
    ]
}

/// The sparse program: the reference the condensed one ([`super::condensed`]) is tested
/// against (the same optimum), kept as it is written down.
#[cfg(test)]
/// The program's fixed data and where each piece lies.
pub struct Program {
    pub p: CscMatrix<f64>,
    pub q: Vec<f64>,
    pub a: CscMatrix<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// The discrete model of each block, and the blocks' lengths.
    pub holds: Vec<Discrete>,
    pub lengths: Vec<f64>,
}

/// Each block's samples of `period` (at least one) and its length, s: [`BLOCKS`] rounded to
/// whole samples, so that the plan's holds are the samples' exactly.
pub fn blocks_of(period: f64) -> (Vec<u32>, Vec<f64>) {
    BLOCKS
        .iter()
        .flat_map(|&(count, length)| std::iter::repeat_n(length, count))
        .map(|length| {
            let samples = (length / period).round().clamp(1.0, 1e6) as u32;
            (samples, samples as f64 * period)
        })
        .unzip()
}

#[cfg(test)]
pub const fn x_index(k: usize) -> usize {
    k * NX
}

#[cfg(test)]
pub fn u_index(blocks: usize, k: usize) -> usize {
    blocks * NX + k * NU
}

/// The rows of the dynamics (then the terminal rest, then the inequalities).
#[cfg(test)]
pub const fn dynamics_rows(blocks: usize) -> usize {
    blocks * NX
}

#[cfg(test)]
impl Program {
    /// Built once, at initialisation (matrix indices as the program is written down).
    #[allow(clippy::needless_range_loop)]
    pub fn new(
        model: &Continuous,
        weights: &Weights,
        workspace: &Workspace,
        lengths: Vec<f64>,
    ) -> Program {
        let n_blocks = lengths.len();
        let holds: Vec<Discrete> = lengths.iter().map(|&l| model.hold(l)).collect();
        let n = n_blocks * (NX + NU);
        // P: the cost's Hessian, upper triangle (½ zᵀ P z).
        let state = state_weight(model, weights);
        let terminal = scaled_terminal_weight(model, weights);
        let ends = block_weights(&state, &terminal, &lengths);
        let diagonal_input = input_weight(weights);
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        for (k, &length) in lengths.iter().enumerate() {
            let base = x_index(k);
            for i in 0..NX {
                for j in i..NX {
                    let value = ends[k][i][j];
                    if value != 0.0 {
                        pi.push(base + i);
                        pj.push(base + j);
                        pv.push(2.0 * value);
                    }
                }
            }
            for (i, &w) in diagonal_input.iter().enumerate() {
                let index = u_index(n_blocks, k) + i;
                pi.push(index);
                pj.push(index);
                pv.push(2.0 * length * w);
            }
        }
        let p = CscMatrix::new_from_triplets(n, n, pi, pj, pv);
        // A and b.
        let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
        let mut push = |i: usize, j: usize, v: f64| {
            if v != 0.0 {
                ai.push(i);
                aj.push(j);
                av.push(v);
            }
        };
        for (k, hold) in holds.iter().enumerate() {
            let row = k * NX;
            for i in 0..NX {
                push(row + i, x_index(k) + i, 1.0);
                if k > 0 {
                    for j in 0..NX {
                        push(row + i, x_index(k - 1) + j, -hold.a[i][j]);
                    }
                }
                for j in 0..NU {
                    push(row + i, u_index(n_blocks, k) + j, -hold.b[i][j]);
                }
            }
        }
        let mut row = dynamics_rows(n_blocks);
        let last = x_index(n_blocks - 1);
        for rate in [PITCH + 1, ROLL + 1, HEAVE + 1] {
            push(row, last + rate, 1.0);
            row += 1;
        }
        let equalities = row;
        let mut b = vec![0.0; equalities];
        // Pose (roll, pitch, heave) and rate indices in a block's state.
        let pose = [ROLL, PITCH, HEAVE];
        for k in 0..n_blocks {
            for leg in 0..3 {
                let j = workspace.jacobian[leg];
                for (sign, limit) in [
                    (1.0, workspace.room_up[leg]),
                    (-1.0, workspace.room_down[leg]),
                ] {
                    for (axis, &index) in pose.iter().enumerate() {
                        push(row, x_index(k) + index, sign * j[axis]);
                    }
                    b.push(limit);
                    row += 1;
                }
                for sign in [1.0, -1.0] {
                    for (axis, &index) in pose.iter().enumerate() {
                        push(row, x_index(k) + index + 1, sign * j[axis]);
                    }
                    b.push(workspace.rate_limit);
                    row += 1;
                }
            }
        }
        let a = CscMatrix::new_from_triplets(row, n, ai, aj, av);
        Program {
            p,
            q: vec![0.0; n],
            a,
            cones: vec![
                SupportedConeT::ZeroConeT(equalities),
                SupportedConeT::NonnegativeConeT(row - equalities),
            ],
            b,
            holds,
            lengths,
        }
    }

    pub fn blocks(&self) -> usize {
        self.lengths.len()
    }

    /// Writes the stroke rows' right-hand sides with the followers' room as the planner's
    /// condensed program does (the smaller of it and the workspace's room).
    pub fn write_followers(&self, b: &mut [f64], workspace: &Workspace, room: &FollowerRoom) {
        let mut end = 0.0;
        for (k, length) in self.lengths.iter().enumerate() {
            end += length;
            for leg in 0..3 {
                // Per block and leg: stroke up, stroke down, rate up, rate down.
                let row = dynamics_rows(self.blocks()) + 3 + (k * 3 + leg) * 4;
                b[row] = workspace.room_up[leg].min(room.up[leg] + room.rate * end);
                b[row + 1] = workspace.room_down[leg].min(room.down[leg] + room.rate * end);
            }
        }
    }

    /// Writes the dynamics' right-hand side for the state `x0` now and the cues `forecast`
    /// over each block into `b` (the rest of `b` is constant).
    pub fn write_dynamics(&self, b: &mut [f64], x0: &[f64; NX], forecast: &[[f64; NW]]) {
        for (k, (hold, w)) in self.holds.iter().zip(forecast).enumerate() {
            let row = k * NX;
            for i in 0..NX {
                let mut value = 0.0;
                for (j, &wj) in w.iter().enumerate() {
                    value += hold.e[i][j] * wj;
                }
                if k == 0 {
                    for (j, &xj) in x0.iter().enumerate() {
                        value += hold.a[i][j] * xj;
                    }
                }
                b[row + i] = value;
            }
        }
    }
}
