//! The planner's quadratic program in condensed form, the one solved every update: the
//! states eliminated through the dynamics, the blocks' end rates left as variables.
//!
//! Why condensed. The sparse form of [`super::qp`] (states and inputs as variables, the
//! dynamics as equality rows) has 252 variables and 363 rows for 12 blocks; its KKT system,
//! though banded, is 615 wide, and each interior-point iteration factorises it. Here the
//! state at the end of block `k` is `x_k = M_k u + c_k`, with `M_k` the plan's effect
//! (fixed: the blocks' models) and `c_k` the free response of the state now and the forecast
//! cues (computed each update by running the block models).
//!
//! Why rates. In the model the pose is a double integrator of the accelerations (the closed
//! loop taken as the identity, [`super::model`]), so the rate at block `k`'s end is exactly
//! `v_k = v_{−1} + Σ_{j≤k} l_j u_j`, `v_{−1}` the rate now. With the block-end rates as the
//! variables, `u_k = (v_k − v_{k−1}) / l_k` (`u = T v + g v_{−1}`, `T` bidiagonal), the plan's
//! rest at the end is `v_{N−1} = 0`, no variable and no equality row, and each stroke-rate
//! row is `J · v_k`: at most 3 coefficients where, in the accelerations, it had one per
//! Jacobian entry for every block up to its own. The program left has 33 variables (3 rates
//! × 11 blocks) and the slack, the Hessian `Tᵀ H_u T` (dense within each channel: 199
//! nonzeros in its upper triangle) and 138 inequality rows (per block end and leg the
//! stroke within its room and, but at the last block's end, the stroke rate within its
//! limit), the stroke rows' coefficients depending on the rates of the blocks up to theirs
//! only: with the slack's row, a KKT system of 173, and 1,547 nonzeros in `A` where the
//! accelerations had 2,479 (the rate rows 242 where they had 1,122; the test
//! `the_rate_rows_are_the_jacobian_on_their_block_rates` prints them). QDLDL's
//! factorisation, most of an update, works on that. The optimum is the same (the same
//! cost and constraints, the states and accelerations substituted; the test
//! `the_condensed_program_has_the_sparse_optimum` solves both), so nothing about the plan
//! changes but its cost.
//!
//! Each update rewrites the linear cost `q = Σ_k 2 (M_k T)ᵀ Q_k c̃_k` (`Q_k = l_k Q`, the last
//! block's with the terminal weight too, [`super::qp::block_weights`]; `c̃_k` the response to
//! the state now, the forecast and the affine part `g v_{−1}` of the first block's
//! acceleration, plus that part's acceleration cost) and the rows' right-hand sides `b` in
//! place (no allocation); the Hessian and the rows' coefficients are built once.

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

use super::model::{Continuous, Discrete, HEAVE, NU, NW, NX, PITCH, ROLL};
use super::qp::{
    block_weights, input_weight, scaled_terminal_weight, state_weight, Weights, Workspace,
};

/// The poses in the workspace's axis order (roll, pitch, heave), and their rates.
const POSE: [usize; 3] = [ROLL, PITCH, HEAVE];
const RATE: [usize; 3] = [ROLL + 1, PITCH + 1, HEAVE + 1];
/// The rate each input drives (the inputs' order: pitch, roll, heave), and so the rate each
/// block's variables are.
const RATE_OF_INPUT: [usize; NU] = [PITCH + 1, ROLL + 1, HEAVE + 1];

/// What an inequality row bounds: a leg's stroke from above or below (its coefficients dense
/// in the rates of the blocks up to its own; its right-hand side also holds the guard's
/// followers' room, [`FollowerRoom`]), or a stroke rate (`J · v_block`, three coefficients).
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    Stroke { leg: usize, up: bool },
    Rate,
}

/// An inequality row: `Σ coefficient_i · x_block[index_i] ≤ limit`.
struct Row {
    bound: Bound,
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
    /// Per block and input, the rate its acceleration adds per unit over the block (the
    /// block's length, as the hold has it): `u_k = (v_k − v_{k−1}) / gain_k`.
    gain: Vec<[f64; NU]>,
    /// Per block `k` and variable `j`, the row `j` of `2 (M_k T)ᵀ Q_k` (zero for the
    /// variables of later blocks, which are not stored: `gradient[k]` has
    /// `(min(k, N − 2) + 1) · NU` rows).
    gradient: Vec<Vec<[f64; NX]>>,
    /// Per input, what multiplies the rate now in the linear cost of the first block's
    /// variables: the first acceleration's cost, `2 l₀ r / gain₀²` (its affine part is
    /// `−v_{−1} / gain₀`).
    first_input_cost: [f64; NU],
    rows: Vec<Row>,
    /// Scratch: the response at each block's end to the state now, the forecast and the
    /// affine part of the accelerations; and the rate now, of the program last written.
    free: Vec<[f64; NX]>,
    rate_now: [f64; NU],
    /// Each block's end, s after the plan's start.
    ends: Vec<f64>,
}

/// How far the strokes may move from home by the guard's followers (see
/// `guard::SUSTAINED_RATE_SHARE`), m, at the plan's start: up and down per leg, each growing
/// by `rate` per second, as the followers move on. The plan's stroke rows take the smaller of
/// this and the workspace's room, in their right-hand sides only: the same rows, no cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerRoom {
    pub up: [f64; 3],
    pub down: [f64; 3],
    pub rate: f64,
}

impl FollowerRoom {
    /// No room beyond the workspace's.
    #[cfg(test)]
    pub const NONE: FollowerRoom = FollowerRoom {
        up: [f64::INFINITY; 3],
        down: [f64::INFINITY; 3],
        rate: 0.0,
    };
}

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
    /// Built once, at initialisation (matrix indices as the program is written down): the
    /// same cost and constraints as [`super::qp::Program::new`] with the same arguments, the
    /// states eliminated and the accelerations replaced by the block-end rates.
    #[allow(clippy::needless_range_loop)]
    pub fn new(
        model: &Continuous,
        weights: &Weights,
        workspace: &Workspace,
        lengths: Vec<f64>,
    ) -> Condensed {
        let blocks = lengths.len();
        assert!(
            blocks >= 2,
            "a plan of {blocks} blocks has no rate to choose"
        );
        // The rate variables: blocks 0..N−2 (the last block's end rate is zero).
        let free_blocks = blocks - 1;
        let n = free_blocks * NU;
        // The slack's index, after the rates.
        let slack = n;
        let holds: Vec<Discrete> = lengths.iter().map(|&l| model.hold(l)).collect();
        let gain: Vec<[f64; NU]> = holds
            .iter()
            .map(|hold| std::array::from_fn(|input| hold.b[RATE_OF_INPUT[input]][input]))
            .collect();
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
        // rate_effect[k][j]: ∂x_k/∂v_j, the column j of M_k T: v_j enters u_j (÷ gain_j) and
        // u_{j+1} (÷ −gain_{j+1}).
        let rate_effect: Vec<Vec<[f64; NX]>> = effect
            .iter()
            .enumerate()
            .map(|(k, columns)| {
                (0..(k.min(free_blocks - 1) + 1) * NU)
                    .map(|j| {
                        let (block, input) = (j / NU, j % NU);
                        std::array::from_fn(|i| {
                            let mut value = columns[j][i] / gain[block][input];
                            if block < k {
                                value -= columns[j + NU][i] / gain[block + 1][input];
                            }
                            value
                        })
                    })
                    .collect()
            })
            .collect();
        let gradient: Vec<Vec<[f64; NX]>> = rate_effect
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
        // The accelerations' cost Σ_k l_k r u_k², u_k = (v_k − v_{k−1}) / gain_k: on the
        // diagonal, v_j's share of u_j and u_{j+1}; beside it, their product in u_{j+1}.
        let input_cost = |block: usize, input: usize| {
            2.0 * lengths[block] * r[input] / (gain[block][input] * gain[block][input])
        };
        // P: upper triangle of Tᵀ H_u T = Σ_k 2 (M_k T)ᵀ Q_k (M_k T) + 2 Tᵀ diag(l r) T.
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                let mut value: f64 = (0..blocks)
                    .filter(|&k| j < rate_effect[k].len())
                    .map(|k| dot(&gradient[k][i], &rate_effect[k][j]))
                    .sum();
                let (block, input) = (j / NU, j % NU);
                if i == j {
                    value += input_cost(block, input) + input_cost(block + 1, input);
                } else if i + NU == j {
                    value -= input_cost(block, input);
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
        // The rows: per block and leg the stroke within its room and its rate within the
        // limit (the order of the sparse program's inequality rows). The sparse program's
        // rest at the end (its equality rows) is the last block's end rate, zero by
        // construction here; so are the last block's rate rows, left out.
        let mut rows = Vec::new();
        let last = blocks - 1;
        for block in 0..blocks {
            for leg in 0..3 {
                let j = workspace.jacobian[leg];
                for (sign, limit) in [
                    (1.0, workspace.room_up[leg]),
                    (-1.0, workspace.room_down[leg]),
                ] {
                    rows.push(Row {
                        bound: Bound::Stroke {
                            leg,
                            up: sign > 0.0,
                        },
                        block,
                        index: POSE,
                        coefficient: j.map(|c| sign * c),
                        limit,
                    });
                }
                if block == last {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    rows.push(Row {
                        bound: Bound::Rate,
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
            match row.bound {
                Bound::Stroke { .. } => {
                    for (j, m) in rate_effect[row.block].iter().enumerate() {
                        let value: f64 = (0..3).map(|i| row.coefficient[i] * m[row.index[i]]).sum();
                        if value != 0.0 {
                            ai.push(index);
                            aj.push(j);
                            av.push(value);
                        }
                    }
                }
                // The rate of state `row.index[i]` is block `row.block`'s variable of the
                // input driving it, exactly.
                Bound::Rate => {
                    for input in 0..NU {
                        let value: f64 = (0..3)
                            .filter(|&i| row.index[i] == RATE_OF_INPUT[input])
                            .map(|i| row.coefficient[i])
                            .sum();
                        if value != 0.0 {
                            ai.push(index);
                            aj.push(row.block * NU + input);
                            av.push(value);
                        }
                    }
                }
            }
            ai.push(index);
            aj.push(slack);
            av.push(-1.0);
        }
        // The last row: σ ≥ 0.
        ai.push(rows.len());
        aj.push(slack);
        av.push(-1.0);
        let a = CscMatrix::new_from_triplets(rows.len() + 1, n + 1, ai, aj, av);
        Condensed {
            p,
            a,
            // No equality rows, so no zero cone (Clarabel takes none of size 0).
            cones: vec![SupportedConeT::NonnegativeConeT(rows.len() + 1)],
            free: vec![[0.0; NX]; blocks],
            rate_now: [0.0; NU],
            first_input_cost: std::array::from_fn(|input| input_cost(0, input)),
            ends: lengths
                .iter()
                .scan(0.0, |t, l| {
                    *t += l;
                    Some(*t)
                })
                .collect(),
            holds,
            lengths,
            gain,
            gradient,
            rows,
        }
    }

    pub fn blocks(&self) -> usize {
        self.lengths.len()
    }

    /// The program's variables (the block-end rates but the last block's, then the slack)
    /// and rows (the workspace's, then the slack's sign).
    pub fn variables(&self) -> usize {
        (self.blocks() - 1) * NU + 1
    }

    pub fn constraints(&self) -> usize {
        self.rows.len() + 1
    }

    /// Block `k`'s accelerations in a solution `z` of the program last written
    /// ([`Condensed::write`]): `(v_k − v_{k−1}) / l_k`, with `v_{−1}` the rate then and the
    /// last block's end rate zero.
    pub fn accelerations(&self, z: &[f64], k: usize) -> [f64; NU] {
        let rate = |block: usize, input: usize| {
            if block + 1 < self.blocks() {
                z[block * NU + input]
            } else {
                0.0
            }
        };
        std::array::from_fn(|input| {
            let before = match k {
                0 => self.rate_now[input],
                _ => rate(k - 1, input),
            };
            (rate(k, input) - before) / self.gain[k][input]
        })
    }

    /// Writes the linear cost `q` and the right-hand sides `b` for the state `x0` now, the
    /// cues `forecast` over each block and the followers' room.
    pub fn write(
        &mut self,
        q: &mut [f64],
        b: &mut [f64],
        x0: &[f64; NX],
        forecast: &[[f64; NW]],
        followers: &FollowerRoom,
    ) {
        self.rate_now = RATE_OF_INPUT.map(|rate| x0[rate]);
        // The first block's acceleration with all rates zero: what brings the rate now to
        // zero (the affine part `g v_{−1}` of `u₀`); the later blocks' are zero.
        let mut u: [f64; NU] = std::array::from_fn(|i| -self.rate_now[i] / self.gain[0][i]);
        let mut x = *x0;
        for ((hold, w), free) in self.holds.iter().zip(forecast).zip(self.free.iter_mut()) {
            x = hold.step(&x, &u, w);
            *free = x;
            u = [0.0; NU];
        }
        let n = self.variables() - 1;
        q[n] = SLACK_LINEAR;
        b[self.rows.len()] = 0.0;
        for (j, qj) in q[..n].iter_mut().enumerate() {
            *qj = (j / NU..self.blocks())
                .map(|k| dot(&self.gradient[k][j], &self.free[k]))
                .sum();
        }
        for (i, qi) in q[..NU].iter_mut().enumerate() {
            *qi -= self.first_input_cost[i] * self.rate_now[i];
        }
        for (row, bi) in self.rows.iter().zip(b.iter_mut()) {
            let c = &self.free[row.block];
            let limit = match row.bound {
                Bound::Stroke { leg, up } => {
                    let room = if up { followers.up } else { followers.down };
                    row.limit
                        .min(room[leg] + followers.rate * self.ends[row.block])
                }
                Bound::Rate => row.limit,
            };
            *bi = limit
                - (0..3)
                    .map(|i| row.coefficient[i] * c[row.index[i]])
                    .sum::<f64>();
        }
    }
}

fn dot(a: &[f64; NX], b: &[f64; NX]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cueing::params::{Algorithm, CueingParams};
    use crate::cueing::predictive::qp::blocks_of;
    use crate::cueing::predictive::{linearised_workspace, weights, RATE_SHARE};
    use crate::test_numbers::Numbers;

    /// The planner's program, with the default parameters.
    fn program() -> (Condensed, Workspace) {
        let params = CueingParams {
            algorithm: Algorithm::Predictive,
            gravity: 9.81,
            ..CueingParams::default()
        };
        let model = Continuous::new(params.gravity, params.head_height);
        let geometry = params.geometry.build().unwrap();
        let workspace = linearised_workspace(
            &geometry,
            params.stroke_margin,
            RATE_SHARE * params.rate_fraction * params.v_max,
        );
        let (_, lengths) = blocks_of(params.period);
        (
            Condensed::new(&model, &weights(&params), &workspace, lengths),
            workspace,
        )
    }

    /// Per row of `a`, its columns.
    fn columns_of_rows(a: &CscMatrix<f64>) -> Vec<Vec<usize>> {
        let mut rows = vec![Vec::new(); a.m];
        for column in 0..a.n {
            for at in a.colptr[column]..a.colptr[column + 1] {
                rows[a.rowval[at]].push(column);
            }
        }
        rows
    }

    /// The rate rows are the Jacobian's coefficients on their block's rates and the slack,
    /// no more (no rounding dust where zeros belong); a stroke row has none on the rates
    /// after its block's; every workspace row has the slack.
    #[test]
    fn the_rate_rows_are_the_jacobian_on_their_block_rates() {
        let (program, workspace) = program();
        let slack = program.variables() - 1;
        let rows = columns_of_rows(&program.a);
        let (mut rate_rows, mut stroke_rows) = (0, 0);
        for (row, columns) in program.rows.iter().zip(&rows) {
            assert_eq!(columns.last(), Some(&slack));
            let rates = &columns[..columns.len() - 1];
            match row.bound {
                Bound::Rate => {
                    rate_rows += 1;
                    let leg = workspace
                        .jacobian
                        .iter()
                        .position(|j| j.map(f64::abs) == row.coefficient.map(f64::abs))
                        .unwrap();
                    let expected = workspace.jacobian[leg].iter().filter(|&&c| c != 0.0);
                    assert_eq!(rates.len(), expected.count(), "{columns:?}");
                    assert!(rates.iter().all(|&j| j / NU == row.block), "{columns:?}");
                }
                Bound::Stroke { .. } => {
                    stroke_rows += 1;
                    assert!(rates.iter().all(|&j| j / NU <= row.block), "{columns:?}");
                }
            }
        }
        let blocks = program.blocks();
        assert_eq!(stroke_rows, 6 * blocks);
        assert_eq!(rate_rows, 6 * (blocks - 1));
        assert_eq!(program.constraints(), rows.len());
        eprintln!(
            "{} variables, {} rows, {} nonzeros in A ({} in the rate rows), {} in P's upper \
             triangle",
            program.variables(),
            program.constraints(),
            program.a.nnz(),
            rows.iter()
                .zip(&program.rows)
                .filter(|(_, row)| row.bound == Bound::Rate)
                .map(|(c, _)| c.len())
                .sum::<usize>(),
            program.p.nnz()
        );
    }

    /// The followers' room changes the stroke rows' right-hand sides only, each to the
    /// smaller of the workspace's room and the followers' at the row's block end; the cost
    /// and the rate rows stay as they are.
    #[test]
    fn the_followers_room_bounds_the_stroke_rows_only() {
        let (mut program, _) = program();
        let mut numbers = Numbers(0x00f0_11e5);
        let forecast = vec![[0.0; NW]; program.blocks()];
        let (n, m) = (program.variables(), program.constraints());
        let (mut tightened, mut loose) = (0, 0);
        for _ in 0..20 {
            let x0: [f64; NX] = std::array::from_fn(|_| numbers.range(-0.05, 0.05));
            let room = FollowerRoom {
                up: std::array::from_fn(|_| numbers.range(-0.01, 0.05)),
                down: std::array::from_fn(|_| numbers.range(-0.01, 0.05)),
                rate: numbers.range(0.0, 0.3),
            };
            let (mut q0, mut b0) = (vec![0.0; n], vec![0.0; m]);
            program.write(&mut q0, &mut b0, &x0, &forecast, &FollowerRoom::NONE);
            let (mut q, mut b) = (vec![0.0; n], vec![0.0; m]);
            program.write(&mut q, &mut b, &x0, &forecast, &room);
            assert_eq!(q, q0);
            for (i, row) in program.rows.iter().enumerate() {
                let expected = match row.bound {
                    Bound::Rate => b0[i],
                    Bound::Stroke { leg, up } => {
                        let own = if up { room.up[leg] } else { room.down[leg] };
                        let followers = own + room.rate * program.ends[row.block];
                        // b is the limit less the free response's part.
                        let free = row.limit - b0[i];
                        if followers < row.limit {
                            tightened += 1;
                        } else {
                            loose += 1;
                        }
                        row.limit.min(followers) - free
                    }
                };
                assert!(
                    (b[i] - expected).abs() <= 1e-15,
                    "row {i}: {} {expected}",
                    b[i]
                );
            }
            assert_eq!(b[m - 1], b0[m - 1]);
        }
        assert!(tightened > 100 && loose > 100, "{tightened} {loose}");
    }

    /// The accelerations read from random rates, run through the blocks' models from a
    /// random state, give the state those rates at each block's end, and rest at the last.
    #[test]
    fn the_accelerations_give_the_solution_rates() {
        let (mut program, _) = program();
        let mut numbers = Numbers(0x0007_a7e5);
        for _ in 0..20 {
            let x0: [f64; NX] = std::array::from_fn(|_| numbers.range(-0.5, 0.5));
            let forecast = vec![[0.0; NW]; program.blocks()];
            let (mut q, mut b) = (
                vec![0.0; program.variables()],
                vec![0.0; program.constraints()],
            );
            program.write(&mut q, &mut b, &x0, &forecast, &FollowerRoom::NONE);
            let z: Vec<f64> = (0..program.variables())
                .map(|_| numbers.range(-0.3, 0.3))
                .collect();
            let mut x = x0;
            for k in 0..program.blocks() {
                let u = program.accelerations(&z, k);
                x = program.holds[k].step(&x, &u, &forecast[k]);
                for (input, &rate) in RATE_OF_INPUT.iter().enumerate() {
                    let expected = if k + 1 < program.blocks() {
                        z[k * NU + input]
                    } else {
                        0.0
                    };
                    assert!((x[rate] - expected).abs() < 1e-12, "{k} {input}");
                }
            }
        }
    }
}
