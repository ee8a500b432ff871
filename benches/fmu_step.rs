//! Cost of one communication step where users pay it: through the exported C functions of
//! the packaged shared libraries (loaded with dlopen, as an FMI master does), plus the
//! closed loop's real-time factor in process and through the C ABI, and the plant's Newton
//! iterations.
//!
//! Run with `cargo build --release --workspace && cargo bench --bench fmu_step`. A std-only
//! harness: each per-call figure is the median of 21 timed batches of 20,000 steps, each
//! closed-loop figure the median of 5 whole 40 s runs; the spread (quartiles of the batches,
//! or the range of the runs) is printed beside it, because the machine is shared.
//!
//! `cargo bench --bench fmu_step -- NAME` runs only the rows whose name contains `NAME`
//! (e.g. `plant`, `controller`, `loop`), which is what a profiler wants to look at.

#[path = "../tests/support/fmi3_host.rs"]
mod fmi3_host;
#[path = "../tests/support/fmi_host.rs"]
mod fmi_host;

use std::ffi::c_int;
use std::time::Instant;

use fmi3_host::{fmi3_value_references, Instance3, Library3};
use fmi_host::{value_references, CoSimulation, Instance, Library, OK};
use pneumatic_platform::closed_loop::{ClosedLoop, Run};
use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::fmi::fmi3::types::{Fmi3Status, FMI3_TRUE};
use pneumatic_platform::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};
use pneumatic_platform::plant::PlantParams;

/// Communication step, s: the paper's inner sample period.
const H: f64 = 0.001;

/// How much to measure, and which rows.
struct Harness {
    /// `cargo test` runs benches too (without `--bench`): then only check that every row
    /// loads and steps, in a few iterations.
    quick: bool,
    filter: Option<String>,
    rows: Vec<String>,
}

/// A median with the spread it was taken from.
struct Figure {
    median: f64,
    low: f64,
    high: f64,
}

impl Figure {
    /// Median and quartiles (`quartiles`) or extremes of `samples`.
    fn of(mut samples: Vec<f64>, quartiles: bool) -> Self {
        samples.sort_by(f64::total_cmp);
        let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
        let (low, high) = if quartiles {
            (at(0.25), at(0.75))
        } else {
            (at(0.0), at(1.0))
        };
        Figure {
            median: at(0.5),
            low,
            high,
        }
    }
}

impl Harness {
    fn from_args() -> Self {
        let args: Vec<String> = std::env::args().skip(1).collect();
        Harness {
            quick: !args.iter().any(|a| a == "--bench"),
            filter: args.into_iter().find(|a| !a.starts_with('-')),
            rows: Vec::new(),
        }
    }

    fn wants(&self, name: &str) -> bool {
        self.filter
            .as_ref()
            .is_none_or(|f| name.contains(f.as_str()))
    }

    /// Nanoseconds per call of `step`: after one untimed batch (warm caches, settled
    /// transients), the median and quartiles of the timed batches.
    fn per_call(&self, mut step: impl FnMut(usize)) -> Figure {
        let (batches, per_batch) = if self.quick { (1, 10) } else { (21, 20_000) };
        let mut k = 0;
        for _ in 0..per_batch {
            step(k);
            k += 1;
        }
        let samples = (0..batches)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..per_batch {
                    step(k);
                    k += 1;
                }
                start.elapsed().as_nanos() as f64 / per_batch as f64
            })
            .collect();
        Figure::of(samples, true)
    }

    /// Seconds per simulated second of whole closed-loop runs of `steps` steps each (`run`
    /// builds the loop and returns a stepping closure), median and range over 5 runs.
    fn per_simulated_second<S: FnMut()>(&self, mut run: impl FnMut() -> S) -> Figure {
        let (runs, steps) = if self.quick {
            (1, 100)
        } else {
            (5, Run::Sine.steps(H))
        };
        let samples = (0..runs)
            .map(|_| {
                let mut step = run();
                let start = Instant::now();
                for _ in 0..steps {
                    step();
                }
                start.elapsed().as_secs_f64() / (steps as f64 * H)
            })
            .collect();
        Figure::of(samples, false)
    }

    fn row_ns(&mut self, name: &str, figure: &Figure, target: &str) {
        self.rows.push(format!(
            "{name:<52} {:>9.1} ns  [{:.1} – {:.1}]  {target}",
            figure.median, figure.low, figure.high
        ));
    }

    fn row_loop(&mut self, name: &str, figure: &Figure, target: &str) {
        self.rows.push(format!(
            "{name:<52} {:>9.3} ms per simulated s = {:>6.0} x real time  [{:.3} – {:.3} ms]  {target}",
            figure.median * 1e3,
            1.0 / figure.median,
            figure.low * 1e3,
            figure.high * 1e3
        ));
    }

    fn print(&self) {
        if self.quick {
            println!("(a quick check that every row runs, not a measurement: use `cargo bench`)");
        }
        println!("{:<52} {:>12}  [spread]  target", "row", "median");
        for row in &self.rows {
            println!("{row}");
        }
    }
}

fn main() {
    let mut harness = Harness::from_args();
    let plant_lib = Library::plant();
    let controller_lib = Library::controller();

    if harness.wants("plant: SetReal 3") {
        let figure = bench_plant(&harness, &plant_lib);
        harness.row_ns(
            "plant: SetReal 3 + DoStep 1 ms + GetReal 6",
            &figure,
            "<= 400 ns",
        );
    }
    for mode in ControlMode::ALL {
        let name = format!("controller {}: SetReal 9 + DoStep + GetReal 3", mode.name());
        if harness.wants(&name) {
            let figure = bench_controller(&harness, &controller_lib, mode);
            harness.row_ns(&name, &figure, "<= 150 ns");
        }
    }
    let motion_system_lib = Library::motion_system();
    for (samples, target) in [(1, "<= 250 ns"), (10, "(comparison)")] {
        let name = format!("MotionSystem cascade_ff: SetReal 3 + DoStep {samples} ms + GetReal 6");
        if harness.wants(&name) {
            let figure = bench_motion_system(&harness, &motion_system_lib, samples);
            harness.row_ns(&name, &figure, target);
        }
    }
    let name = "MotionSystem cascade_ff FMI 3: SetFloat64 3 + DoStep 1 ms + GetFloat64 6";
    if harness.wants(name) {
        let figure = bench_motion_system3(&harness, &Library3::motion_system());
        harness.row_ns(name, &figure, "as FMI 2 (+- 5 %)");
    }
    let name = "MotionCueing: SetReal 6 + DoStep 1 ms + GetReal 3";
    if harness.wants(name) {
        let figure = bench_cueing(&harness, &Library::motion_cueing());
        harness.row_ns(name, &figure, "<= 100 ns");
    }
    let name = "MotionCueing FMI 3: SetFloat64 6 + DoStep 1 ms + GetFloat64 3";
    if harness.wants(name) {
        let figure = bench_cueing3(&harness, &Library3::motion_cueing());
        harness.row_ns(name, &figure, "as FMI 2 (+- 5 %)");
    }
    let mode = ControlMode::CascadeFeedforward;
    let name = format!("loop in process: 40 s sine, {}", mode.name());
    if harness.wants(&name) {
        let figure = harness.per_simulated_second(|| {
            let controller = CascadeParams::with_mode(mode);
            let mut closed = ClosedLoop::new(PlantParams::default(), controller, H).unwrap();
            move || {
                let reference = Run::Sine.reference(closed.time());
                std::hint::black_box(closed.step(reference).unwrap());
            }
        });
        harness.row_loop(&name, &figure, ">= 10000 x");
    }
    let name = format!("loop through the C ABI: 40 s sine, {}", mode.name());
    if harness.wants(&name) {
        let figure = harness.per_simulated_second(|| {
            let mut cosim = CoSimulation::new(&plant_lib, &controller_lib, mode.to_fmi(), "bench");
            move || {
                let t = cosim.step_index as f64 * cosim.step_size;
                std::hint::black_box(cosim.step(Run::Sine.reference(t).to_array()));
            }
        });
        harness.row_loop(&name, &figure, "(comparison)");
    }
    if harness.wants("plant FK Newton iterations") {
        for mode in ControlMode::ALL {
            let (mean, max, certified) = fk_iterations(&harness, mode);
            harness.rows.push(format!(
                "plant FK Newton iterations per step, 40 s sine, {:<10}  mean {mean:.3}, max {max}; \
                 {:.1} % of steps certified without evaluating the landing pose",
                mode.name(),
                100.0 * certified
            ));
        }
    }
    harness.print();
}

/// `sin(ω·k·h)` for k = 0, 1, 2, … by rotation, so the timed loops measure the FMU rather
/// than libm (the drift over a benchmark's 440,000 steps is ~1e-11).
struct Sine {
    sin: f64,
    cos: f64,
    step_sin: f64,
    step_cos: f64,
}

impl Sine {
    fn new(omega: f64) -> Self {
        let (step_sin, step_cos) = (omega * H).sin_cos();
        Sine {
            sin: 0.0,
            cos: 1.0,
            step_sin,
            step_cos,
        }
    }

    /// `(sin, cos)` of `ω·k·h`, then k + 1.
    fn next_pair(&mut self) -> (f64, f64) {
        let pair = (self.sin, self.cos);
        self.next();
        pair
    }

    fn next(&mut self) -> f64 {
        let value = self.sin;
        (self.sin, self.cos) = (
            self.sin * self.step_cos + self.cos * self.step_sin,
            self.cos * self.step_cos - self.sin * self.step_sin,
        );
        value
    }
}

/// The plant alone, driven by a slow valve sine that keeps the pistons moving (inside their
/// limits), so every step integrates, solves the forward kinematics and measures.
fn bench_plant(harness: &Harness, library: &Library) -> Figure {
    let plant = Instance::initialized::<PlantFmu>(library, "bench-plant", |_| {});
    let inputs = value_references::<PlantFmu>(&["u[1]", "u[2]", "u[3]"]);
    let outputs = value_references::<PlantFmu>(&["q[1]", "q[2]", "q[3]", "roll", "pitch", "heave"]);
    let mut y = [0.0f64; 6];
    let mut sine = Sine::new(0.82);
    let mut worst = OK;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * H;
        let phase = sine.next();
        let u = [0.2 * phase, -0.1 * phase, 0.1 * phase];
        let status = (library.set_real)(plant.component, inputs.as_ptr(), 3, u.as_ptr());
        let status = status.max((library.do_step)(plant.component, t, H, 1));
        let status = status.max((library.get_real)(
            plant.component,
            outputs.as_ptr(),
            6,
            y.as_mut_ptr(),
        ));
        worst = worst.max(status);
        std::hint::black_box((status, &y));
    });
    // Checked after timing, so that a failing call is never timed as a fast one.
    assert_eq!(worst, OK, "a plant call failed during the benchmark");
    assert!(y.iter().all(|v| v.is_finite()));
    figure
}

/// MotionSystem in `cascade_ff`, fed the sine reference, stepped `samples` inner samples per
/// communication step: the whole closed loop per call.
fn bench_motion_system(harness: &Harness, library: &Library, samples: usize) -> Figure {
    type M = MotionSystemFmu;
    let mode_vr = value_references::<M>(&["mode"]);
    let fmi_mode: c_int = ControlMode::CascadeFeedforward.to_fmi();
    let system = Instance::initialized::<M>(library, "bench-motion-system", |c| {
        assert_eq!(c.set_integer(&mode_vr, &[fmi_mode]), OK);
    });
    let inputs = value_references::<M>(&["roll_ref", "pitch_ref", "heave_ref"]);
    let outputs = value_references::<M>(&["q[1]", "q[2]", "q[3]", "roll", "pitch", "heave"]);
    let h = samples as f64 * H;
    let mut y = [0.0f64; 6];
    let mut worst = OK;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * h;
        let r = Run::Sine.reference(t).to_array();
        let status = (library.set_real)(system.component, inputs.as_ptr(), 3, r.as_ptr());
        let status = status.max((library.do_step)(system.component, t, h, 1));
        let status = status.max((library.get_real)(
            system.component,
            outputs.as_ptr(),
            6,
            y.as_mut_ptr(),
        ));
        worst = worst.max(status);
        std::hint::black_box((status, &y));
    });
    assert_eq!(worst, OK, "a MotionSystem call failed during the benchmark");
    assert!(y.iter().all(|v| v.is_finite()));
    figure
}

/// The vehicle cues of the MotionCueing rows, step after step (the tests' `vehicle_cues`:
/// braking at 0.3 g, hard weaving at 0.6 g with its rates, a rough road), by rotation.
struct CueProfile {
    brake: Sine,
    weave: Sine,
    road: Sine,
    swell: Sine,
    phase: (f64, f64),
}

impl CueProfile {
    fn new() -> Self {
        CueProfile {
            brake: Sine::new(0.7),
            weave: Sine::new(1.3),
            road: Sine::new(2.0),
            swell: Sine::new(0.5),
            phase: 0.4f64.sin_cos(),
        }
    }

    fn next(&mut self) -> [f64; 6] {
        let g = 9.80665;
        let (b, cb) = self.brake.next_pair();
        let (w, cw) = self.weave.next_pair();
        let (r, _) = self.road.next_pair();
        let (_, m) = self.swell.next_pair();
        let (sin_phase, cos_phase) = self.phase;
        [
            -0.3 * g * b,
            0.6 * g * w,
            g + 5.0 * r * m,
            0.6 * (cw * cos_phase - w * sin_phase),
            0.3 * cb,
            0.25 * w,
        ]
    }
}

/// MotionCueing fed a vehicle profile (the tests' `vehicle_cues`: braking at 0.3 g, hard
/// weaving at 0.6 g with its rates, a rough road), so the tilt followers, the high-passes
/// and the workspace guard do their normal work (the guard scales back now and then), one
/// washout sample per step; the three references read back.
fn bench_cueing(harness: &Harness, library: &Library) -> Figure {
    type M = CueingFmu;
    // The classical washout (the default is the planner, benched in benches/predictive_cueing.rs).
    let algorithm = value_references::<M>(&["algorithm"]);
    let cueing = Instance::initialized::<M>(library, "bench-cueing", |c| {
        assert_eq!(c.set_integer(&algorithm, &[1]), OK);
    });
    let inputs = value_references::<M>(&fmi_host::CUEING_INPUTS);
    let outputs = value_references::<M>(&["roll_ref", "pitch_ref", "heave_ref"]);
    let mut profile = CueProfile::new();
    let mut y = [0.0f64; 3];
    let mut worst = OK;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * H;
        let cues = profile.next();
        let status = (library.set_real)(cueing.component, inputs.as_ptr(), 6, cues.as_ptr());
        let status = status.max((library.do_step)(cueing.component, t, H, 1));
        let status = status.max((library.get_real)(
            cueing.component,
            outputs.as_ptr(),
            3,
            y.as_mut_ptr(),
        ));
        worst = worst.max(status);
        std::hint::black_box((status, &y));
    });
    assert_eq!(worst, OK, "a MotionCueing call failed during the benchmark");
    assert!(y.iter().all(|v| v.is_finite()));
    figure
}

/// The controller alone in `mode`, fed the sine reference, a measured pose that follows it
/// and fixed strokes: joint mode solves the inverse kinematics every 1 ms step, the cascade
/// modes once per 60 ms.
fn bench_controller(harness: &Harness, library: &Library, mode: ControlMode) -> Figure {
    let mode_vr = value_references::<ControllerFmu>(&["mode"]);
    let fmi_mode: c_int = mode.to_fmi();
    let controller = Instance::initialized::<ControllerFmu>(library, "bench-controller", |c| {
        assert_eq!(c.set_integer(&mode_vr, &[fmi_mode]), OK);
    });
    let inputs = value_references::<ControllerFmu>(&fmi_host::CONTROLLER_INPUTS);
    let outputs = value_references::<ControllerFmu>(&fmi_host::CONTROL_OUTPUTS);
    let mut u = [0.0f64; 3];
    // The sine run's reference: amplitude · sin(0.82 t).
    let mut sine = Sine::new(0.82);
    let [roll, pitch, heave] = Run::Sine.amplitude();
    let mut worst = OK;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * H;
        let s = sine.next();
        // The measured pose follows the reference, as on a tracking platform: a fixed
        // measurement would wind the task integrator up until it clamps at the workspace
        // edge, which is neither the normal load nor an OK step.
        let values = [
            roll * s,
            pitch * s,
            heave * s,
            0.25,
            0.25,
            0.25,
            roll * s,
            pitch * s,
            heave * s,
        ];
        let status = (library.set_real)(controller.component, inputs.as_ptr(), 9, values.as_ptr());
        let status = status.max((library.do_step)(controller.component, t, H, 1));
        let status = status.max((library.get_real)(
            controller.component,
            outputs.as_ptr(),
            3,
            u.as_mut_ptr(),
        ));
        worst = worst.max(status);
        std::hint::black_box((status, &u));
    });
    assert_eq!(worst, OK, "a controller call failed during the benchmark");
    assert!(u.iter().all(|v| v.is_finite()));
    figure
}

/// Mean and largest number of Newton iterations of the plant's forward kinematics per step
/// over the in-process 40 s sine run in `mode`, and the share of steps whose one Newton step
/// was certified converged (no evaluation of the mechanism besides the warm start).
fn fk_iterations(harness: &Harness, mode: ControlMode) -> (f64, u32, f64) {
    let steps = if harness.quick {
        100
    } else {
        Run::Sine.steps(H)
    };
    let controller = CascadeParams::with_mode(mode);
    let mut closed = ClosedLoop::new(PlantParams::default(), controller, H).unwrap();
    let (mut total, mut max, mut certified) = (0u64, 0u32, 0u64);
    for _ in 0..steps {
        let reference = Run::Sine.reference(closed.time());
        closed.step(reference).unwrap();
        let n = closed.plant().last_fk_iterations();
        total += u64::from(n);
        max = max.max(n);
        certified += u64::from(n == 1 && closed.plant().last_fk_evaluations() == 0);
    }
    (
        total as f64 / steps as f64,
        max,
        certified as f64 / steps as f64,
    )
}

/// [`bench_motion_system`] at 1 ms through the FMI 3.0 library: the same values, the q array
/// read as one variable with nValues = 6 in all.
fn bench_motion_system3(harness: &Harness, library: &Library3) -> Figure {
    type M = MotionSystemFmu;
    let mode_vr = fmi3_value_references::<M>(&["mode"]);
    let fmi_mode = ControlMode::CascadeFeedforward.to_fmi();
    let system = Instance3::initialized::<M>(library, "bench-motion-system-3", |c| {
        assert_eq!(c.set_i32(&mode_vr, &[fmi_mode]), Fmi3Status::Ok);
    });
    let inputs = fmi3_value_references::<M>(&["roll_ref", "pitch_ref", "heave_ref"]);
    let outputs = fmi3_value_references::<M>(&["q[1]", "q[2]", "q[3]", "roll", "pitch", "heave"]);
    let mut y = [0.0f64; 6];
    let mut worst = Fmi3Status::Ok;
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    let i = system.instance;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * H;
        let r = Run::Sine.reference(t).to_array();
        let s1 = (library.set_float64)(i, inputs.as_ptr(), inputs.len(), r.as_ptr(), 3);
        let s2 = (library.do_step)(
            i,
            t,
            H,
            FMI3_TRUE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        let s3 = (library.get_float64)(i, outputs.as_ptr(), outputs.len(), y.as_mut_ptr(), 6);
        for status in [s1, s2, s3] {
            if status != Fmi3Status::Ok {
                worst = status;
            }
        }
        std::hint::black_box((s3, &y));
    });
    assert_eq!(
        worst,
        Fmi3Status::Ok,
        "an FMI 3 MotionSystem call failed during the benchmark"
    );
    assert!(y.iter().all(|v| v.is_finite()));
    figure
}

/// [`bench_cueing`] through the FMI 3.0 library: the same cues, the same three references.
fn bench_cueing3(harness: &Harness, library: &Library3) -> Figure {
    type M = CueingFmu;
    // The classical washout, as in [`bench_cueing`].
    let algorithm = fmi3_value_references::<M>(&["algorithm"]);
    let cueing = Instance3::initialized::<M>(library, "bench-cueing-3", |c| {
        assert_eq!(c.set_i32(&algorithm, &[1]), Fmi3Status::Ok);
    });
    let inputs = fmi3_value_references::<M>(&fmi_host::CUEING_INPUTS);
    let outputs = fmi3_value_references::<M>(&["roll_ref", "pitch_ref", "heave_ref"]);
    let mut profile = CueProfile::new();
    let mut y = [0.0f64; 3];
    let mut worst = Fmi3Status::Ok;
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    let i = cueing.instance;
    let figure = harness.per_call(|k| unsafe {
        let t = k as f64 * H;
        let cues = profile.next();
        let s1 = (library.set_float64)(i, inputs.as_ptr(), inputs.len(), cues.as_ptr(), 6);
        let s2 = (library.do_step)(
            i,
            t,
            H,
            FMI3_TRUE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        let s3 = (library.get_float64)(i, outputs.as_ptr(), outputs.len(), y.as_mut_ptr(), 3);
        for status in [s1, s2, s3] {
            if status != Fmi3Status::Ok {
                worst = status;
            }
        }
        std::hint::black_box((s3, &y));
    });
    assert_eq!(
        worst,
        Fmi3Status::Ok,
        "an FMI 3 MotionCueing call failed during the benchmark"
    );
    assert!(y.iter().all(|v| v.is_finite()));
    figure
}
