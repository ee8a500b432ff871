//! `platform view RUN.csv -o view.html`: the self-contained 3-D page of a run's CSV (the
//! master's columns: `platform simulate --csv`, the fmpy runner's, your own).
//!
//! The page is the Python package's (python/platform_cosim/viewer/assets/: the template, the
//! viewer, the vendored three.js), included here as it is and filled the same way: `@NAME@`
//! markers replaced in one pass, the run's data as JSON in the page. One page, two front doors
//! (`platform_cosim.view()` is the other). The geometry is the plant's (its defaults, the
//! as-built mechanism of SPEC §3-§4, and any `--set`), the guard margin and head height
//! `MotionCueing`'s defaults.

use std::path::PathBuf;

use clap::Args;
use pneumatic_platform::cueing::CueingParams;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::PlantFmu;
use pneumatic_platform::kinematics::GeometryParams;
use serde_json::json;

use crate::failure::{Failure, Outcome};
use crate::output::Output;
use crate::parameters::{self, Assignment, Setting};

const TEMPLATE: &str = include_str!("../../../python/platform_cosim/viewer/assets/view.html");
const VIEWER_JS: &str = include_str!("../../../python/platform_cosim/viewer/assets/viewer.js");
const VIEWER_CSS: &str = include_str!("../../../python/platform_cosim/viewer/assets/viewer.css");
const THREE_JS: &str =
    include_str!("../../../python/platform_cosim/viewer/assets/vendor/three.min.js");

/// The columns the page draws, in its order (python/platform_cosim/viewer/run_data.py).
const VIEW_COLUMNS: [&str; 16] = [
    "time",
    "roll_ref",
    "pitch_ref",
    "heave_ref",
    "roll_true",
    "pitch_true",
    "heave_true",
    "q[1]",
    "q[2]",
    "q[3]",
    "q_ref[1]",
    "q_ref[2]",
    "q_ref[3]",
    "u[1]",
    "u[2]",
    "u[3]",
];
/// The ones a run must have: time, the reference and true poses, the strokes.
const REQUIRED: usize = 10;

/// Write the 3-D view of a run's CSV: the platform moving, the reference pose as a ghost,
/// the time series; one HTML file that opens from disk with no network
#[derive(Args, Debug)]
#[command(
    after_help = "The CSV needs the columns time, roll_ref, pitch_ref, heave_ref, roll_true, \
                  pitch_true, heave_true, q[1], q[2], q[3] (q_ref[i] and u[i] are plotted when \
                  present), e.g. from `platform simulate --csv`. Rows are thinned to --rate per \
                  second and rounded to 1e-6. Exit status 2 names the row or column of a \
                  malformed CSV."
)]
pub struct ViewArgs {
    /// The run's CSV
    csv: PathBuf,
    /// The HTML file to write
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: String,
    /// The page's title (default: the CSV's file name)
    #[arg(long)]
    title: Option<String>,
    /// Rows per second kept in the page
    #[arg(long, default_value_t = 100.0, value_parser = rows_per_second)]
    rate: f64,
    /// A parameter of the plant the run had, by its FMI name, when it is not the default:
    /// the geometry drawn is the plant's (e.g. --set 'leg_length_offset[1]=0'); repeatable
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = plant_setting)]
    sets: Vec<Setting<PlantFmu>>,
}

fn rows_per_second(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} rows per second: must be finite and > 0")),
        Err(_) => Err(format!("'{text}' is not a number")),
    }
}

fn plant_setting(text: &str) -> Result<Setting<PlantFmu>, String> {
    let assignment = Assignment::parse(text)?;
    Setting::<PlantFmu>::parse(&assignment).unwrap_or_else(|| {
        let names: Vec<&'static str> = parameters::names::<PlantFmu>().collect();
        Err(parameters::unknown(
            &assignment.name,
            "PneumaticPlatform has no parameter",
            &names,
        ))
    })
}

/// The plant's geometry: its defaults (the as-built mechanism), then each `--set`, checked as
/// the FMU checks them at fmi2ExitInitializationMode.
fn geometry_of(sets: &[Setting<PlantFmu>]) -> Result<GeometryParams, Failure> {
    let mut plant = PlantFmu::new_default();
    for setting in sets {
        setting.apply(&mut plant);
    }
    plant
        .initialize(0.0)
        .map_err(|e| Failure::usage(format!("--set: PneumaticPlatform refuses it: {e}")))?;
    for setting in sets {
        setting
            .check_range()
            .map_err(|e| Failure::usage(format!("--set: {e}")))?;
    }
    Ok(plant.params().geometry)
}

pub fn run(args: ViewArgs) -> Outcome {
    let geometry = geometry_of(&args.sets)?;
    let name = args.csv.display().to_string();
    let text = std::fs::read_to_string(&args.csv)
        .map_err(|e| Failure::usage(format!("cannot read {name}: {e}")))?;
    let csv = thinned_csv(&text, args.rate).map_err(|e| Failure::usage(format!("{name}: {e}")))?;
    let title = args.title.unwrap_or_else(|| {
        args.csv
            .file_stem()
            .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned())
    });
    let page = single_view(&title, &name, &csv, &geometry);
    Output::create(&args.output)?.write_text(&page)
}

/// The run's data as the page takes it, and the page.
fn single_view(title: &str, source: &str, csv: &str, g: &GeometryParams) -> String {
    let cueing = CueingParams::default();
    let run = json!({
        "title": title,
        "source": source,
        "csv": csv,
        "geometry": {
            "base_radius": g.base_radius,
            "platform_radius": g.platform_radius,
            "azimuth": g.azimuth,
            "l_min": g.l_min,
            "stroke": g.stroke,
            "home_stroke": g.home_stroke,
            "leg_length_offset": g.leg_length_offset,
            "platform_joint_offset": g.platform_joint_offset,
            "stroke_margin": cueing.stroke_margin,
            "head_height": cueing.head_height,
        },
        "versions": { "platform view": format!("pneumatic-platform {}", env!("CARGO_PKG_VERSION")) },
    });
    // JSON has `<` only inside strings, where `\u003c` means the same: no `</script>` in it.
    let data = run.to_string().replace('<', "\\u003c");
    fill(TEMPLATE, |marker| match marker {
        "TITLE" => Some(escape_html(title)),
        "RUN_JSON" => Some(data.clone()),
        "VIEWER_CSS" => Some(VIEWER_CSS.to_owned()),
        "VIEWER_JS" => Some(VIEWER_JS.to_owned()),
        "THREE_JS" => Some(THREE_JS.to_owned()),
        _ => None,
    })
}

/// `template` with each `@NAME@` (capitals and `_`) replaced by `value(NAME)`, in one pass:
/// the inserted text is never scanned again. A marker without a value stays as it is (the
/// tests check that no marker is left).
fn fill(template: &str, value: impl Fn(&str) -> Option<String>) -> String {
    let mut out = String::with_capacity(template.len() + THREE_JS.len() + VIEWER_JS.len());
    let mut rest = template;
    while let Some(start) = rest.find('@') {
        let after = &rest[start + 1..];
        let end = after
            .find(|c: char| !(c.is_ascii_uppercase() || c == '_'))
            .unwrap_or(after.len());
        let name = &after[..end];
        match (after[end..].starts_with('@') && !name.is_empty())
            .then(|| value(name))
            .flatten()
        {
            Some(v) => {
                out.push_str(&rest[..start]);
                out.push_str(&v);
                rest = &after[end + 1..];
            }
            None => {
                out.push_str(&rest[..=start]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The CSV's view columns, every row checked (finite numbers, time increasing), thinned to
/// `rate` rows per second (the first row, each row at least 1/rate after the last kept,
/// the last row) and rounded to 1e-6: what python/platform_cosim/viewer/run_data.py writes.
fn thinned_csv(text: &str, rate: f64) -> Result<String, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty")?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut index = Vec::new();
    for (k, column) in VIEW_COLUMNS.iter().enumerate() {
        match names.iter().position(|n| n == column) {
            Some(i) => index.push(i),
            None if k < REQUIRED => return Err(format!("the header has no column {column}")),
            None => {}
        }
    }
    let kept: Vec<&str> = VIEW_COLUMNS
        .iter()
        .filter(|c| names.contains(c))
        .copied()
        .collect();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (line_index, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(format!(
                "line {}: {} values, the header has {}",
                line_index + 1,
                cells.len(),
                names.len()
            ));
        }
        let mut row = Vec::with_capacity(index.len());
        for &i in &index {
            let v: f64 = cells[i].trim().parse().map_err(|_| {
                format!(
                    "line {}, column {}: '{}' is not a number",
                    line_index + 1,
                    names[i],
                    cells[i]
                )
            })?;
            if !v.is_finite() {
                return Err(format!(
                    "line {}, column {}: {v} is not finite",
                    line_index + 1,
                    names[i]
                ));
            }
            row.push(v);
        }
        if let Some(last) = rows.last() {
            if row[0] <= last[0] {
                return Err(format!(
                    "line {}: time {} does not increase",
                    line_index + 1,
                    row[0]
                ));
            }
        }
        rows.push(row);
    }
    if rows.len() < 2 {
        return Err("needs at least two rows".into());
    }
    let period = 1.0 / rate - 1e-9;
    let mut out = kept.join(",") + "\n";
    let mut last = f64::NEG_INFINITY;
    let count = rows.len();
    for (i, row) in rows.iter().enumerate() {
        if row[0] - last >= period || i == count - 1 {
            last = row[0];
            let cells: Vec<String> = row.iter().map(|&v| number(v)).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
    }
    Ok(out)
}

/// `v` to 1e-6, without trailing zeros (as run_data.py's `_number`).
fn number(v: f64) -> String {
    let text = format!("{v:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text.is_empty() || text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_are_filled_once_and_unknown_ones_kept() {
        let page = fill("a @X@ b @Y@ c@ @lower@ d@", |m| {
            (m == "X").then(|| "@Y@".to_owned())
        });
        assert_eq!(page, "a @Y@ b @Y@ c@ @lower@ d@");
    }

    #[test]
    fn numbers_are_rounded_to_a_micro_unit() {
        assert_eq!(number(0.25), "0.25");
        assert_eq!(number(-0.0000001), "0");
        assert_eq!(number(1.0), "1");
        assert_eq!(number(-0.0123456789), "-0.012346");
    }

    #[test]
    fn rows_are_thinned_and_checked() {
        let header = VIEW_COLUMNS[..REQUIRED].join(",");
        let mut text = header.clone() + "\n";
        for k in 0..=25 {
            let t = k as f64 * 0.004;
            text += &format!("{t},0,0,0,0,0,0,0.25,0.25,0.25\n");
        }
        let out = thinned_csv(&text, 100.0).unwrap();
        let times: Vec<&str> = out
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap())
            .collect();
        assert_eq!(
            times,
            ["0", "0.012", "0.024", "0.036", "0.048", "0.06", "0.072", "0.084", "0.096", "0.1"]
        );
        let bad = text.replace("0.012,0,0,0", "0.012,0,x,0");
        assert!(thinned_csv(&bad, 100.0)
            .unwrap_err()
            .contains("column pitch_ref"));
        let short = "time,roll_ref\n0,0\n";
        assert!(thinned_csv(short, 100.0)
            .unwrap_err()
            .contains("no column pitch_ref"));
    }
}
