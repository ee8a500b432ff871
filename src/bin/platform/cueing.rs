//! `platform cueing`: a vehicle's recorded cues through the whole chain in process (washout,
//! plant and controller at 1 ms), the perceived-cue metrics of SPEC §9, and the tuning of
//! the washout's gains on those manoeuvres.

use std::fmt::Write as _;
use std::path::Path;

use clap::Args;

use pneumatic_platform::control::{CascadeParams, ControlMode};
use pneumatic_platform::cueing::evaluation::{
    evaluate, Chain, Manoeuvre, ManoeuvreMetrics, VEHICLE_CSV_HEADER, WARMUP,
};
use pneumatic_platform::cueing::metrics::AXES;
use pneumatic_platform::cueing::tuning::{dominant_axis, dominant_ratio, tune, KNOBS};
use pneumatic_platform::cueing::CueingParams;
use pneumatic_platform::fmi2::FmuModel;
use pneumatic_platform::fmus::CueingFmu;
use pneumatic_platform::plant::PlantParams;

use crate::failure::{Failure, Outcome};
use crate::output::Output;
use crate::parameters::{self, Assignment, Setting};

/// The manoeuvres (by file stem) whose cue is sustained, judged on their dominant axis.
const SUSTAINED: [&str; 2] = ["braking", "step_steer"];

const AFTER_HELP: &str = "\
FILE.csv (--vehicle): columns time,f_x,f_y,f_z,omega_x,omega_y,omega_z (s, m/s2, rad/s; ISO
8855 vehicle axes at the driver's head), e.g. from `platform-cosim vehicle-cues`.
--set: any parameter of MotionCueing.fmu by its FMI name (gravity=9.81 for a vehicle model
with g = 9.81).

With --json: one object with \"axes\", \"manoeuvres\" and \"units\" (the unit of each
metric by its name). Exit status: 0 done; 2 a bad command line or input (an option, a vehicle
CSV, a parameter the model refuses); 1 a failed evaluation or write. A closed stdout pipe ends
the command quietly with 0.";

#[derive(Args, Debug)]
#[command(
    about = "A vehicle's recorded cues through washout, plant and controller in process: the \
             perceived-cue metrics, and tuning of the washout's gains",
    after_long_help = AFTER_HELP
)]
pub struct CueingArgs {
    /// A manoeuvre's vehicle cues as CSV (see below); repeatable
    #[arg(long = "vehicle", value_name = "FILE.csv", required = true)]
    vehicles: Vec<String>,

    /// A parameter of MotionCueing.fmu by its FMI name, e.g. gravity=9.81; repeatable
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_setting)]
    sets: Vec<Setting<CueingFmu>>,

    /// Tune the washout's gains on the manoeuvres, then evaluate the tuned gains
    #[arg(long)]
    tune: bool,

    /// How many evaluations of the chain the tuning may spend
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1600,
        requires = "tune",
        value_parser = clap::value_parser!(u32).range(1..)
    )]
    evaluations: u32,

    /// The metrics as JSON with units
    #[arg(long)]
    json: bool,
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
    let mut fmu = CueingFmu::new_default();
    for setting in sets {
        setting.apply(&mut fmu);
    }
    fmu.params()
        .validate()
        .map_err(|e| Failure::usage(format!("--set: MotionCueing refuses it: {e}")))?;
    for setting in sets {
        setting
            .check_range()
            .map_err(|e| Failure::usage(format!("--set: {e}")))?;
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

pub fn run(args: CueingArgs) -> Outcome {
    let manoeuvres: Vec<Manoeuvre> = args
        .vehicles
        .iter()
        .map(|p| read(p))
        .collect::<Result<_, _>>()?;
    let cueing = with_parameters(&args.sets)?;
    let mut out = Output::stdout();
    let mut chain = Chain {
        cueing,
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    if args.tune {
        let sustained: Vec<bool> = manoeuvres
            .iter()
            .map(|m| SUSTAINED.contains(&m.name.as_str()))
            .collect();
        let tuned = tune(&manoeuvres, &sustained, &chain, args.evaluations)
            .map_err(|e| Failure::runtime(format!("the tuning failed: {e}")))?;
        let mut text = format!(
            "tuned in {} evaluations of the chain: objective {:.4}\n",
            tuned.evaluations, tuned.objective
        );
        for knob in KNOBS {
            let _ = writeln!(text, "  {} = {}", knob.name, (knob.get)(&tuned.params));
        }
        out.write_text(&text)?;
        chain.cueing = tuned.params;
    }
    let results: Vec<ManoeuvreMetrics> = manoeuvres
        .iter()
        .map(|m| evaluate(m, &chain))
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
            "{}: summed perceived error {:.3} (no motion {:.3}, ratio {:.2}); peak stroke used {:.1} mm ({:.0} %), heave used {:.1} mm, guard active {:.2} s ({:.1} %), end-stop contacts {}",
            r.name,
            moving,
            still,
            moving / still,
            1e3 * r.peak_stroke_used,
            100.0 * r.peak_stroke_fraction,
            1e3 * r.peak_heave_used,
            r.guard_active_time,
            100.0 * r.guard_active_fraction,
            r.end_stop_contacts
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
