//! `platform cueing`: a vehicle's recorded cues through the whole chain in process (the cueing,
//! by default the predictive planner or with `--set algorithm=1` the classical washout, plant
//! and controller at 1 ms), the perceived-cue metrics of SPEC §9, and the objective the tuning
//! of either algorithm minimises on those manoeuvres (`--objective`, one line of candidate
//! parameters in, one JSON line out; the search is the campaign `campaigns/cueing_tuning.toml`
//! or `campaigns/predictive_tuning.toml`, issues 20 and 22).

use std::fmt::Write as _;
use std::io::{BufRead, Write as _};
use std::path::Path;

use clap::Args;

use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::cueing::evaluation::{
    evaluate_master_chained, evaluate_with, Chain, Manoeuvre, ManoeuvreMetrics, NoMotion,
    VEHICLE_CSV_HEADER, WARMUP,
};
use pneumatic_platform::cueing::metrics::AXES;
use pneumatic_platform::cueing::random_drive::random_manoeuvre;
use pneumatic_platform::cueing::tuning::{
    dominant_axis, dominant_ratio, knobs_of, manoeuvre_cost, objective, summed_ratio,
};
use pneumatic_platform::cueing::CueingParams;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::CueingFmu;
use pneumatic_platform::plant::PlantParams;

use crate::failure::{Failure, Outcome};
use crate::output::{warn, Output};
use crate::parameters::{self, Assignment, Setting};

/// The manoeuvres (by file stem) whose cue is sustained, judged on their dominant axis.
const SUSTAINED: [&str; 2] = ["braking", "step_steer"];

/// What `--tune` says now that the search is a campaign.
const TUNE_MOVED: &str = "--tune: the tuning is a campaign now (issue 20: CMA-ES over the \
manoeuvre library, each generation evaluated in parallel): run\n    \
.venv/bin/python -m platform_cosim.campaign campaigns/cueing_tuning.toml\n(docs/cueing-tuning.md; \
list your manoeuvres and recorded drives there; `platform cueing --objective` evaluates its \
objective for given parameters)";

const AFTER_HELP: &str = "\
FILE.csv (--vehicle): columns time,f_x,f_y,f_z,omega_x,omega_y,omega_z (s, m/s2, rad/s; ISO
8855 vehicle axes at the driver's head), e.g. from `platform-cosim vehicle-cues`.
--random-drive SEED (--duration S, default 1800): the seeded random drive of issue 22 (steps of
f_x, f_y within 8 m/s2, f_z within g +- 4, angular velocities within 60 deg/s, held 0.05-2 s,
noise on every 1 ms sample; src/cueing/random_drive.rs) as one more manoeuvre. A 30-minute
drive runs both the cueing and no motion through the chain: several minutes.
--set: any parameter of MotionCueing.fmu by its FMI name (gravity=9.81 for a vehicle model
with g = 9.81). Manoeuvres named braking or step_steer (by file stem) are sustained cues,
judged on their dominant axis too.
--master-step 0.01: the references reach the platform once per 10 ms, as MotionCueing.fmu and
MotionSystem.fmu chained by a master at 10 ms (each step's references held, in cascade_ff moved
towards across the step as MotionSystem does); scored at every 1 ms sample. Without it, the chain
at 1 ms: what CueingChain.fmu computes at any master step (issue 22).

With --json: one object with \"axes\", \"manoeuvres\" and \"units\" (the unit of each
metric by its name).

With --objective: the tuning's objective (src/cueing/tuning.rs; docs/cueing-tuning.md) for
each line of stdin, a candidate: NAME=VALUE assignments separated by blanks, as --set takes
them, applied over the --set ones (an empty line: the --set parameters themselves). For each
line one JSON line on stdout, as soon as it is computed: {\"status\": \"ok\", \"objective\",
\"manoeuvres\": [{\"name\", \"cost\", \"summed_ratio\", \"dominant_ratio\",
\"guard_active_fraction\", \"end_stop_contacts\", \"sustained\"}], \"parameters\": {the
knobs' values, in MotionCueing's units}} (every other number dimensionless), or {\"status\":
\"failed\", \"message\"} for a candidate the model refuses or the chain cannot run. With
--baseline R1,R2,...: each manoeuvre's summed-error ratio held to R (one per --vehicle, in
order; a ratio above it is charged), as the search holds the ratios it starts from.
--objective with --preview: the predictive planner is given each manoeuvre's cues ahead.
--knobs (and the \"parameters\" --objective answers with): those of the algorithm --set
selects, the predictive planner's (the default) or, with algorithm=1, the washout's.
--knobs: the parameters the tuning searches, their ranges and their values with the --set
ones, as JSON, without running anything.

Exit status: 0 done; 2 a bad command line or input (an option, a vehicle CSV, a parameter the
model refuses); 1 a failed evaluation or write (with --objective: a candidate that failed,
after every line was answered). A closed stdout pipe ends the command quietly with 0.
--tune is gone: the tuning is the campaign `campaigns/cueing_tuning.toml` (exit 2, with the
command to run).";

#[derive(Args, Debug)]
#[command(
    about = "A vehicle's recorded cues through the cueing (the predictive planner, or the washout \
             with --set algorithm=1), plant and controller in process: the perceived-cue \
             metrics, and the objective the tuning minimises",
    after_long_help = AFTER_HELP
)]
pub struct CueingArgs {
    /// A manoeuvre's vehicle cues as CSV (see below); repeatable
    #[arg(
        long = "vehicle",
        value_name = "FILE.csv",
        required_unless_present_any = ["knobs", "tune", "random_drive"]
    )]
    vehicles: Vec<String>,

    /// A seeded random drive (steps up to ±8 m/s², ±60°/s, with noise; issue 22) as one more
    /// manoeuvre, named random_drive_SEED
    #[arg(long, value_name = "SEED")]
    random_drive: Option<u64>,

    /// With --random-drive: its length, s
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1800.0,
        requires = "random_drive",
        value_parser = parse_duration
    )]
    duration: f64,

    /// A parameter of MotionCueing.fmu by its FMI name, e.g. gravity=9.81; repeatable
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_setting)]
    sets: Vec<Setting<CueingFmu>>,

    /// The tuning's objective for each candidate on stdin (one line each), one JSON line each
    #[arg(long, conflicts_with_all = ["json", "knobs"])]
    objective: bool,

    /// With --objective: each manoeuvre's summed-error ratio to hold (one per --vehicle)
    #[arg(
        long,
        value_name = "R1,R2,...",
        value_delimiter = ',',
        requires = "objective",
        value_parser = parse_ratio
    )]
    baseline: Vec<f64>,

    /// The parameters the tuning searches, with their ranges, as JSON
    #[arg(long, conflicts_with = "json")]
    knobs: bool,

    /// Gone: the tuning is the campaign campaigns/cueing_tuning.toml (says how to run it)
    #[arg(long, hide = true)]
    tune: bool,

    /// Gone with --tune
    #[arg(long, hide = true, value_name = "N")]
    evaluations: Option<String>,

    /// The metrics as JSON with units
    #[arg(long)]
    json: bool,

    /// Predictive cueing (the default algorithm): give the planner each manoeuvre's cues ahead
    /// (a scripted or recorded drive); without it the planner forecasts them (with
    /// --objective too: the planner's tuning with preview)
    #[arg(long)]
    preview: bool,

    /// The references reach the platform once per master step of SECONDS (a whole multiple
    /// of T_cueing), as MotionCueing.fmu and MotionSystem.fmu chained by a master at that
    /// step; without it every T_cueing, as CueingChain.fmu at any master step
    #[arg(long, value_name = "SECONDS", conflicts_with = "objective", value_parser = parse_step)]
    master_step: Option<f64>,
}

fn parse_step(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(h) if h.is_finite() && h > 0.0 => Ok(h),
        _ => Err(format!(
            "'{text}' is not a step (a finite number of seconds > 0)"
        )),
    }
}

/// The samples of T_cueing in one master step of `h` seconds, if a whole number of them.
fn master_samples(h: Option<f64>, period: f64) -> Result<u64, Failure> {
    let Some(h) = h else { return Ok(1) };
    let samples = (h / period).round();
    if samples < 1.0 || (samples * period - h).abs() > 1e-9 * h || samples > 1e7 {
        return Err(Failure::usage(format!(
            "--master-step {h}: not a whole multiple of T_cueing = {period} s (at most 1e7 of them)"
        )));
    }
    Ok(samples as u64)
}

fn parse_duration(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 && d <= 86_400.0 => Ok(d),
        _ => Err(format!(
            "'{text}' is not a duration (s, > 0 and at most a day)"
        )),
    }
}

fn parse_ratio(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(r) if r.is_finite() && r >= 0.0 => Ok(r),
        _ => Err(format!("'{text}' is not a ratio (a finite number >= 0)")),
    }
}

fn parse_setting(text: &str) -> Result<Setting<CueingFmu>, String> {
    let assignment = Assignment::parse(text)?;
    Setting::<CueingFmu>::parse(&assignment).unwrap_or_else(|| {
        let names: Vec<&'static str> = parameters::names::<CueingFmu>().collect();
        Err(parameters::unknown(
            &assignment.name,
            "MotionCueing has no parameter",
            &names,
        ))
    })
}

/// The washout's parameters with `sets` applied by their FMI names, through the FMU's own
/// declarations (so the names, and nothing else, are MotionCueing.fmu's).
fn with_parameters(sets: &[Setting<CueingFmu>]) -> Result<CueingParams, Failure> {
    parameters_over(CueingFmu::new_default(), sets)
        .map_err(|e| Failure::usage(format!("--set: {e}")))
}

/// `fmu`'s parameters with `sets` applied, validated by the model and range-checked by the
/// declarations; the model's message if it refuses them.
fn parameters_over(
    mut fmu: CueingFmu,
    sets: &[Setting<CueingFmu>],
) -> Result<CueingParams, String> {
    for setting in sets {
        setting.apply(&mut fmu);
    }
    fmu.params()
        .validate()
        .map_err(|e| format!("MotionCueing refuses it: {e}"))?;
    for setting in sets {
        setting.check_range()?;
    }
    Ok(*fmu.params())
}

fn read(path: &str) -> Result<Manoeuvre, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::usage(format!("--vehicle {path}: {e}")))?;
    let name = Path::new(path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(path);
    Manoeuvre::from_csv(name, &text).map_err(|e| {
        Failure::usage(format!(
            "--vehicle {path}: {e} (expected {VEHICLE_CSV_HEADER})"
        ))
    })
}

/// A manoeuvre's metrics with the figures its targets are judged on.
fn with_summary(r: &ManoeuvreMetrics) -> serde_json::Value {
    let (moving, still) = r.summed_error();
    let mut value = serde_json::to_value(r).unwrap_or_default();
    if let Some(object) = value.as_object_mut() {
        object.insert("summed_perceived_error".into(), moving.into());
        object.insert("summed_no_motion".into(), still.into());
        object.insert("dominant_axis".into(), AXES[dominant_axis(r)].into());
        object.insert("dominant_ratio".into(), dominant_ratio(r).into());
    }
    value
}

/// Whether each manoeuvre's cue is sustained (by its name, see [`SUSTAINED`]).
fn sustained(manoeuvres: &[Manoeuvre]) -> Vec<bool> {
    manoeuvres
        .iter()
        .map(|m| SUSTAINED.contains(&m.name.as_str()))
        .collect()
}

/// `--knobs`: the searched parameters, their ranges (the search's bounds) and their values.
fn write_knobs(cueing: &CueingParams, out: &mut Output) -> Outcome {
    let knobs: Vec<serde_json::Value> = knobs_of(cueing)
        .iter()
        .map(|k| {
            let unit = CueingFmu::variables()
                .iter()
                .find(|v| v.name == k.name)
                .and_then(|v| match v.kind {
                    pneumatic_platform::fmi::VariableKind::Real { unit, .. } => unit,
                    _ => None,
                })
                .unwrap_or("1");
            serde_json::json!({
                "name": k.name,
                "min": k.range.0,
                "max": k.range.1,
                "value": (k.get)(cueing),
                "unit": unit,
            })
        })
        .collect();
    out.write_json(&serde_json::json!({
        "knobs": knobs,
        "units": {"min": "the knob's unit", "max": "the knob's unit", "value": "the knob's unit"},
    }))
}

/// One candidate's answer under `--objective`: the objective and its parts, or why not.
/// What `--objective` evaluates every candidate on: the manoeuvres, their no-motion cues
/// (computed once), which are sustained, and whether the planner is given them ahead.
struct Library<'a> {
    manoeuvres: &'a [Manoeuvre],
    no_motion: &'a [Option<NoMotion>],
    sustained: &'a [bool],
    preview: bool,
}

fn objective_line(
    line: &str,
    base: &CueingFmu,
    chain: &Chain,
    library: &Library,
    baseline: &[f64],
) -> Result<serde_json::Value, String> {
    let Library {
        manoeuvres,
        no_motion,
        sustained,
        preview,
    } = *library;
    let sets: Vec<Setting<CueingFmu>> = line
        .split_whitespace()
        .map(parse_setting)
        .collect::<Result<_, _>>()?;
    let chain = Chain {
        cueing: parameters_over(base.clone(), &sets)?,
        ..*chain
    };
    let metrics: Vec<ManoeuvreMetrics> = manoeuvres
        .iter()
        .zip(no_motion)
        .map(|(m, still)| match still {
            Some(still) if still.fits(m, &chain) => evaluate_with(m, &chain, still, preview),
            _ => {
                NoMotion::of(m, &chain).and_then(|still| evaluate_with(m, &chain, &still, preview))
            }
        })
        .zip(manoeuvres)
        .map(|(r, m)| r.map_err(|e| format!("{}: {e}", m.name)))
        .collect::<Result<_, _>>()?;
    let parts: Vec<serde_json::Value> = metrics
        .iter()
        .zip(sustained)
        .enumerate()
        .map(|(i, (m, &sustained))| {
            serde_json::json!({
                "name": m.name,
                "cost": manoeuvre_cost(m, sustained, baseline.get(i).copied()),
                "summed_ratio": summed_ratio(m),
                "dominant_ratio": dominant_ratio(m),
                "guard_active_fraction": m.guard_active_fraction,
                "end_stop_contacts": m.end_stop_contacts,
                "sustained": sustained,
            })
        })
        .collect();
    let parameters: serde_json::Map<String, serde_json::Value> = knobs_of(&chain.cueing)
        .iter()
        .map(|k| (k.name.to_owned(), (k.get)(&chain.cueing).into()))
        .collect();
    let value = objective(&metrics, sustained, baseline);
    if !value.is_finite() {
        return Err(format!("the objective is not finite ({value})"));
    }
    Ok(serde_json::json!({
        "status": "ok",
        "objective": value,
        "manoeuvres": parts,
        "parameters": parameters,
    }))
}

/// `--objective`: every line of stdin answered with one JSON line, flushed at once (a search
/// may keep the process and feed it candidates one at a time).
fn run_objective(
    sets: &[Setting<CueingFmu>],
    chain: &Chain,
    manoeuvres: &[Manoeuvre],
    baseline: &[f64],
    preview: bool,
) -> Outcome {
    if !baseline.is_empty() && baseline.len() != manoeuvres.len() {
        return Err(Failure::usage(format!(
            "--baseline: {} ratios for {} manoeuvres (one per --vehicle, in order)",
            baseline.len(),
            manoeuvres.len()
        )));
    }
    let mut base = CueingFmu::new_default();
    for setting in sets {
        setting.apply(&mut base);
    }
    let sustained = sustained(manoeuvres);
    // No motion does not depend on the gains a search moves: run once per manoeuvre for the
    // --set chain (a candidate that changes what it depends on gets its own; one that cannot
    // be run on the --set chain fails there too, and is answered per line).
    let no_motion: Vec<Option<NoMotion>> = manoeuvres
        .iter()
        .map(|m| NoMotion::of(m, chain).ok())
        .collect();
    let stdout = std::io::stdout();
    let mut writer = stdout.lock();
    let mut failed = 0usize;
    for (number, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.map_err(|e| Failure::runtime(format!("cannot read stdin: {e}")))?;
        let answer = objective_line(
            &line,
            &base,
            chain,
            &Library {
                manoeuvres,
                no_motion: &no_motion,
                sustained: &sustained,
                preview,
            },
            baseline,
        )
        .unwrap_or_else(|message| {
            failed += 1;
            warn(&format!("--objective, line {}: {message}", number + 1));
            serde_json::json!({"status": "failed", "message": message})
        });
        writeln!(writer, "{answer}")
            .and_then(|()| writer.flush())
            .map_err(|e| Failure::write("stdout", e))?;
    }
    if failed > 0 {
        return Err(Failure::runtime(format!(
            "--objective: {failed} candidate(s) failed (their lines say why)"
        )));
    }
    Ok(())
}

pub fn run(args: CueingArgs) -> Outcome {
    if args.tune || args.evaluations.is_some() {
        return Err(Failure::usage(TUNE_MOVED));
    }
    let cueing = with_parameters(&args.sets)?;
    let mut out = Output::stdout();
    if args.knobs {
        return write_knobs(&cueing, &mut out);
    }
    let mut manoeuvres: Vec<Manoeuvre> = args
        .vehicles
        .iter()
        .map(|p| read(p))
        .collect::<Result<_, _>>()?;
    if let Some(seed) = args.random_drive {
        manoeuvres.push(random_manoeuvre(
            seed,
            args.duration,
            cueing.period,
            cueing.gravity,
        ));
    }
    let chain = Chain {
        cueing,
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    if args.objective {
        return run_objective(
            &args.sets,
            &chain,
            &manoeuvres,
            &args.baseline,
            args.preview,
        );
    }
    let samples = master_samples(args.master_step, chain.cueing.period)?;
    let results: Vec<ManoeuvreMetrics> = manoeuvres
        .iter()
        .map(|m| {
            evaluate_master_chained(m, &chain, &NoMotion::of(m, &chain)?, args.preview, samples)
        })
        .collect::<Result<_, _>>()
        .map_err(|e| Failure::runtime(format!("the evaluation failed: {e}")))?;
    if args.json {
        return out.write_json(&serde_json::json!({
            "units": {
                "rms_perceived_error": "m/s2 for f_*, rad/s for omega_*",
                "false_cue_time": "s",
                "peak_stroke_used": "m",
                "peak_heave_used": "m",
                "guard_active_time": "s",
            },
            "axes": AXES,
            "manoeuvres": results.iter().map(with_summary).collect::<Vec<_>>(),
        }));
    }
    let mut text = String::new();
    for r in &results {
        let (moving, still) = r.summed_error();
        let axis = dominant_axis(r);
        let _ = writeln!(
            text,
            "{}: dominant axis {}: perceived error {:.0} % of no motion's",
            r.name,
            AXES[axis],
            100.0 * dominant_ratio(r)
        );
        let _ = writeln!(
            text,
            "{}: summed perceived error {:.3} (no motion {:.3}, ratio {:.2}); peak stroke used {:.1} mm ({:.0} %), heave used {:.1} mm, guard active {:.2} s ({:.1} %), end-stop contacts {}, stroke-margin violations {}, leg-speed violations {}, solver fallbacks {}",
            r.name,
            moving,
            still,
            moving / still,
            1e3 * r.peak_stroke_used,
            100.0 * r.peak_stroke_fraction,
            1e3 * r.peak_heave_used,
            r.guard_active_time,
            100.0 * r.guard_active_fraction,
            r.end_stop_contacts,
            r.stroke_margin_violations,
            r.leg_speed_violations,
            r.solver_fallbacks
        );
        for (axis, (c, n)) in AXES.iter().zip(r.cueing.iter().zip(&r.no_motion)) {
            let _ = writeln!(
                text,
                "    {axis:8} RMS perceived error {:.4} (no motion {:.4}), correlation {:+.2}, false cues {:.2} s",
                c.rms_perceived_error, n.rms_perceived_error, c.correlation, c.false_cue_time
            );
        }
    }
    out.write_text(&text)
}
