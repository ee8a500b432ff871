//! The `platform` command line, run as a user runs it (the built binary): help and version,
//! usage errors with status 2 naming the argument, the reference CSV and its errors, `--set`
//! reaching the models, CSV and JSON output, and write errors with status 1 and one line.
//!
//! Runs are kept short (`--stop-time` of a few seconds at most) for the CI budget.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

use pneumatic_platform::closed_loop::CSV_HEADER;
use serde_json::Value;

/// A reference of 2 s (tests/data/reference_csv/ok_basic.csv, relative to the package root,
/// where cargo runs the tests).
const OK_BASIC: &str = "tests/data/reference_csv/ok_basic.csv";

fn platform(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_platform"))
        .args(args)
        .output()
        .expect("the platform binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A run that must succeed; its stdout.
fn succeed(args: &[&str]) -> String {
    let output = platform(args);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{args:?}: stderr:\n{}",
        stderr(&output)
    );
    stdout(&output)
}

fn json(args: &[&str]) -> Value {
    let text = succeed(args);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{args:?}: {e}:\n{text}"))
}

/// A directory of its own for each test (the tests run in parallel).
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("platform-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_file(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// A slow sine on all three axes sampled every 50 ms for `seconds`: smooth, so its linear
/// interpolation is close to the sine itself.
fn slow_sine_csv(seconds: f64) -> String {
    let mut text = String::from("time,roll,pitch,heave\n");
    let rows = (seconds / 0.05).round() as usize;
    for k in 0..=rows {
        let t = k as f64 * 0.05;
        let s = t.sin();
        text += &format!("{t},{},{},{}\n", 0.03 * s, -0.02 * s, 0.02 * s);
    }
    text
}

/// A short ramp reference in `dir`: 0.1 s of motion, then held. A run of it warns of
/// nothing (a paper run cut short warns that its metrics are NaN).
fn ramp_reference(dir: &std::path::Path) -> String {
    write_file(
        dir,
        "ramp.csv",
        "time,roll,pitch,heave\n0,0,0,0\n0.1,0.01,-0.02,0.004\n",
    )
}

/// Asserts a usage error: status 2, `needles` in stderr, nothing on stdout, no panic.
fn assert_usage_error(args: &[&str], needles: &[&str]) {
    let output = platform(args);
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{args:?}: stderr:\n{err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: {needle:?} not in:\n{err}");
    }
    assert!(!err.contains("panicked"), "{args:?}:\n{err}");
    assert!(stdout(&output).is_empty(), "{args:?}: {}", stdout(&output));
}

// ---- help and version ------------------------------------------------------------------

#[test]
fn every_command_has_help_and_the_tool_a_version() {
    for (args, usage) in [
        (&["--help"][..], "Usage: platform <COMMAND>"),
        (&["help"][..], "Usage: platform <COMMAND>"),
        (&["simulate", "--help"][..], "Usage: platform simulate"),
        (&["help", "simulate"][..], "Usage: platform simulate"),
        (&["analyze", "--help"][..], "Usage: platform analyze"),
        (&["cueing", "--help"][..], "Usage: platform cueing"),
        (&["cueing", "-h"][..], "Usage: platform cueing"),
    ] {
        let text = succeed(args);
        assert!(text.contains(usage), "{args:?}:\n{text}");
        assert!(text.contains("--help"), "{args:?}:\n{text}");
    }
    // The long help documents the formats and the exit codes.
    let simulate = succeed(&["simulate", "--help"]);
    for needle in ["time,roll,pitch,heave", "Exit status", "\"units\"", "--set"] {
        assert!(simulate.contains(needle), "{needle:?} not in:\n{simulate}");
    }
    for command in [&[][..], &["simulate"], &["analyze"], &["cueing"]] {
        for flag in ["--version", "-V"] {
            let args = [command, &[flag]].concat();
            let version = succeed(&args);
            let name = ["platform"]
                .iter()
                .chain(command)
                .copied()
                .collect::<Vec<_>>();
            assert_eq!(
                version.trim(),
                format!("{} {}", name.join("-"), env!("CARGO_PKG_VERSION")),
                "{args:?}"
            );
        }
    }
}

// ---- usage errors: status 2, the argument named ------------------------------------------

#[test]
fn a_bad_command_line_exits_2_naming_the_argument() {
    let cases: &[(&[&str], &[&str])] = &[
        (&[], &["Usage: platform"]),
        (&["frob"], &["'frob'"]),
        (&["--frob"], &["'--frob'"]),
        (&["simulate", "--run", "pulse", "--frob"], &["'--frob'"]),
        (&["simulate"], &["--run", "--reference", "required"]),
        (
            &["simulate", "--run", "pulse", "--run", "sine"],
            &["'--run <RUN>' cannot be used multiple times"],
        ),
        (
            &["simulate", "--run", "pulse", "--json", "--json"],
            &["'--json' cannot be used multiple times"],
        ),
        (
            &[
                "simulate", "--run", "pulse", "--step", "0.001", "--step", "0.002",
            ],
            &["'--step <H>' cannot be used multiple times"],
        ),
        (
            &["simulate", "--run"],
            &["'--run <RUN>'", "a value is required"],
        ),
        (&["simulate", "--run", "walk"], &["'walk'", "'--run <RUN>'"]),
        (
            &["simulate", "--run", "pulse", "--mode", "fast"],
            &["'--mode <MODE>'"],
        ),
        (
            &["simulate", "--run", "pulse", "--step", "0"],
            &["'--step <H>'", "> 0"],
        ),
        (
            &["simulate", "--run", "pulse", "--step", "inf"],
            &["'--step <H>'"],
        ),
        (
            &["simulate", "--run", "pulse", "--step", "1ms"],
            &["'--step <H>'", "not a number"],
        ),
        (
            &["simulate", "--run", "pulse", "--stop-time", "-1"],
            &["'--stop-time <T>'"],
        ),
        (
            &["simulate", "--run", "pulse", "--reference", "x.csv"],
            &["'--run <RUN>' cannot be used with '--reference <FILE.csv>'"],
        ),
        (
            &["simulate", "--run", "pulse", "--metrics-from", "2"],
            &["'--run <RUN>' cannot be used with '--metrics-from <T>'"],
        ),
        (
            &["simulate", "--reference", OK_BASIC, "--metrics-from", "2"],
            &["--metrics-from 2 s", "records up to 1.999 s", "empty"],
        ),
        (
            &[
                "simulate",
                "--reference",
                OK_BASIC,
                "--stop-time",
                "1",
                "--metrics-from",
                "1.5",
            ],
            &["--metrics-from 1.5 s", "--stop-time 1 s"],
        ),
        (
            &["simulate", "--run", "pulse", "--set", "stroke"],
            &["'--set <NAME=VALUE>'", "NAME=VALUE"],
        ),
        (
            &["simulate", "--run", "pulse", "--csv", "-", "--json"],
            &["--json cannot be used with --csv -"],
        ),
        (
            &[
                "simulate", "--run", "pulse", "--mode", "joint", "--set", "mode=1",
            ],
            &["--mode and --set mode"],
        ),
        (
            &["simulate", "--run", "pulse", "--step", "1e9"],
            &["--step", "at most"],
        ),
        (
            &["simulate", "--run", "pulse", "--step", "1e-7"],
            &["--stop-time", "at most"],
        ),
        (&["analyze", "--frob"], &["'--frob'"]),
        (
            &["analyze", "--json", "--json"],
            &["'--json' cannot be used multiple times"],
        ),
        (&["cueing"], &["--vehicle", "required"]),
        (
            &["cueing", "--vehicle", "a.csv", "--evaluations", "3"],
            &["--tune", "campaigns/cueing_tuning.toml"],
        ),
        (
            &["cueing", "--vehicle", "a.csv", "--tune"],
            &["python -m platform_cosim.campaign campaigns/cueing_tuning.toml"],
        ),
        (&["cueing", "--baseline", "1"], &["--objective"]),
        (
            &["cueing", "--vehicle", "a.csv", "--objective", "--json"],
            &["--json", "--objective"],
        ),
        (
            &["cueing", "--vehicle", "/nonexistent/a.csv"],
            &["--vehicle /nonexistent/a.csv"],
        ),
    ];
    for (args, needles) in cases {
        assert_usage_error(args, needles);
    }
}

/// `tests/data/reference_csv/`: the reference CSV cases Python's reader is tested on too.
fn reference_cases_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/reference_csv")
}

#[test]
fn every_shared_reference_csv_case_is_accepted_or_refused_at_its_line() {
    let dir = reference_cases_dir();
    let cases: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("cases.json")).unwrap()).unwrap();
    let bad = cases["bad"].as_object().unwrap();
    let ok = cases["ok"].as_object().unwrap();
    assert!(bad.len() >= 20 && ok.len() >= 5, "{cases}");
    for (name, case) in bad {
        let path = dir.join(name);
        let path = path.to_str().unwrap();
        let at = format!("--reference {path}:{}:", case["line"]);
        let needle = case["contains"].as_str().unwrap();
        assert_usage_error(&["simulate", "--reference", path], &[&at, needle]);
    }
    for (name, case) in ok {
        let path = dir.join(name);
        let output = platform(&[
            "simulate",
            "--reference",
            path.to_str().unwrap(),
            "--csv",
            "-",
        ]);
        assert_eq!(output.status.code(), Some(0), "{name}: {}", stderr(&output));
        // The run lasts until the file's last time, one row per millisecond.
        let last_time = case["last"][0].as_f64().unwrap();
        let rows = csv_rows(&stdout(&output));
        assert_eq!(rows.len(), (last_time / 0.001).round() as usize, "{name}");
        assert_eq!(rows[0][column("time")], 0.0, "{name}");
    }
}

#[test]
fn the_reference_columns_of_the_csv_are_the_files_rows_in_between_linear() {
    // The file a Python test runs through simulate(reference=...) too.
    let path = reference_cases_dir().join("ok_basic.csv");
    let file = std::fs::read_to_string(&path).unwrap();
    let samples: Vec<Vec<f64>> = file
        .lines()
        .skip(1)
        .map(|line| line.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let text = succeed(&[
        "simulate",
        "--reference",
        path.to_str().unwrap(),
        "--mode",
        "cascade_ff",
        "--csv",
        "-",
    ]);
    let rows = csv_rows(&text);
    assert_eq!(rows.len(), 2000);
    let at = |t: f64| {
        rows.iter()
            .find(|r| (r[column("time")] - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no row at {t} s"))
    };
    let axes = ["roll_ref", "pitch_ref", "heave_ref"];
    for sample in &samples[..3] {
        let row = at(sample[0]);
        for (i, axis) in axes.iter().enumerate() {
            assert!(
                (row[column(axis)] - sample[i + 1]).abs() < 1e-12,
                "{axis} at {} s: {} vs {}",
                sample[0],
                row[column(axis)],
                sample[i + 1]
            );
        }
    }
    // Halfway between the rows at 1 s and 2 s.
    let mid = at(1.5);
    for (i, axis) in axes.iter().enumerate() {
        let expected = 0.5 * (samples[2][i + 1] + samples[3][i + 1]);
        assert!((mid[column(axis)] - expected).abs() < 1e-12, "{axis}");
    }
    // The platform follows: cascade_ff ends within 2 mm of the reference's heave.
    let last = rows.last().unwrap();
    assert!(
        (last[column("heave_ref")] - last[column("heave_true")]).abs() < 2e-3,
        "{last:?}"
    );
}

#[test]
fn an_unknown_parameter_name_exits_2_with_the_closest_names() {
    assert_usage_error(
        &["simulate", "--run", "pulse", "--set", "strok=0.5"],
        &["'--set <NAME=VALUE>'", "'strok'", "did you mean stroke"],
    );
    assert_usage_error(
        &["simulate", "--run", "pulse", "--set", "k_i3=1"],
        &["'k_i3'", "K_I[3]"],
    );
    // An output is not a parameter.
    assert_usage_error(
        &["simulate", "--run", "pulse", "--set", "heave_true=1"],
        &["'heave_true'"],
    );
    assert_usage_error(
        &["cueing", "--vehicle", "a.csv", "--set", "gravty=9.81"],
        &["'gravty'", "did you mean gravity"],
    );
}

#[test]
fn a_value_the_model_refuses_exits_2_with_the_models_message() {
    let cases: &[(&str, &[&str])] = &[
        (
            "stroke=-1",
            &["invalid parameter stroke = -1: must be finite and > 0"],
        ),
        ("stroke=nan", &["invalid parameter stroke = NaN"]),
        ("home_stroke=0.6", &["invalid parameter home_stroke = 0.6"]),
        ("K_I[1]=-2", &["invalid parameter K_I[1] = -2"]),
        ("mode=4", &["mode = 4", "min 1, max 3"]),
        ("design=0", &["design = 0"]),
        ("mode=1.5", &["mode", "not an integer"]),
        ("noise_seed=x", &["noise_seed", "not an integer"]),
        ("payload=abc", &["payload", "not a number"]),
    ];
    for (setting, needles) in cases {
        let mut expected = vec!["--set"];
        expected.extend_from_slice(needles);
        assert_usage_error(&["simulate", "--run", "pulse", "--set", setting], &expected);
    }
}

// ---- runs ---------------------------------------------------------------------------------

/// The rows of `--csv -`, each checked to have the header's columns, as numbers.
fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let columns = CSV_HEADER.split(',').count();
    lines
        .map(|line| {
            let row: Vec<f64> = line
                .split(',')
                .map(|v| v.parse().unwrap_or_else(|_| panic!("{line}")))
                .collect();
            assert_eq!(row.len(), columns, "{line}");
            row
        })
        .collect()
}

fn column(name: &str) -> usize {
    CSV_HEADER.split(',').position(|c| c == name).unwrap()
}

#[test]
fn csv_to_stdout_is_the_csv_alone_and_the_metrics_go_to_stderr() {
    let output = platform(&[
        "simulate",
        "--run",
        "pulse",
        "--stop-time",
        "0.25",
        "--csv",
        "-",
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = csv_rows(&stdout(&output));
    assert_eq!(rows.len(), 250);
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - k as f64 * 0.001).abs() < 1e-12, "{row:?}");
    }
    let err = stderr(&output);
    assert!(err.contains("run pulse mode cascade"), "{err}");
    // The run ends before the metric windows: said, not hidden.
    assert!(err.contains("warning") && err.contains("NaN"), "{err}");
}

#[test]
fn a_csv_file_is_written_with_one_row_per_communication_point() {
    let dir = scratch("csv_file");
    let path = dir.join("run.csv");
    let path = path.to_str().unwrap();
    let text = succeed(&[
        "simulate",
        "--run",
        "sine",
        "--step",
        "0.002",
        "--stop-time",
        "0.5",
        "--csv",
        path,
    ]);
    assert!(text.contains("run sine mode cascade"), "{text}");
    let rows = csv_rows(&std::fs::read_to_string(path).unwrap());
    assert_eq!(rows.len(), 250);
    assert!((rows[249][0] - 0.498).abs() < 1e-12);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_reference_is_interpolated_linearly_and_held_after_its_last_row() {
    let dir = scratch("interpolation");
    let path = ramp_reference(&dir);
    let output = platform(&[
        "simulate",
        "--reference",
        &path,
        "--stop-time",
        "0.2",
        "--csv",
        "-",
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let rows = csv_rows(&stdout(&output));
    assert_eq!(rows.len(), 200);
    let (roll, pitch, heave) = (column("roll_ref"), column("pitch_ref"), column("heave_ref"));
    // t = 0.025: a quarter of the way.
    assert!((rows[25][roll] - 0.0025).abs() < 1e-12, "{:?}", rows[25]);
    assert!((rows[25][pitch] + 0.005).abs() < 1e-12, "{:?}", rows[25]);
    assert!((rows[25][heave] - 0.001).abs() < 1e-12, "{:?}", rows[25]);
    // After 0.1 s: held.
    assert_eq!(rows[199][heave], 0.004);
    assert_eq!(rows[150][roll], 0.01);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_smooth_reference_of_ones_own_is_tracked_and_k_i_reaches_the_controller() {
    let dir = scratch("own_reference");
    let path = write_file(&dir, "sine.csv", &slow_sine_csv(5.0));
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--reference",
            &path,
            "--metrics-from",
            "2",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&args)
    };
    let rms = |v: &Value, axis: &str| v["rms_error"][axis].as_f64().unwrap();

    let ff = run(&["--mode", "cascade_ff"]);
    assert_eq!(ff["run"], "reference");
    assert_eq!(ff["mode"], "cascade_ff");
    assert_eq!(ff["metrics_from"], 2.0);
    assert_eq!(ff["stop_time"], 5.0);
    // 20 mm and 30 mrad amplitudes at 1 rad/s, tracked to under 1 % of them: what is left
    // is the reference model's 8 ms delay, A·ω·8 ms/√2 RMS (measured: heave 129 µm, roll
    // 175 µrad, pitch 69 µrad RMS).
    assert!(rms(&ff, "heave") < 2e-4, "{ff}");
    assert!(rms(&ff, "roll") < 3e-4 && rms(&ff, "pitch") < 3e-4, "{ff}");
    assert!(ff["max_error"]["heave"].as_f64().unwrap() < 3e-4, "{ff}");

    // Without the heave integrator the cascade cannot follow heave; roll is unaffected.
    let cascade = run(&[]);
    let no_heave = run(&["--set", "K_I[3]=0"]);
    assert_eq!(cascade["mode"], "cascade");
    assert!(
        rms(&no_heave, "heave") > 2.0 * rms(&cascade, "heave"),
        "{cascade}\n{no_heave}"
    );
    let roll_change = (rms(&no_heave, "roll") - rms(&cascade, "roll")).abs();
    assert!(
        roll_change < 1e-3 * rms(&cascade, "roll"),
        "{cascade}\n{no_heave}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn set_reaches_the_plant_the_controller_and_both() {
    let rows = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--run",
            "pulse",
            "--stop-time",
            "3",
            "--csv",
            "-",
        ];
        args.extend_from_slice(extra);
        let output = platform(&args);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{args:?}: {}",
            stderr(&output)
        );
        csv_rows(&stdout(&output))
    };
    // A plant parameter: the strokes start where they are told.
    let start = rows(&["--set", "initial_stroke[1]=0.26"]);
    assert_eq!(start[0][column("q[1]")], 0.26);
    assert_eq!(start[0][column("q[2]")], 0.25);

    // A parameter both FMUs declare: the controller saturates its command at u_max, which
    // the 30 mm step at 2 s exceeds by default.
    let peak_u = |rows: &[Vec<f64>]| {
        rows.iter()
            .flat_map(|r| [r[column("u[1]")], r[column("u[2]")], r[column("u[3]")]])
            .fold(0.0f64, |m, u| m.max(u.abs()))
    };
    let default = rows(&[]);
    let limited = rows(&["--set", "u_max=1"]);
    assert!(peak_u(&default) > 1.2, "{}", peak_u(&default));
    assert!(
        (peak_u(&limited) - 1.0).abs() < 1e-12,
        "{}",
        peak_u(&limited)
    );

    // A controller parameter by --set and by --mode: the same run, record for record, and
    // not the default cascade's (the step at 2 s lies inside the 3 s).
    let by_set = rows(&["--set", "mode=1"]);
    let by_mode = rows(&["--mode", "joint"]);
    assert_eq!(by_set.len(), 3000);
    assert_eq!(by_set, by_mode);
    assert_ne!(by_set, default);
    let heave = column("heave_true");
    assert!(
        by_set
            .iter()
            .zip(&default)
            .any(|(a, b)| (a[heave] - b[heave]).abs() > 1e-4),
        "joint and cascade move the platform alike"
    );
}

#[test]
fn a_long_step_is_run_with_a_warning() {
    let dir = scratch("long_step");
    let path = ramp_reference(&dir);
    let long = platform(&["simulate", "--reference", &path, "--step", "0.004"]);
    assert_eq!(long.status.code(), Some(0), "{}", stderr(&long));
    let err = stderr(&long);
    assert!(err.contains("platform: warning: --step 0.004 s"), "{err}");
    let short = platform(&["simulate", "--reference", &path, "--step", "0.003"]);
    assert_eq!(short.status.code(), Some(0), "{}", stderr(&short));
    assert!(stderr(&short).is_empty(), "{}", stderr(&short));
    std::fs::remove_dir_all(dir).unwrap();
}

// ---- JSON with units ------------------------------------------------------------------------

/// The unit of the number at `path` (the keys above it): the innermost key `units` lists.
fn unit_of<'a>(units: &'a Value, path: &[String]) -> Option<&'a str> {
    path.iter().rev().find_map(|key| units.get(key)?.as_str())
}

/// Every number in `value` with the keys above it.
fn numbers(value: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                path.push(key.clone());
                numbers(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => items.iter().for_each(|v| numbers(v, path, out)),
        Value::Number(_) => out.push(path.clone()),
        _ => {}
    }
}

fn assert_every_number_has_a_unit(value: &Value) {
    let units = &value["units"];
    assert!(units.is_object(), "no units object:\n{value}");
    let mut found = Vec::new();
    numbers(value, &mut Vec::new(), &mut found);
    assert!(!found.is_empty());
    for path in found.iter().filter(|p| p[0] != "units") {
        assert!(unit_of(units, path).is_some(), "no unit for {path:?}");
    }
}

#[test]
fn json_of_every_run_gives_every_number_its_unit() {
    let pulse = json(&["simulate", "--run", "pulse", "--stop-time", "7", "--json"]);
    assert_eq!(pulse["units"]["heave"], "m");
    assert_eq!(pulse["units"]["roll"], "rad");
    assert_eq!(pulse["units"]["joint_plateau_error"], "m");
    assert_eq!(pulse["units"]["stop_time"], "s");
    assert_eq!(pulse["step_size"], 0.001);
    // 7 s reaches one plateau of six: the plateau metric is null, not a passing number.
    assert!(pulse["plateau_error"]["heave"].is_null());
    assert_every_number_has_a_unit(&pulse);
    // RMS and largest errors for the pulse run as well, over every row of its CSV.
    assert_eq!(pulse["metrics_from"], 0.0);
    let rows = csv_rows(&succeed(&[
        "simulate",
        "--run",
        "pulse",
        "--stop-time",
        "7",
        "--csv",
        "-",
    ]));
    assert_eq!(rows.len(), 7000);
    for axis in ["roll", "pitch", "heave"] {
        let errors: Vec<f64> = rows
            .iter()
            .map(|r| r[column(&format!("{axis}_ref"))] - r[column(&format!("{axis}_true"))])
            .collect();
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        let json_rms = pulse["rms_error"][axis].as_f64().unwrap();
        assert!(
            rms > 0.0 && (json_rms - rms).abs() <= 1e-12 * rms,
            "{axis}: {json_rms} vs {rms}"
        );
        assert_eq!(pulse["max_error"][axis].as_f64().unwrap(), max, "{axis}");
    }

    let sine = json(&["simulate", "--run", "sine", "--stop-time", "11", "--json"]);
    assert_eq!(sine["metrics_from"], 10.0);
    assert!(sine["rms_error"]["pitch"].as_f64().unwrap() > 0.0);
    assert_every_number_has_a_unit(&sine);

    let analysis = json(&["analyze", "--json"]);
    assert!(analysis["paper_figures"].is_object() && analysis["payload_robustness"].is_array());
    assert_eq!(analysis["units"]["phase_margin_deg"], "deg");
    assert_every_number_has_a_unit(&analysis);
}

#[test]
fn cueing_runs_on_clap_with_its_metrics_and_units() {
    let dir = scratch("cueing");
    let mut text = String::from("time,f_x,f_y,f_z,omega_x,omega_y,omega_z\n");
    for k in 0..=200 {
        let t = k as f64 * 0.01;
        let f_x = if t > 0.5 { -3.0 } else { 0.0 };
        text += &format!("{t},{f_x},0,9.80665,0,0,0\n");
    }
    let path = write_file(&dir, "brake.csv", &text);
    let value = json(&[
        "cueing",
        "--vehicle",
        &path,
        "--set",
        "gravity=9.81",
        "--json",
    ]);
    assert_eq!(value["manoeuvres"].as_array().unwrap().len(), 1);
    assert_eq!(value["manoeuvres"][0]["name"], "brake");
    assert!(value["units"]["peak_stroke_used"].is_string());
    assert_eq!(value["units"]["peak_heave_used"], "m");
    assert!(value["manoeuvres"][0]["peak_heave_used"].as_f64().unwrap() >= 0.0);
    let plain = succeed(&["cueing", "--vehicle", &path]);
    assert!(plain.starts_with("brake: dominant axis f_x"), "{plain}");
    assert_usage_error(
        &["cueing", "--vehicle", &path, "--set", "gravity=1"],
        &["--set", "invalid parameter gravity = 1"],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// `--random-drive SEED --duration S`: the seeded drive as one more manoeuvre, the same for
/// the same seed, with the workspace counts through the chain.
#[test]
fn cueing_runs_the_seeded_random_drive() {
    let args = [
        "cueing",
        "--random-drive",
        "5",
        "--duration",
        "4",
        "--set",
        "gravity=9.81",
        "--set",
        "algorithm=2",
        "--json",
    ];
    let value = json(&args);
    let m = &value["manoeuvres"][0];
    assert_eq!(m["name"], "random_drive_5");
    assert!((m["duration"].as_f64().unwrap() - 4.0).abs() < 0.01, "{m}");
    assert!(m["stroke_margin_violations"].as_u64().is_some(), "{m}");
    assert!(m["leg_speed_violations"].as_u64().is_some(), "{m}");
    assert!(m["peak_stroke_used"].as_f64().unwrap() > 0.0, "{m}");
    assert_eq!(json(&args), value, "one seed, one drive");
    assert_usage_error(
        &["cueing", "--random-drive", "1", "--duration", "0"],
        &["not a duration"],
    );
}

/// `platform cueing --objective` with `lines` on stdin: its status, its JSON lines, stderr.
fn objective_lines(args: &[&str], lines: &str) -> (Option<i32>, Vec<Value>, String) {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_platform"))
        .args(["cueing", "--objective"])
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(lines.as_bytes())
        .unwrap();
    let output = child.wait_with_output().unwrap();
    let answers = stdout(&output)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    (output.status.code(), answers, stderr(&output))
}

/// The tuning's objective through `--objective` is the crate's `objective` of the in-process
/// chain, for the defaults and for a candidate, without and with a baseline to hold.
#[test]
fn cueing_objective_is_the_in_process_objective() {
    use pneumatic_platform::control::{CascadeParams, ControlMode};
    use pneumatic_platform::cueing::evaluation::{evaluate, Chain, Manoeuvre, WARMUP};
    use pneumatic_platform::cueing::tuning::{objective, summed_ratio};
    use pneumatic_platform::cueing::{Algorithm, CueingParams};
    use pneumatic_platform::plant::PlantParams;

    let names = ["step_steer", "bump"];
    let paths: Vec<String> = names
        .iter()
        .map(|n| format!("tests/data/vehicle_cues/{n}.csv"))
        .collect();
    let manoeuvres: Vec<Manoeuvre> = names
        .iter()
        .zip(&paths)
        .map(|(n, p)| Manoeuvre::from_csv(n, &std::fs::read_to_string(p).unwrap()).unwrap())
        .collect();
    // The washout's objective (its knob k_f; the default algorithm is the planner).
    let chain = |k_f: f64| Chain {
        cueing: CueingParams {
            algorithm: Algorithm::Classical,
            gravity: 9.81,
            k_f,
            ..CueingParams::default()
        },
        plant: PlantParams::default(),
        controller: CascadeParams::with_mode(ControlMode::CascadeFeedforward),
        warmup: WARMUP,
    };
    let metrics = |k_f: f64| -> Vec<_> {
        manoeuvres
            .iter()
            .map(|m| evaluate(m, &chain(k_f)).unwrap())
            .collect()
    };
    let (defaults, candidate) = (metrics(CueingParams::default().k_f), metrics(0.45));
    let sustained = [true, false];
    let baseline: Vec<f64> = defaults.iter().map(summed_ratio).collect();
    let vehicles = [
        "--vehicle",
        &paths[0],
        "--vehicle",
        &paths[1],
        "--set",
        "gravity=9.81",
        "--set",
        "algorithm=1",
    ];
    let (status, free, err) = objective_lines(&vehicles, "\nk_f=0.45\n");
    assert_eq!(status, Some(0), "{err}");
    let close = |a: &Value, b: f64| (a.as_f64().unwrap() - b).abs() <= 1e-12 * b.abs();
    assert!(close(
        &free[0]["objective"],
        objective(&defaults, &sustained, &[])
    ));
    assert!(close(
        &free[1]["objective"],
        objective(&candidate, &sustained, &[])
    ));
    assert_eq!(free[1]["parameters"]["k_f"], 0.45);
    assert_eq!(free[0]["manoeuvres"][0]["sustained"], true);
    let ratios: Vec<String> = baseline.iter().map(|r| r.to_string()).collect();
    let joined = ratios.join(",");
    let held_args = [&vehicles[..], &["--baseline", &joined]].concat();
    let (status, held, err) = objective_lines(&held_args, "k_f=0.45\n");
    assert_eq!(status, Some(0), "{err}");
    let expected = objective(&candidate, &sustained, &baseline);
    assert!(close(&held[0]["objective"], expected));
    // Cued worse than at the defaults somewhere, so holding it costs.
    assert!(expected > objective(&candidate, &sustained, &[]));
    // A refused candidate is a failed line; the next one is answered; the status says so.
    let (status, answers, err) = objective_lines(&vehicles[2..], "k_f=-1\nnope=1\n\n");
    assert_eq!(status, Some(1), "{err}");
    assert_eq!(answers.len(), 3);
    assert_eq!(answers[0]["status"], "failed");
    assert!(answers[1]["message"].as_str().unwrap().contains("nope"));
    assert_eq!(answers[2]["status"], "ok");
    assert!(
        err.contains("line 1") && err.contains("2 candidate(s) failed"),
        "{err}"
    );
    let (status, _, err) = objective_lines(&[&vehicles[..], &["--baseline", "1"]].concat(), "");
    assert_eq!(status, Some(2), "{err}");
    assert!(
        err.contains("--baseline: 1 ratios for 2 manoeuvres"),
        "{err}"
    );
}

#[test]
fn cueing_knobs_are_the_tunings_with_their_ranges() {
    use pneumatic_platform::cueing::tuning::KNOBS;
    let value = json(&[
        "cueing",
        "--knobs",
        "--set",
        "algorithm=1",
        "--set",
        "k_f=0.5",
    ]);
    let knobs = value["knobs"].as_array().unwrap();
    assert_eq!(knobs.len(), KNOBS.len());
    for (json, knob) in knobs.iter().zip(KNOBS) {
        assert_eq!(json["name"], knob.name);
        assert_eq!(json["min"].as_f64().unwrap(), knob.range.0);
        assert_eq!(json["max"].as_f64().unwrap(), knob.range.1);
    }
    assert_eq!(knobs[0]["value"], 0.5);
    assert_eq!(knobs[1]["unit"], "1/s");
}

// ---- write errors: status 1, one line, no panic --------------------------------------------

fn assert_write_error(output: &Output, needle: &str) {
    let err = stderr(output);
    assert_eq!(output.status.code(), Some(1), "stderr:\n{err}");
    assert_eq!(err.lines().count(), 1, "not one line:\n{err}");
    assert!(err.starts_with("platform: "), "{err}");
    assert!(err.contains(needle), "{needle:?} not in {err}");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
}

#[cfg(target_os = "linux")]
fn to_dev_full(args: &[&str]) -> Output {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    Command::new(env!("CARGO_BIN_EXE_platform"))
        .args(args)
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_one_line_and_status_1() {
    let dir = scratch("full_disk");
    let ramp = ramp_reference(&dir);
    let ramp = ramp.as_str();
    for args in [
        &["analyze"][..],
        &["analyze", "--json"][..],
        &["--help"][..],
        &["simulate", "--help"][..],
        &["simulate", "--reference", ramp][..],
        &["simulate", "--reference", ramp, "--csv", "-"][..],
        &["simulate", "--reference", ramp, "--json"][..],
        &["simulate", "--run", "sine", "--json"][..],
    ] {
        assert_write_error(&to_dev_full(args), "cannot write stdout");
    }
    let output = platform(&["simulate", "--reference", ramp, "--csv", "/dev/full"]);
    assert_write_error(&output, "cannot write /dev/full");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_csv_path_that_cannot_be_created_is_one_line_and_status_1() {
    let output = platform(&[
        "simulate",
        "--run",
        "pulse",
        "--stop-time",
        "0.1",
        "--csv",
        "/nonexistent/dir/x.csv",
    ]);
    assert_write_error(&output, "cannot create /nonexistent/dir/x.csv");
}

#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    // The whole pulse run as CSV (26000 rows, megabytes): far more than a pipe buffers, so
    // the writes after the reader left fail with EPIPE.
    let mut child = Command::new(env!("CARGO_BIN_EXE_platform"))
        .args(["simulate", "--run", "pulse", "--csv", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert_eq!(first.trim_end(), CSV_HEADER);
    // The reader is gone (dropped above).
    let output = child.wait_with_output().unwrap();
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn analyze_to_a_closed_pipe_is_quiet() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_platform"))
        .args(["analyze"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    assert!(
        matches!(output.status.code(), Some(0)),
        "{}",
        stderr(&output)
    );
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
}

// ---- view: the 3-D page of a run's CSV ---------------------------------------------------

#[test]
fn view_writes_the_page_of_a_simulated_run_and_refuses_a_broken_csv() {
    let dir = scratch("view");
    let csv = dir.join("run.csv");
    let csv = csv.to_str().unwrap();
    succeed(&[
        "simulate",
        "--run",
        "pulse",
        "--mode",
        "cascade",
        "--stop-time",
        "3",
        "--csv",
        csv,
    ]);
    let html = dir.join("view.html");
    let html = html.to_str().unwrap();
    succeed(&["view", csv, "-o", html, "--title", "pulse <cascade>"]);
    let page = std::fs::read_to_string(html).unwrap();
    // Every marker of the shared template filled; the renderer and the viewer inside.
    for marker in [
        "@TITLE@",
        "@RUN_JSON@",
        "@THREE_JS@",
        "@VIEWER_JS@",
        "@VIEWER_CSS@",
    ] {
        assert!(!page.contains(marker), "{marker} left in the page");
    }
    assert!(page.contains("three.js 0.187.0") && page.contains("PlatformView"));
    assert!(page.contains("<title>pulse &lt;cascade&gt;</title>"));
    // The run's data: 100 rows per second of the 1 ms CSV, the strokes among them.
    let start = page.find(r#"id="run-data">"#).unwrap() + r#"id="run-data">"#.len();
    let end = start + page[start..].find("</script>").unwrap();
    let run: Value = serde_json::from_str(&page[start..end]).unwrap();
    let rows: Vec<&str> = run["csv"].as_str().unwrap().lines().collect();
    assert!(rows[0].starts_with("time,roll_ref") && rows[0].contains("q[3]"));
    // 3000 rows at 1 ms: t = 0, 0.01, ..., 2.99 and the last row, 2.999.
    assert_eq!(
        rows.len(),
        1 + 300 + 1,
        "header, 3 s at 100 Hz and the last row"
    );
    assert!(
        rows.last().unwrap().starts_with("2.999,"),
        "{:?}",
        rows.last()
    );
    assert_eq!(
        run["geometry"]["leg_length_offset"][0].as_f64(),
        Some(0.006)
    );
    // The plant's geometry as the run had it: --set through the FMU's declarations.
    succeed(&["view", csv, "-o", html, "--set", "leg_length_offset[1]=0"]);
    let page = std::fs::read_to_string(html).unwrap();
    assert!(page.contains(r#""leg_length_offset":[0.0,0.003,0.004]"#));
    assert_usage_error(
        &["view", csv, "-o", html, "--set", "leg_lenght_offset[1]=0"],
        &["leg_length_offset[1]"],
    );
    assert_usage_error(&["view", csv, "-o", html, "--set", "l_min=-1"], &["l_min"]);
    // A broken CSV: status 2, its line and column named.
    let text = std::fs::read_to_string(csv).unwrap();
    let broken: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 4 {
                l.replacen(",", ",x", 1)
            } else {
                l.to_owned()
            }
        })
        .collect();
    let bad = write_file(&dir, "bad.csv", &broken.join("\n"));
    assert_usage_error(&["view", &bad, "-o", html], &["line 5", "is not a number"]);
    let short = write_file(&dir, "short.csv", "time,roll_ref\n0,0\n1,0\n");
    assert_usage_error(&["view", &short, "-o", html], &["no column pitch_ref"]);
}
