//! The planner's quadratic program in condensed form, the one solved every update: the
//! states eliminated through the dynamics, only the blocks' accelerations left as variables.
//!
//! Why condensed. The sparse form of [`super::qp`] (states and inputs as variables, the
//! dynamics as equality rows) has 252 variables and 363 rows for 12 blocks; its KKT system,
//! though banded, is 615 wide, and each interior-point iteration factorises it. Here the
//! state at the end of block `k` is `x_k = M_k u + c_k`, with `M_k` the plan's effect
//! (fixed: the blocks' models) and `c_k` the free response of the state now and the forecast
//! cues (computed each update by running the block models with `u = 0`). The program left
//! has 36 variables (3 accelerations × 12 blocks), a dense 36 × 36 Hessian, 3 equality rows
//! (at rest at the end) and 138 inequality rows (strokes and stroke rates per block end and
//! leg, but no rates at the last block's end, where they are zero), whose coefficients depend
//! on the accelerations of the blocks up to theirs only: a KKT system of 179 (with the
//! slack), and about a third of the work per iteration. The optimum is the
//! same (the same cost and constraints, the states substituted; the test
//! `the_condensed_program_has_the_sparse_optimum` solves both), so nothing about the plan
//! changes but its cost.
//!
//! Each update rewrites the linear cost `q = Σ_k 2 M_kᵀ Q_k c_k` (`Q_k = l_k Q`, the last
//! block's with the terminal weight too, [`super::qp::block_weights`]) and the rows' right-hand
//! sides `b` in place (no allocation); the Hessian and the rows' coefficients are built once.

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

use super::model::{Continuous, Discrete, HEAVE, NU, NW, NX, PITCH, ROLL};
use super::qp::{
    block_weights, input_weight, scaled_terminal_weight, state_weight, Weights, Workspace,
};

/// The poses in the workspace's axis order (roll, pitch, heave), and their rates.
const POSE: [usize; 3] = [ROLL, PITCH, HEAVE];
const RATE: [usize; 3] = [ROLL + 1, PITCH + 1, HEAVE + 1];

/// An inequality row: `Σ coefficient_i · x_block[index_i] ≤ limit`.
struct Row {
    block: usize,
    index: [usize; 3],
    coefficient: [f64; 3],
    limit: f64,
}

/// The condensed program's fixed data, and what maps the state and forecast to its vectors.
pub struct Condensed {
    pub p: CscMatrix<f64>,
    pub a: CscMatrix<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// The discrete model of each block, and the blocks' lengths.
    pub holds: Vec<Discrete>,
    pub lengths: Vec<f64>,
    /// Per block `k` and variable `j`, the row `j` of `2 M_kᵀ Q_k` (zero for the variables
    /// of later blocks, which are not stored: `gradient[k]` has `(k + 1) · NU` rows).
    gradient: Vec<Vec<[f64; NX]>>,
    rows: Vec<Row>,
    /// Scratch: the free response at each block's end.
    free: Vec<[f64; NX]>,
}

/// The rows of the equalities (the rates at rest at the end of the horizon), first in `b`.
pub const EQUALITIES: usize = 3;

/// The workspace rows are soft: each may be exceeded by the one slack variable `σ ≥ 0`
/// (the program's last), at a cost `SLACK_LINEAR · σ + SLACK_QUADRATIC · σ²` (σ in m or
/// m/s). Why: the state the plan starts from is the reference the guard let through, and the
/// guard brakes at its acceleration limit where a plan might stop harder, so a state near the
/// edge can leave no plan within the hard rows (Clarabel: primal infeasible; a fallback).
/// With the slack every program is feasible by construction; the linear term is an exact
/// penalty (far above the rows' multipliers met on the random drive and the manoeuvres), so a
/// program feasible without slack has the same plan, and where the plan does use it, the
/// guard, not the plan, keeps the references inside.
pub const SLACK_LINEAR: f64 = 1e7;
pub const SLACK_QUADRATIC: f64 = 1e7;

impl Condensed {
    /// Built once, at initialisation (matrix indices as the program is written down): the same cost and constraints as
    /// [`super::qp::Program::new`] with the same arguments, the states eliminated.
    #[allow(clippy::needless_range_loop)]
    pub fn new(
        model: &Continuous,
        weights: &Weights,
        workspace: &Workspace,
        lengths: Vec<f64>,
    ) -> Condensed {
        let blocks = lengths.len();
        let n = blocks * NU;
        // The slack's index, after the accelerations.
        let slack = n;
        let holds: Vec<Discrete> = lengths.iter().map(|&l| model.hold(l)).collect();
        let ends = block_weights(
            &state_weight(model, weights),
            &scaled_terminal_weight(model, weights),
            &lengths,
        );
        let r = input_weight(weights);
        // effect[k][j]: ∂x_k/∂u_j, the column j of M_k (zero for j in later blocks).
        let mut effect: Vec<Vec<[f64; NX]>> = Vec::with_capacity(blocks);
        for (k, hold) in holds.iter().enumerate() {
            let mut columns: Vec<[f64; NX]> = match effect.last() {
                Some(before) => before
                    .iter()
                    .map(|m| std::array::from_fn(|i| (0..NX).map(|l| hold.a[i][l] * m[l]).sum()))
                    .collect(),
                None => Vec::new(),
            };
            for input in 0..NU {
                columns.push(std::array::from_fn(|i| hold.b[i][input]));
            }
            debug_assert_eq!(columns.len(), (k + 1) * NU);
            effect.push(columns);
        }
        let gradient: Vec<Vec<[f64; NX]>> = effect
            .iter()
            .zip(&ends)
            .map(|(columns, q)| {
                columns
                    .iter()
                    .map(|m| {
                        std::array::from_fn(|i| 2.0 * (0..NX).map(|l| m[l] * q[l][i]).sum::<f64>())
                    })
                    .collect()
            })
            .collect();
        // P: upper triangle of H = Σ_k 2 M_kᵀ Q_k M_k + 2 l_k R on block k's variables.
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                let mut value: f64 = (0..blocks)
                    .filter(|&k| j < (k + 1) * NU)
                    .map(|k| dot(&gradient[k][i], &effect[k][j]))
                    .sum();
                if i == j {
                    value += 2.0 * lengths[j / NU] * r[j % NU];
                }
                if value != 0.0 {
                    pi.push(i);
                    pj.push(j);
                    pv.push(value);
                }
            }
        }
        pi.push(slack);
        pj.push(slack);
        pv.push(2.0 * SLACK_QUADRATIC);
        let p = CscMatrix::new_from_triplets(n + 1, n + 1, pi, pj, pv);
        // The rows: at rest at the end, then per block and leg the stroke within its room
        // and its rate within the limit (the order of the sparse program's rows).
        let mut rows = Vec::new();
        let last = blocks - 1;
        for rate in [PITCH + 1, ROLL + 1, HEAVE + 1] {
            rows.push(Row {
                block: last,
                index: [rate; 3],
                coefficient: [1.0, 0.0, 0.0],
                limit: 0.0,
            });
        }
        for block in 0..blocks {
            for leg in 0..3 {
                let j = workspace.jacobian[leg];
                for (sign, limit) in [
                    (1.0, workspace.room_up[leg]),
                    (-1.0, workspace.room_down[leg]),
                ] {
                    rows.push(Row {
                        block,
                        index: POSE,
                        coefficient: j.map(|c| sign * c),
                        limit,
                    });
                }
                // At the last block's end the rates are zero (the equalities above), so its
                // rate rows could never bind; they were the densest rows of the program (a
                // coefficient for every acceleration), so leaving them out saves most.
                if block == last {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    rows.push(Row {
                        block,
                        index: RATE,
                        coefficient: j.map(|c| sign * c),
                        limit: workspace.rate_limit,
                    });
                }
            }
        }
        let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
        for (index, row) in rows.iter().enumerate() {
            for (j, m) in effect[row.block].iter().enumerate() {
                let value: f64 = (0..3).map(|i| row.coefficient[i] * m[row.index[i]]).sum();
                if value != 0.0 {
                    ai.push(index);
                    aj.push(j);
                    av.push(value);
                }
            }
            if index >= EQUALITIES {
                ai.push(index);
                aj.push(slack);
                av.push(-1.0);
            }
        }
        // The last row: σ ≥ 0.
        ai.push(rows.len());
        aj.push(slack);
        av.push(-1.0);
        let a = CscMatrix::new_from_triplets(rows.len() + 1, n + 1, ai, aj, av);
        Condensed {
            p,
            a,
            cones: vec![
                SupportedConeT::ZeroConeT(EQUALITIES),
                SupportedConeT::NonnegativeConeT(rows.len() + 1 - EQUALITIES),
            ],
            free: vec![[0.0; NX]; blocks],
            holds,
            lengths,
            gradient,
            rows,
        }
    }

    pub fn blocks(&self) -> usize {
        self.lengths.len()
    }

    /// The program's variables (the accelerations, then the slack) and rows (the
    /// workspace's, then the slack's sign).
    pub fn variables(&self) -> usize {
        self.blocks() * NU + 1
    }

    pub fn constraints(&self) -> usize {
        self.rows.len() + 1
    }

    /// Block `k`'s accelerations in a solution.
    pub fn u_index(k: usize) -> usize {
        k * NU
    }

    /// Writes the linear cost `q` and the right-hand sides `b` for the state `x0` now and
    /// the cues `forecast` over each block.
    pub fn write(&mut self, q: &mut [f64], b: &mut [f64], x0: &[f64; NX], forecast: &[[f64; NW]]) {
        let mut x = *x0;
        for ((hold, w), free) in self.holds.iter().zip(forecast).zip(self.free.iter_mut()) {
            x = hold.step(&x, &[0.0; NU], w);
            *free = x;
        }
        let n = self.blocks() * NU;
        q[n] = SLACK_LINEAR;
        b[self.rows.len()] = 0.0;
        for (j, qj) in q[..n].iter_mut().enumerate() {
            *qj = (j / NU..self.blocks())
                .map(|k| dot(&self.gradient[k][j], &self.free[k]))
                .sum();
        }
        for (row, bi) in self.rows.iter().zip(b.iter_mut()) {
            let c = &self.free[row.block];
            *bi = row.limit
                - (0..3)
                    .map(|i| row.coefficient[i] * c[row.index[i]])
                    .sum::<f64>();
        }
    }
}

fn dot(a: &[f64; NX], b: &[f64; NX]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
