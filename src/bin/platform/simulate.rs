//! `platform simulate`: the in-process closed loop (plant and controller at one communication
//! step, the master order of the two-FMU co-simulation) on one of the paper's runs or on a
//! reference of one's own, with the FMUs' parameters set by their FMI names.

use std::path::PathBuf;

use clap::{ArgGroup, Args, ValueEnum};

use pneumatic_platform::closed_loop::{
    simulate_reference, steps_to, write_csv, Record, ReferenceTable, Run, RunMetrics,
};
use pneumatic_platform::control::ControlMode;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, PlantFmu, LARGEST_STABLE_STEP};
use pneumatic_platform::kinematics::Pose;

use crate::args::{non_negative_seconds, positive_seconds};
use crate::failure::{Failure, Outcome};
use crate::output::{warn, with_units, Output};
use crate::parameters::{self, Assignment, Setting};

/// The most communication points a run may record (176 bytes each: 350 MB), so that a
/// mistyped `--stop-time` or `--step` is refused at once instead of filling the memory.
const MAX_RECORDS: usize = 2_000_000;

const AFTER_HELP: &str = "\
Reference CSV (--reference): UTF-8 text, LF or CRLF line ends. The first non-blank line is the
header time,roll,pitch,heave; every other non-blank line is one sample of 4 values in SI units
(s, rad, rad, m; heave from the home pose), separated by commas. A value is a plain decimal
number such as 0, -0.25, .5 or 1e-3: no quotes, no '_', no empty value, nothing but finite
numbers (nan, inf and overflowing values are refused). Spaces and tabs around a value and
blank lines anywhere are ignored, as is a UTF-8 byte-order mark. The first row is at time 0,
times increase strictly, at least two rows. An error names the file and line. Between rows
the reference moves linearly; after the last row it holds the last row's value.

Rows recorded: a run of --stop-time T at --step H records the communication points
t_k = k*H for k = 0 .. N-1, N = T/H where that is whole to 1e-9 (|T/H - round(T/H)| <=
1e-9 * max(round(T/H), 1)), else T/H rounded up; at least 1. So 26 s at 1 ms is 26000 rows,
the last at 25.999 s.

Output: without --json, the metrics as text on stdout. With --json, one JSON object on stdout:
\"run\" (pulse, sine or reference), \"mode\", the metrics (\"plateau_error\" and
\"joint_plateau_error\" for the pulse run; for every run \"rms_error\" and \"max_error\" per
axis, the reference minus the true pose, over the rows with t >= \"metrics_from\": 0 s for the pulse run,
10 s for the sine run, --metrics-from for a reference), \"step_size\", \"stop_time\", and
\"units\": for each key, the unit of every number under it (the innermost listed key
decides: plateau_error.heave is in units.heave, m). With --csv -, the CSV goes to stdout and
the text metrics to stderr; --json then is refused (stdout carries the CSV alone). The CSV has
the header time,roll_ref,pitch_ref,heave_ref,roll,pitch,heave,roll_true,pitch_true,heave_true,
q[1],q[2],q[3],q_ref[1],q_ref[2],q_ref[3],u[1],u[2],u[3] (SI units, u in V; roll..heave
measured, *_true the true pose, q the strokes, u the valve commands), each value the shortest
decimal that reads back as the exact 64-bit float.

Exit status: 0 done; 2 a bad command line or input (an option, the reference CSV, a
parameter the model refuses); 1 the run or a write failed. A closed stdout pipe ends the
command quietly with 0.";

#[derive(Args, Debug)]
#[command(
    about = "Run the closed loop in process on one of the paper's runs or a reference CSV",
    after_long_help = AFTER_HELP,
    group(ArgGroup::new("reference_source").required(true).args(["run", "reference"])),
)]
pub struct SimulateArgs {
    /// One of the paper's runs: pulse (heave pulses of 30 mm, 26 s) or sine (4 deg roll and
    /// pitch, 40 mm heave at 0.82 rad/s, 40 s)
    #[arg(long, value_enum)]
    run: Option<PaperRun>,

    /// A reference of one's own: a CSV with the header time,roll,pitch,heave (s, rad, rad, m)
    #[arg(long, value_name = "FILE.csv")]
    reference: Option<PathBuf>,

    /// The loops the controller closes [default: cascade, as CascadeController.fmu]; the
    /// same as --set mode=1|2|3
    #[arg(long, value_enum)]
    mode: Option<Mode>,

    /// A parameter of PneumaticPlatform.fmu or CascadeController.fmu by its FMI name (one
    /// both declare, such as stroke or u_max, sets both), e.g. --set stroke=0.5 --set
    /// 'K_I[3]=2' --set design=2; repeatable
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = LoopSetting::parse)]
    sets: Vec<LoopSetting>,

    /// Communication step, s (finite, > 0); beyond 0.003 s the loop loses accuracy and a
    /// warning says so
    #[arg(
        long,
        value_name = "H",
        default_value_t = 0.001,
        value_parser = positive_seconds,
        allow_negative_numbers = true
    )]
    step: f64,

    /// End of the run, s [default: the paper run's length, or the reference's last time];
    /// the run records ceil(T/H) steps (T/H rounded up unless whole to 1e-9; see below)
    #[arg(long, value_name = "T", value_parser = positive_seconds, allow_negative_numbers = true)]
    stop_time: Option<f64>,

    /// With --reference: start of the window of the RMS and largest errors, s [default: 0];
    /// at most the last recorded time
    #[arg(
        long,
        value_name = "T",
        value_parser = non_negative_seconds,
        conflicts_with = "run",
        allow_negative_numbers = true
    )]
    metrics_from: Option<f64>,

    /// Write every communication point as CSV to FILE, or to stdout with '-'
    #[arg(long, value_name = "FILE|-")]
    csv: Option<String>,

    /// The metrics as JSON with units (see below)
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum PaperRun {
    Pulse,
    Sine,
}

impl From<PaperRun> for Run {
    fn from(run: PaperRun) -> Self {
        match run {
            PaperRun::Pulse => Run::Pulse,
            PaperRun::Sine => Run::Sine,
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Mode {
    /// Joint control only (mode=1)
    Joint,
    /// The paper's task-space cascade (mode=2)
    Cascade,
    /// The cascade with the reference followed by one reference model on every leg (mode=3)
    #[value(name = "cascade_ff")]
    CascadeFf,
}

impl From<Mode> for ControlMode {
    fn from(mode: Mode) -> Self {
        match mode {
            Mode::Joint => ControlMode::Joint,
            Mode::Cascade => ControlMode::Cascade,
            Mode::CascadeFf => ControlMode::CascadeFeedforward,
        }
    }
}

/// A `--set` on the loop: the parameter in each FMU that declares it.
#[derive(Clone)]
struct LoopSetting {
    name: String,
    plant: Option<Setting<PlantFmu>>,
    controller: Option<Setting<ControllerFmu>>,
}

impl std::fmt::Debug for LoopSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name)
    }
}

impl LoopSetting {
    fn parse(text: &str) -> Result<Self, String> {
        let assignment = Assignment::parse(text)?;
        let plant = Setting::<PlantFmu>::parse(&assignment).transpose()?;
        let controller = Setting::<ControllerFmu>::parse(&assignment).transpose()?;
        if plant.is_none() && controller.is_none() {
            let names: Vec<&'static str> = parameters::names::<PlantFmu>()
                .chain(parameters::names::<ControllerFmu>())
                .collect();
            return Err(parameters::unknown(
                &assignment.name,
                "neither PneumaticPlatform nor CascadeController has a parameter",
                &names,
            ));
        }
        Ok(Self {
            name: assignment.name,
            plant,
            controller,
        })
    }
}

/// Where the reference comes from.
enum Source {
    Paper(Run),
    Table(ReferenceTable),
}

impl Source {
    fn of(args: &SimulateArgs) -> Result<Self, Failure> {
        match (args.run, &args.reference) {
            (Some(run), _) => Ok(Source::Paper(run.into())),
            (None, Some(path)) => Ok(Source::Table(read_reference(path)?)),
            // clap requires one of the two.
            (None, None) => Err(Failure::usage("give --run or --reference")),
        }
    }

    fn reference(&self, t: f64) -> Pose {
        match self {
            Source::Paper(run) => run.reference(t),
            Source::Table(table) => table.at(t),
        }
    }

    /// The run's length when `--stop-time` is not given, s.
    fn duration(&self) -> f64 {
        match self {
            Source::Paper(run) => run.duration(),
            Source::Table(table) => table.last_time(),
        }
    }

    /// The paper run's own metrics, or the tracking metrics of a reference.
    fn metrics(&self, mode: &str, records: &[Record], metrics_from: Option<f64>) -> RunMetrics {
        match self {
            Source::Paper(run) => RunMetrics::compute(*run, mode, records),
            Source::Table(_) => {
                RunMetrics::tracking("reference", mode, records, metrics_from.unwrap_or(0.0))
            }
        }
    }
}

pub fn run(args: SimulateArgs) -> Outcome {
    let csv_to_stdout = args.csv.as_deref() == Some("-");
    if args.json && csv_to_stdout {
        return Err(Failure::usage(
            "--json cannot be used with --csv -: stdout then carries the CSV; write the CSV to \
             a file or leave out --json",
        ));
    }
    let source = Source::of(&args)?;
    let (plant, controller) = parameters_of(&args)?;
    let stop_time = args.stop_time.unwrap_or(source.duration());
    let steps = check_steps(stop_time, args.step, &controller)?;
    check_metrics_from(args.metrics_from, steps, args.step, stop_time)?;
    // Created before the run, so a path that cannot be written fails at once.
    let mut csv = args.csv.as_deref().map(Output::create).transpose()?;
    warn_of_limits(&args, &source, stop_time);

    let records = simulate_reference(
        |t| source.reference(t),
        steps,
        *plant.params(),
        *controller.params(),
        args.step,
    )
    .map_err(|e| Failure::runtime(format!("the run failed: {e}")))?;
    if let Some(csv) = csv.as_mut() {
        csv.write_with(|w| write_csv(w, &records))?;
    }

    let metrics = source.metrics(controller.params().mode.name(), &records, args.metrics_from);
    if args.json {
        let mut value = serde_json::to_value(&metrics)
            .map_err(|e| Failure::runtime(format!("cannot format the JSON: {e}")))?;
        if let Some(object) = value.as_object_mut() {
            if let Some(path) = &args.reference {
                object.insert("reference".into(), path.display().to_string().into());
            }
            object.insert("step_size".into(), args.step.into());
            object.insert("stop_time".into(), stop_time.into());
        }
        return Output::stdout().write_json(&with_units(value, UNITS));
    }
    // stdout carries the CSV alone when it is the CSV's destination.
    let mut out = if csv_to_stdout {
        Output::stderr()
    } else {
        Output::stdout()
    };
    out.write_text(&metrics_text(&metrics, &args, stop_time))
}

/// Warnings of a run that will be less than the user may expect: a step beyond the one the
/// loop was measured accurate at, a paper run cut before its metric windows.
fn warn_of_limits(args: &SimulateArgs, source: &Source, stop_time: f64) {
    if args.step > LARGEST_STABLE_STEP * (1.0 + 1e-9) {
        warn(&format!(
            "--step {} s is longer than {LARGEST_STABLE_STEP} s: the joint loops close at the \
             communication step and see the measurements held for a whole step; the loop was \
             measured stable and accurate up to {LARGEST_STABLE_STEP} s, from 5 ms it \
             oscillates and from 10 ms it hits its end stops",
            args.step
        ));
    }
    if let Source::Paper(run) = source {
        if stop_time < run.duration() {
            warn(&format!(
                "--stop-time {stop_time} s ends the {run} run before its {} s: a metric whose \
                 window the run does not reach is NaN (null in JSON)",
                run.duration()
            ));
        }
    }
}

/// The unit of each key of the JSON (see [`with_units`]).
const UNITS: &[(&str, &str)] = &[
    ("roll", "rad"),
    ("pitch", "rad"),
    ("heave", "m"),
    ("joint_plateau_error", "m"),
    ("metrics_from", "s"),
    ("step_size", "s"),
    ("stop_time", "s"),
];

fn read_reference(path: &std::path::Path) -> Result<ReferenceTable, Failure> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::usage(format!("--reference {shown}: {e}")))?;
    ReferenceTable::parse_csv(&text).map_err(|e| {
        Failure::usage(format!(
            "--reference {shown}:{}: {} (the format: platform simulate --help)",
            e.line, e.message
        ))
    })
}

/// Both FMUs' parameters: the defaults, the mode, then each `--set` in the order given;
/// checked as the FMUs check them at fmi2ExitInitializationMode, with their messages.
fn parameters_of(args: &SimulateArgs) -> Result<(PlantFmu, ControllerFmu), Failure> {
    let mut plant = PlantFmu::new_default();
    let mut controller = ControllerFmu::new_default();
    if let Some(mode) = args.mode {
        if args.sets.iter().any(|s| s.name == "mode") {
            return Err(Failure::usage(
                "--mode and --set mode=... both choose the mode; give one of them",
            ));
        }
        let mut params = *controller.params();
        params.mode = mode.into();
        controller = ControllerFmu::with_params(params);
    }
    for setting in &args.sets {
        if let Some(s) = &setting.plant {
            s.apply(&mut plant);
        }
        if let Some(s) = &setting.controller {
            s.apply(&mut controller);
        }
    }
    plant
        .initialize(0.0)
        .map_err(|e| Failure::usage(format!("--set: PneumaticPlatform refuses it: {e}")))?;
    controller
        .initialize(0.0)
        .map_err(|e| Failure::usage(format!("--set: CascadeController refuses it: {e}")))?;
    for setting in &args.sets {
        let ranges = [
            setting.plant.as_ref().map(Setting::check_range),
            setting.controller.as_ref().map(Setting::check_range),
        ];
        for range in ranges.into_iter().flatten() {
            range.map_err(|e| Failure::usage(format!("--set: {e}")))?;
        }
    }
    Ok((plant, controller))
}

/// The number of communication steps, refused where the run could not finish in reasonable
/// memory or time.
fn check_steps(stop_time: f64, h: f64, controller: &ControllerFmu) -> Result<usize, Failure> {
    controller
        .check_step_size(h)
        .map_err(|e| Failure::usage(format!("--step: {e}")))?;
    let steps = steps_to(stop_time, h);
    if steps > MAX_RECORDS {
        return Err(Failure::usage(format!(
            "--stop-time {stop_time} s at --step {h} s is {steps} communication steps; a run \
             records at most {MAX_RECORDS}"
        )));
    }
    Ok(steps)
}

/// A window of the RMS and largest errors that holds no record would give NaN metrics, which
/// no one asks for: refused, naming the last time the run records.
fn check_metrics_from(from: Option<f64>, steps: usize, h: f64, stop_time: f64) -> Outcome {
    let Some(from) = from else { return Ok(()) };
    // The time of the last record, as the loop computes it (k·h).
    let last = (steps - 1) as f64 * h;
    if from > last {
        return Err(Failure::usage(format!(
            "--metrics-from {from} s: the run ends at --stop-time {stop_time} s and records up to \
             {last} s, so the window of the metrics would be empty; give a time up to {last} s"
        )));
    }
    Ok(())
}

fn metrics_text(m: &RunMetrics, args: &SimulateArgs, stop_time: f64) -> String {
    use std::fmt::Write as _;
    let mut text = String::new();
    let what = match &args.reference {
        Some(path) => format!("reference {}", path.display()),
        None => format!("run {}", m.run),
    };
    let _ = writeln!(
        text,
        "{what} mode {} (step {} s, {stop_time} s)",
        m.mode, args.step
    );
    if let Some(e) = m.plateau_error {
        let _ = writeln!(
            text,
            "  plateau error: roll {:.4}°  pitch {:.4}°  heave {:.4} mm",
            e.roll.to_degrees(),
            e.pitch.to_degrees(),
            e.heave * 1e3
        );
    }
    if let Some(j) = m.joint_plateau_error {
        let _ = writeln!(
            text,
            "  joint plateau error: {:.5} {:.5} {:.5} mm",
            j[0] * 1e3,
            j[1] * 1e3,
            j[2] * 1e3
        );
    }
    let from = m.metrics_from.unwrap_or(0.0);
    for (label, errors) in [("RMS error", m.rms_error), ("max error", m.max_error)] {
        if let Some(e) = errors {
            let _ = writeln!(
                text,
                "  {label} (t >= {from} s): roll {:.4}°  pitch {:.4}°  heave {:.4} mm",
                e.roll.to_degrees(),
                e.pitch.to_degrees(),
                e.heave * 1e3
            );
        }
    }
    text
}
