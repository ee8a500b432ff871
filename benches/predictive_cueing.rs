//! Real time of predictive cueing (MotionCueing `algorithm` = 2, issue 22), measured on a
//! seeded 30-minute random drive (src/cueing/random_drive.rs: vehicle cues up to ±8 m/s² and
//! ±60°/s, held 0.05–2 s, with noise on every sample; the drive `platform cueing
//! --random-drive SEED` and tests/cueing_random_drive.rs run through the chain), the planner
//! alone at T_cueing = 1 ms:
//! - the time of each update that re-plans (every 10 ms: the forecast, the right-hand side,
//!   Clarabel's solve, the plan's first sample): p50, p99.9 and max;
//! - the average cost per 1 ms step (re-plans included);
//! - heap allocations per step after initialisation (a counting global allocator), and per
//!   re-plan;
//! - solver fallbacks and the interior-point iterations.
//!
//! Run with `cargo bench --bench predictive_cueing` (`-- --minutes N` for a shorter drive,
//! `-- --seed N` for another drive than seed 1).
//! Timings on a shared machine: run it when it is idle, and read p99.9 and max as upper
//! bounds.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use pneumatic_platform::cueing::predictive::{PredictiveCueing, ITERATION_BUDGET};
use pneumatic_platform::cueing::random_drive::RandomDrive;
use pneumatic_platform::cueing::{Algorithm, CueingParams};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// This thread's CPU time, s: what the update cost, not counting the time the shared
/// machine gave other processes while it ran (the wall time counts that too).
fn thread_cpu() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec to write; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let index = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[index.min(sorted.len() - 1)]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `cargo test` runs benches with no `--bench`: a short drive then.
    let quick = !args.iter().any(|a| a == "--bench");
    let minutes: f64 = args
        .iter()
        .position(|a| a == "--minutes")
        .and_then(|i| args.get(i + 1))
        .and_then(|m| m.parse().ok())
        .unwrap_or(if quick { 0.05 } else { 30.0 });
    let seed: u64 = args
        .iter()
        .position(|a| a == "--seed")
        .and_then(|i| args.get(i + 1))
        .and_then(|m| m.parse().ok())
        .unwrap_or(1);
    let params = CueingParams {
        algorithm: Algorithm::Predictive,
        gravity: 9.81,
        ..CueingParams::default()
    };
    let period = params.period;
    let mut planner = PredictiveCueing::new(params, 0.0).expect("the default planner builds");
    let steps = (minutes * 60.0 / period) as u64;
    let mut drive = RandomDrive::new(seed, 9.81);
    let mut replan_times = Vec::with_capacity((steps / 10 + 1) as usize);
    let mut replan_cpu = Vec::with_capacity((steps / 10 + 1) as usize);
    let cpu_start = thread_cpu();
    let (mut step_allocations, mut replan_allocations, mut replans) = (0u64, 0u64, 0u64);
    // Solves per interior-point iteration count: deterministic, unlike the times, so a
    // change of settings can be judged on a loaded machine by how its tail moves.
    let mut by_iterations = [0u64; ITERATION_BUDGET as usize + 1];
    let started = Instant::now();
    let mut last_report = Instant::now();
    for k in 0..steps {
        let noisy = drive.next_cues(period);
        let solves = planner.solves();
        let allocations = ALLOCATIONS.load(Ordering::Relaxed);
        let (t0, c0) = (Instant::now(), thread_cpu());
        planner.do_step(k as f64 * period, period, &noisy);
        let elapsed = t0.elapsed().as_secs_f64();
        let cpu = thread_cpu() - c0;
        let allocated = ALLOCATIONS.load(Ordering::Relaxed) - allocations;
        step_allocations += allocated;
        if planner.solves() > solves {
            // Vec::push within capacity: no allocation counted here.
            replan_times.push(elapsed);
            replan_cpu.push(cpu);
            replan_allocations += allocated;
            replans += 1;
            by_iterations[(planner.iterations() as usize).min(ITERATION_BUDGET as usize)] += 1;
        }
        if last_report.elapsed().as_secs_f64() > 10.0 {
            eprintln!(
                "  {:.0} % of the drive ({:.0} s simulated)",
                100.0 * k as f64 / steps as f64,
                k as f64 * period
            );
            last_report = Instant::now();
        }
    }
    let total = started.elapsed().as_secs_f64();
    let total_cpu = thread_cpu() - cpu_start;
    replan_times.sort_by(|a, b| a.total_cmp(b));
    replan_cpu.sort_by(|a, b| a.total_cmp(b));
    println!("predictive cueing, {minutes} min random drive (seed {seed}), {steps} steps of {period} s, {replans} re-plans (every 10 ms, horizon 1.09 s in 12 blocks)");
    println!(
        "  update with re-plan: p50 {:.3} ms, p99.9 {:.3} ms, max {:.3} ms",
        1e3 * percentile(&replan_times, 0.5),
        1e3 * percentile(&replan_times, 0.999),
        1e3 * replan_times.last().copied().unwrap_or(0.0)
    );
    println!(
        "  the same in CPU time: p50 {:.3} ms, p99.9 {:.3} ms, max {:.3} ms",
        1e3 * percentile(&replan_cpu, 0.5),
        1e3 * percentile(&replan_cpu, 0.999),
        1e3 * replan_cpu.last().copied().unwrap_or(0.0)
    );
    println!(
        "  average per 1 ms step: {:.1} us wall, {:.1} us CPU (real-time factor {:.1} wall)",
        1e6 * total / steps as f64,
        1e6 * total_cpu / steps as f64,
        steps as f64 * period / total
    );
    println!(
        "  heap allocations after initialisation: {:.2} per step, {:.1} per re-plan ({} in all)",
        step_allocations as f64 / steps as f64,
        replan_allocations as f64 / replans.max(1) as f64,
        step_allocations
    );
    let iterations_at = |share: f64| {
        let wanted = (share * replans as f64).ceil() as u64;
        let mut seen = 0;
        by_iterations
            .iter()
            .position(|&n| {
                seen += n;
                seen >= wanted.max(1)
            })
            .unwrap_or(0)
    };
    let most = by_iterations.iter().rposition(|&n| n > 0).unwrap_or(0);
    println!(
        "  solver fallbacks {} of {} solves; interior-point iterations p50 {}, p99.9 {}, max {}",
        planner.fallbacks(),
        planner.solves(),
        iterations_at(0.5),
        iterations_at(0.999),
        most
    );
}
