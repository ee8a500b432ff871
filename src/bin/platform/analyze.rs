//! `platform analyze`: the linear analysis of the joint and task loops (the paper's
//! figures, SPEC §7) and the payload robustness of both joint-controller designs (SPEC §11).

use clap::Args;

use pneumatic_platform::analysis::{
    analyze, payload_robustness, response_report, robustness_table, REQUIRED_GAIN_MARGIN_DB,
    REQUIRED_PHASE_MARGIN_DEG, ROBUSTNESS_PAYLOADS,
};
use pneumatic_platform::control::{CascadeParams, JointDesign};
use pneumatic_platform::plant::PlantParams;

use crate::failure::{Failure, Outcome};
use crate::output::{with_units, Output};

#[derive(Args, Debug)]
#[command(
    about = "Linear analysis of the loops with the default parameters: poles, margins, \
             sensitivity, payload robustness, and cascade_ff's reference-to-pose response",
    after_long_help = "With --json: one object with \"paper_figures\", \"payload_robustness\", \
\"response\" (the model every leg follows in cascade_ff, M(z), and the closed loop's measured \
gain, phase and cross-coupling) and \"units\": for each key, the unit of every number under it (the innermost listed key \
decides; \"1\": dimensionless). Exit status: 0 done, 2 a bad command line, 1 a failed analysis or write; a closed \
stdout pipe ends it quietly with 0."
)]
pub struct AnalyzeArgs {
    /// The results as JSON with units
    #[arg(long)]
    json: bool,
}

pub fn run(args: AnalyzeArgs) -> Outcome {
    let plant = PlantParams::default();
    let controller = CascadeParams::default();
    let report = analyze(
        &plant.actuators,
        &controller.joint,
        &controller.geometry,
        controller.t_inner,
        controller.t_outer,
    )
    .map_err(|e| Failure::runtime(format!("the analysis failed: {e}")))?;
    // Both joint-controller designs against the payload (SPEC §11).
    let designs = [
        (JointDesign::Paper.name(), controller.joint),
        (JointDesign::Robust.name(), controller.robust_joint),
    ];
    let robustness = payload_robustness(
        &plant.actuators,
        &designs,
        &ROBUSTNESS_PAYLOADS,
        controller.t_inner,
    )
    .map_err(|e| Failure::runtime(format!("the robustness analysis failed: {e}")))?;
    // What cascade_ff's legs follow, stated and measured in process (issue 18).
    let response = response_report(&plant, &controller)
        .map_err(|e| Failure::runtime(format!("the response measurement failed: {e}")))?;
    let mut out = Output::stdout();
    if args.json {
        let all = serde_json::json!({
            "paper_figures": report,
            "payload_robustness": robustness,
            "response": response,
        });
        return out.write_json(&with_units(all, UNITS));
    }
    let text = format!(
        "{}\n{}{}",
        report.to_table(),
        robustness_table(
            &robustness,
            REQUIRED_PHASE_MARGIN_DEG,
            REQUIRED_GAIN_MARGIN_DB
        ),
        response.to_table()
    );
    out.write_text(&text)
}

/// The unit of each key of the JSON (see [`with_units`]): "1" for a dimensionless number (a
/// ratio, a z-plane eigenvalue, a count, an actuator's number); `K` is `K_h K_I`, in 1/s.
const UNITS: &[(&str, &str)] = &[
    ("actuators", "1"),
    ("t", "s"),
    ("t_inner", "s"),
    ("t_outer", "s"),
    ("pole", "1/s"),
    ("poles", "1/s"),
    ("poles_s", "1/s"),
    ("s", "1/s"),
    ("zeros", "1/s"),
    ("poles_z", "1"),
    ("poles_at_3", "1"),
    ("z", "1"),
    ("xi", "1"),
    ("omega_n", "rad/s"),
    ("operating_frequency", "rad/s"),
    (
        "step_weight",
        "s for a continuous pole (pole_details, slowest_complex: the integral of |c e^(p t)|); \
         1 for a discrete mode (dominant_modes_at_3: the sum of |c z^k|)",
    ),
    ("sensitivity_db_at_0_82", "dB"),
    ("sensitivity_peak_db", "dB"),
    ("sensitivity_peak_rad_s", "rad/s"),
    ("k_bound", "1/s"),
    ("k_bound_analytic", "1/s"),
    ("design_gain", "1/s"),
    ("delays", "1"),
    ("inner_steps", "1"),
    ("state_dimension", "1"),
    ("overshoot_pct_at_3", "%"),
    ("overshoot_pct_at_3_inner_rate", "%"),
    ("max_roll_per_heave", "rad/m"),
    ("max_pitch_per_heave", "rad/m"),
    ("spectral_radius", "1"),
    ("spectral_radius_at_3", "1"),
    ("payload", "1"),
    ("crossover_rad_s", "rad/s"),
    ("phase_crossover_rad_s", "rad/s"),
    ("phase_margin_deg", "deg"),
    ("gain_margin_db", "dB"),
    ("frequencies_hz", "Hz"),
    ("bandwidth_parameter_rad_s", "rad/s"),
    ("pole_z", "1"),
    ("pole_s", "1/s"),
    ("numerator", "1"),
    ("zeros_z", "1"),
    ("dc_gain", "1"),
    ("bandwidth_hz", "Hz"),
    ("delay_s", "s"),
    ("gain", "1 (rad/rad, m/m)"),
    ("phase_deg", "deg"),
    ("gain_error_pct", "%"),
    ("phase_error_deg", "deg"),
    ("cross_coupling", "1 (rad/rad, m/rad, rad/m alike)"),
    ("axis", "1"),
];
