//! Clarabel, built once from the program and given a new right-hand side each update.
//!
//! Settings, and why: presolve and zero-dropping off (Clarabel refuses in-place data updates
//! otherwise); no time limit (a time-dependent answer would break the same-bits guarantees);
//! an iteration budget instead, beyond which the plan falls back (see `fallback`); quiet.
//! (Chordal decomposition, which would forbid updates too, exists only with the `sdp`
//! feature, not enabled.)

use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
};

use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;
use clarabel::timers::Timers;

/// The interior-point iterations one update may take.
pub const ITERATION_BUDGET: u32 = 40;

/// Clarabel's defaults are 1e-8: a plan needs far less, and each iteration is a
/// factorisation and two solves of the KKT system, most of the time of an update. The duality
/// gap to 1e-4 of the cost (in threshold units) and the residuals to 1e-6 (of a stroke's
/// metre): measured on the four manoeuvres (`platform cueing --set algorithm=2`, with and
/// without preview) against 1e-6 and 1e-7, no summed-error ratio moved by more than 0.004,
/// and on a 5-minute random drive (`cargo bench --bench predictive_cueing -- --minutes 5`,
/// side by side on the loaded machine) the update's CPU time fell 10 % (p50 1.52 → 1.38 ms,
/// p99.9 2.81 → 2.61 ms) with at most 14 iterations instead of 16. The planner re-solves
/// every 10 ms from the state then; an optimum 1e-4 closer would not be felt.
const GAP_TOLERANCE: f64 = 1e-4;
const FEASIBILITY_TOLERANCE: f64 = 1e-6;
/// No iterative refinement of the KKT solves. Profiled on the random drive (perf, issue 22),
/// the refinement steps (a product with the full KKT matrix and a solve each) were 40 % of
/// an update; without them the update's p50 fell from 2.2 to 1.4 ms with the same
/// iterations (14 at most) and no failed solve. Termination is judged on the residuals of
/// the unregularised program, not on the KKT solves, so a plan Clarabel calls solved meets
/// the tolerances above either way (the test `the_condensed_program_has_the_sparse_optimum`
/// holds the plans to the sparse optimum). Static regularisation stays on: the Hessian is
/// only semidefinite in some directions.
const REFINEMENT: bool = false;

pub struct QpSolver {
    solver: DefaultSolver<f64>,
}

/// Why a solve gave no plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolveFailure {
    /// Clarabel's status (not solved within the budget, infeasible, numerical trouble).
    Status(SolverStatus),
    /// Solved, but a number of the solution is not finite.
    NotFinite,
}

impl std::fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveFailure::Status(status) => write!(f, "the QP solver ended with {status:?}"),
            SolveFailure::NotFinite => write!(f, "the QP solution is not finite"),
        }
    }
}

fn settings(budget: u32) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(budget)
        .time_limit(f64::INFINITY)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .tol_gap_abs(GAP_TOLERANCE)
        .tol_gap_rel(GAP_TOLERANCE)
        .tol_feas(FEASIBILITY_TOLERANCE)
        .iterative_refinement_enable(REFINEMENT)
        .build()
        .unwrap_or_default()
}

/// Clarabel's timers, nested so that a solve allocates nothing.
///
/// Clarabel 0.11 times each solve under a "solve" timer at the root of its `Timers`, and resets
/// that root timer first: the reset drops the sub-timers beneath it ("IP iteration" and its own
/// "kkt update", "kkt solve", ...), and the next solve inserts them again, which allocates
/// one hash table: one heap allocation per solve, with no setting to turn timing off. Started
/// under an outer timer that is never stopped nor reset, the solve's timers become children of
/// that one instead of the root: the root "solve" Clarabel resets stays empty, and the tables
/// beneath the outer timer keep their capacity from the first solve on. Only Clarabel's
/// reported `solve_time` changes meaning (the outer timer's running total since the solver
/// was built), and the planner reads it nowhere. So the time limit must stay infinite (see
/// `settings`): a finite one would end every solve after that much running time. The
/// benchmark counts from the first step: 0 allocations in the 30-minute drive.
fn timers_that_keep_their_maps() -> Timers {
    let mut timers = Timers::default();
    timers.start_as_current("predictive cueing");
    timers
}

impl QpSolver {
    /// The solver of the program `½ zᵀ P z + qᵀ z` subject to `A z + s = b`, `s` in
    /// `cones` (its KKT buffers allocated here, once) with an iteration budget.
    pub fn new(
        p: &CscMatrix<f64>,
        q: &[f64],
        a: &CscMatrix<f64>,
        b: &[f64],
        cones: &[SupportedConeT<f64>],
        budget: u32,
    ) -> Result<QpSolver, String> {
        let mut solver = DefaultSolver::new(p, q, a, b, cones, settings(budget))
            .map_err(|e| format!("the QP solver refuses the program: {e}"))?;
        if !solver.is_data_update_allowed() {
            return Err("the QP solver would not take data updates".into());
        }
        solver.timers = Some(timers_that_keep_their_maps());
        // One solve here, on the program as built, creates the timers' tables, so the first
        // update after initialisation allocates nothing either. Clarabel does not warm-start:
        // the solves after this one give the same bits as without it.
        solver.solve();
        Ok(QpSolver { solver })
    }

    /// Solves with the linear cost `q` and the right-hand side `b`; the primal solution.
    pub fn solve(&mut self, q: &Vec<f64>, b: &Vec<f64>) -> Result<&[f64], SolveFailure> {
        self.solver
            .update_q(q)
            .and_then(|()| self.solver.update_b(b))
            .map_err(|_| SolveFailure::Status(SolverStatus::Unsolved))?;
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            status => return Err(SolveFailure::Status(status)),
        }
        let x = &self.solver.solution.x;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(SolveFailure::NotFinite);
        }
        Ok(x)
    }

    /// The iterations of the last solve.
    pub fn iterations(&self) -> u32 {
        self.solver.info.iterations
    }
}
