//! The texts of the FMUs' documentation pages (`documentation/index.html`) beyond the
//! variable tables, which come from the declarations: what each FMU computes, with its
//! parameters' names, how to wire it, which communication step to take, and the rules between
//! parameters that no `min`/`max` can declare. The HTML fragments live in `pages/`, one
//! file per section, so they read as HTML; the pages check them for well-formedness
//! (`tests/documentation_pages.rs`).
//!
//! A number that is a parameter's default or a code constant is not typed into a fragment:
//! the fragment names it with a placeholder, which [`render`] substitutes from the
//! declarations and constants when the page is built:
//! - `{default:NAME}`: the default of Real parameter `NAME` of the FMU, in SI units;
//! - `{ms:NAME}`: the same in ms, with the unit (`1 ms`);
//! - `{experiment:step}`: the default experiment's communication step, in ms with the unit;
//! - `{const:NAME}`: a constant of [`CONSTANTS`];
//! - `{figure:two_fmu}`, `{figure:motion_system}`: the wiring figure (`pages/loop_figure.svg`,
//!   the one source of both).

use std::sync::LazyLock;

use super::controller_fmu::LARGEST_STABLE_STEP;
use super::cueing_fmu::{MAX_PLANNER_SAMPLES_PER_STEP, MAX_SAMPLES_PER_STEP};
use super::{ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu};
use crate::control::CascadeParams;
use crate::cueing::CueingParams;
use crate::fmi::{FmuModel, ParameterRule, VariableKind};
use crate::kinematics::GeometryParams;
use crate::plant::PAYLOAD;

/// A page section: `(title, HTML fragment)`.
pub type Section = (&'static str, &'static str);

/// A constant a fragment may cite: its name and its text on the page.
pub type Constant = (&'static str, fn() -> String);

/// The code constants a fragment may cite, `{const:NAME}`, as the page prints them.
pub const CONSTANTS: [Constant; 6] = [
    ("LARGEST_STABLE_STEP_MS", || {
        milliseconds(LARGEST_STABLE_STEP)
    }),
    ("MAX_SAMPLES_PER_STEP", || {
        format!("{MAX_SAMPLES_PER_STEP:e}")
    }),
    ("MAX_PLANNER_SAMPLES_PER_STEP", || {
        format!("{MAX_PLANNER_SAMPLES_PER_STEP:e}")
    }),
    ("MAX_RATIO", || format!("{:e}", CascadeParams::MAX_RATIO)),
    ("PAYLOAD_MIN", || bound(PAYLOAD.min)),
    ("PAYLOAD_MAX", || bound(PAYLOAD.max)),
];

fn bound(value: Option<f64>) -> String {
    value.map_or_else(|| "none".into(), |v| v.to_string())
}

/// A duration in s as ms, rounded to a nanosecond so that `0.06` prints `60`.
fn milliseconds(seconds: f64) -> String {
    ((seconds * 1e3 * 1e6).round() / 1e6).to_string()
}

/// The wiring figure: master, controller and plant in a loop, inside a dashed MotionSystem
/// frame when `frame` is set.
fn loop_figure(controller: &str, plant: &str, frame: bool, feedback: &str) -> String {
    const FRAME: &str = "<rect x=\"225\" y=\"15\" width=\"408\" height=\"222\" fill=\"#fafafa\" \
        stroke=\"#333\" stroke-dasharray=\"6 3\"/>\n<text x=\"430\" y=\"34\" \
        text-anchor=\"middle\" font-size=\"13\">MotionSystem</text>\n";
    let label = if frame {
        "Wiring of MotionSystem"
    } else {
        "Wiring of PneumaticPlatform and CascadeController"
    };
    include_str!("pages/loop_figure.svg")
        .trim_end()
        .replace("{label}", label)
        .replace("{frame}", if frame { FRAME } else { "" })
        .replace("{controller}", controller)
        .replace("{plant}", plant)
        .replace("{feedback}", feedback)
}

/// The value of placeholder `kind:name` for the FMU `M`, if it names something.
fn resolve<M: FmuModel>(kind: &str, name: &str) -> Option<String> {
    let default = |name: &str| {
        let model = M::new_default();
        M::variables().iter().find_map(|v| match &v.kind {
            VariableKind::Real { get, .. } if v.name == name => Some(get.read(&model)),
            _ => None,
        })
    };
    match (kind, name) {
        ("default", name) => default(name).map(|v| v.to_string()),
        ("ms", name) => default(name).map(|v| format!("{} ms", milliseconds(v))),
        ("experiment", "step") => Some(format!(
            "{} ms",
            milliseconds(M::default_experiment().step_size)
        )),
        ("const", name) => CONSTANTS
            .iter()
            .find(|&&(n, _)| n == name)
            .map(|(_, value)| value()),
        ("figure", "two_fmu") => Some(loop_figure(
            "CascadeController",
            "PneumaticPlatform",
            false,
            "q[1..3], roll, pitch, heave",
        )),
        ("figure", "motion_system") => Some(loop_figure(
            "controller",
            "plant",
            true,
            "q[1..3], roll, pitch, heave (every T_inner)",
        )),
        _ => None,
    }
}

/// `fragment` with its placeholders substituted from `M`'s declarations and the constants,
/// and the placeholders that named nothing (left in the text as written).
pub fn render<M: FmuModel>(fragment: &str) -> (String, Vec<String>) {
    let mut text = String::with_capacity(fragment.len());
    let mut unresolved = Vec::new();
    let mut rest = fragment;
    while let Some(start) = rest.find('{') {
        text.push_str(&rest[..start]);
        let after = &rest[start + 1..];
        let Some(end) = after.find('}') else {
            unresolved.push(after.to_owned());
            text.push_str(&rest[start..]);
            rest = "";
            break;
        };
        let placeholder = &after[..end];
        let value = placeholder
            .split_once(':')
            .and_then(|(kind, name)| resolve::<M>(kind, name));
        match value {
            Some(value) => text.push_str(&value),
            None => {
                unresolved.push(placeholder.to_owned());
                text.push('{');
                text.push_str(placeholder);
                text.push('}');
            }
        }
        rest = &after[end + 1..];
    }
    text.push_str(rest);
    (text, unresolved)
}

/// A page fragment rendered once for the FMU whose parameters it cites, as `&'static str`.
macro_rules! fragment {
    ($(#[$doc:meta])* $name:ident, $model:ty, $file:literal) => {
        $(#[$doc])*
        pub fn $name() -> &'static str {
            static TEXT: LazyLock<String> =
                LazyLock::new(|| render::<$model>(include_str!($file)).0);
            &TEXT
        }
    };
}

fragment!(plant_model, PlantFmu, "pages/plant_model.html");
fragment!(
    controller_model,
    ControllerFmu,
    "pages/controller_model.html"
);
fragment!(two_fmu_wiring, PlantFmu, "pages/two_fmu_wiring.html");
fragment!(
    /// Rendered with the controller's parameters, which set the step advice.
    two_fmu_step,
    ControllerFmu,
    "pages/two_fmu_step.html"
);
fragment!(
    motion_system_model,
    MotionSystemFmu,
    "pages/motion_system_model.html"
);
fragment!(
    motion_system_wiring,
    MotionSystemFmu,
    "pages/motion_system_wiring.html"
);
fragment!(
    motion_system_step,
    MotionSystemFmu,
    "pages/motion_system_step.html"
);
fragment!(cueing_model, CueingFmu, "pages/cueing_model.html");
fragment!(cueing_wiring, CueingFmu, "pages/cueing_wiring.html");
fragment!(cueing_step, CueingFmu, "pages/cueing_step.html");
fragment!(
    cueing_chain_model,
    CueingChainFmu,
    "pages/cueing_chain_model.html"
);
fragment!(
    cueing_chain_wiring,
    CueingChainFmu,
    "pages/cueing_chain_wiring.html"
);
fragment!(
    cueing_chain_step,
    CueingChainFmu,
    "pages/cueing_chain_step.html"
);
fragment!(cueing_preview, CueingFmu, "pages/cueing_preview.html");

/// The titles every FMU's page has, in order.
pub const MODEL: &str = "Model and equations";
pub const WIRING: &str = "Wiring";
pub const STEP: &str = "Communication step";
/// MotionCueing's drive known ahead.
pub const PREVIEW: &str = "Preview (predictive cueing)";

/// The geometry's rules, as `GeometryParams::validate` checks them (plant, controller and
/// washout share the nominal geometry).
pub const GEOMETRY_RULES: [ParameterRule; 1] = [ParameterRule {
    parameter: "home_stroke",
    text: "at most stroke, and l_min + home_stroke > |base_radius − platform_radius| (or the \
           home pose does not exist)",
    refusals: &[
        GeometryParams::AT_MOST_STROKE,
        GeometryParams::HOME_POSE_REACH,
    ],
}];

const fn plant_rule(
    parameter: &'static str,
    text: &'static str,
    refusal: &'static [&'static str],
) -> ParameterRule {
    ParameterRule {
        parameter,
        text,
        refusals: refusal,
    }
}

const END_STOPS: &str = "at most stroke (between the end stops)";
const BELOW_L_MIN: &str = "smaller in magnitude than l_min";
const BELOW_PLATFORM_RADIUS: &str = "smaller in magnitude than platform_radius";
const AT_MOST_STROKE: &[&str] = &[GeometryParams::AT_MOST_STROKE];
const SMALLER_THAN_L_MIN: &[&str] = &[GeometryParams::SMALLER_THAN_L_MIN];
const SMALLER_THAN_RADIUS: &[&str] = &[GeometryParams::SMALLER_THAN_PLATFORM_RADIUS];

/// The plant's own rules, as `GeometryParams::validate` and `Plant::new` check them.
pub const PLANT_RULES: [ParameterRule; 12] = [
    plant_rule("initial_stroke[1]", END_STOPS, AT_MOST_STROKE),
    plant_rule("initial_stroke[2]", END_STOPS, AT_MOST_STROKE),
    plant_rule("initial_stroke[3]", END_STOPS, AT_MOST_STROKE),
    plant_rule("leg_length_offset[1]", BELOW_L_MIN, SMALLER_THAN_L_MIN),
    plant_rule("leg_length_offset[2]", BELOW_L_MIN, SMALLER_THAN_L_MIN),
    plant_rule("leg_length_offset[3]", BELOW_L_MIN, SMALLER_THAN_L_MIN),
    plant_rule(
        "platform_joint_offset_x[1]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
    plant_rule(
        "platform_joint_offset_x[2]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
    plant_rule(
        "platform_joint_offset_x[3]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
    plant_rule(
        "platform_joint_offset_y[1]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
    plant_rule(
        "platform_joint_offset_y[2]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
    plant_rule(
        "platform_joint_offset_y[3]",
        BELOW_PLATFORM_RADIUS,
        SMALLER_THAN_RADIUS,
    ),
];

static T_OUTER_RULE: LazyLock<String> = LazyLock::new(|| {
    format!(
        "a whole multiple (1 to {:e} times) of T_inner",
        CascadeParams::MAX_RATIO
    )
});

/// The controller's own rules, as `CascadeParams::outer_ratio` checks them.
pub fn controller_rules() -> [ParameterRule; 2] {
    [
        ParameterRule {
            parameter: "T_outer",
            text: &T_OUTER_RULE,
            refusals: &[CascadeParams::WHOLE_MULTIPLE],
        },
        // Refused naming T_outer.
        ParameterRule {
            parameter: "T_inner",
            text: "T_outer must be a whole multiple of it",
            refusals: &[],
        },
    ]
}

/// Half the Nyquist frequency of `T_cueing`, the rule of every washout frequency, with its
/// value at the default `T_cueing`.
static BELOW_NYQUIST: LazyLock<String> = LazyLock::new(|| {
    let period = CueingParams::default().period;
    format!(
        "at most half the Nyquist frequency of T_cueing, π/(2·T_cueing) ({:.1} rad/s at the \
         default T_cueing = {})",
        std::f64::consts::FRAC_PI_2 / period,
        resolve::<CueingFmu>("ms", "T_cueing").unwrap_or_else(|| format!("{period} s")),
    )
});

const NYQUIST: &[&str] = &[CueingParams::BELOW_NYQUIST];
const MARGINS: &str =
    "home_stroke must lie strictly inside [stroke_margin, stroke − stroke_margin]";

/// The washout's own rules, as `CueingParams::validate` checks them.
pub fn cueing_rules() -> [ParameterRule; 8] {
    let frequency = |parameter| ParameterRule {
        parameter,
        text: &BELOW_NYQUIST,
        refusals: NYQUIST,
    };
    [
        frequency("omega_tilt"),
        frequency("omega_roll"),
        frequency("omega_pitch"),
        frequency("omega_heave"),
        frequency("omega_heave_break"),
        // Refused naming the frequency.
        ParameterRule {
            parameter: "T_cueing",
            text: "every omega_* must stay at most π/(2·T_cueing)",
            refusals: &[],
        },
        ParameterRule {
            parameter: "stroke_margin",
            text: MARGINS,
            refusals: &[CueingParams::HOME_INSIDE_MARGINS],
        },
        // Refused naming stroke_margin.
        ParameterRule {
            parameter: "stroke",
            text: MARGINS,
            refusals: &[],
        },
    ]
}

/// The plant's rules ([`FmuModel::parameter_rules`]).
pub fn plant_rules() -> Vec<ParameterRule> {
    [GEOMETRY_RULES.as_slice(), &PLANT_RULES].concat()
}

/// The controller's rules.
pub fn controller_parameter_rules() -> Vec<ParameterRule> {
    [GEOMETRY_RULES.as_slice(), &controller_rules()].concat()
}

/// MotionCueing's rules.
pub fn cueing_parameter_rules() -> Vec<ParameterRule> {
    [GEOMETRY_RULES.as_slice(), &cueing_rules()].concat()
}

/// MotionSystem's: both parts' rules, each parameter once (the nominal geometry is shared).
pub fn motion_system_rules() -> Vec<ParameterRule> {
    let mut rules = PlantFmu::parameter_rules();
    for rule in ControllerFmu::parameter_rules() {
        if !rules.iter().any(|r| r.parameter == rule.parameter) {
            rules.push(rule);
        }
    }
    rules
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every placeholder of every fragment names something of the FMU it is rendered for.
    #[test]
    fn every_placeholder_resolves() {
        type Render = fn(&str) -> (String, Vec<String>);
        let fragments: [(&str, Render); 14] = [
            (
                include_str!("pages/cueing_chain_model.html"),
                render::<CueingChainFmu>,
            ),
            (
                include_str!("pages/cueing_chain_wiring.html"),
                render::<CueingChainFmu>,
            ),
            (
                include_str!("pages/cueing_chain_step.html"),
                render::<CueingChainFmu>,
            ),
            (include_str!("pages/plant_model.html"), render::<PlantFmu>),
            (
                include_str!("pages/controller_model.html"),
                render::<ControllerFmu>,
            ),
            (
                include_str!("pages/two_fmu_wiring.html"),
                render::<PlantFmu>,
            ),
            (
                include_str!("pages/two_fmu_step.html"),
                render::<ControllerFmu>,
            ),
            (
                include_str!("pages/motion_system_model.html"),
                render::<MotionSystemFmu>,
            ),
            (
                include_str!("pages/motion_system_wiring.html"),
                render::<MotionSystemFmu>,
            ),
            (
                include_str!("pages/motion_system_step.html"),
                render::<MotionSystemFmu>,
            ),
            (include_str!("pages/cueing_model.html"), render::<CueingFmu>),
            (
                include_str!("pages/cueing_wiring.html"),
                render::<CueingFmu>,
            ),
            (include_str!("pages/cueing_step.html"), render::<CueingFmu>),
            (
                include_str!("pages/cueing_preview.html"),
                render::<CueingFmu>,
            ),
        ];
        let mut placeholders = 0;
        for (fragment, render) in fragments {
            placeholders += fragment.matches('{').count();
            let (text, unresolved) = render(fragment);
            assert!(
                unresolved.is_empty(),
                "unresolved {unresolved:?} in\n{fragment}"
            );
            assert!(!text.contains('{') && !text.contains('}'), "{text}");
        }
        assert!(placeholders >= 15, "{placeholders} placeholders");
    }

    /// The substitution takes the declarations' values, and reports a name that is none.
    #[test]
    fn placeholders_take_the_declared_values() {
        let (text, unresolved) =
            render::<PlantFmu>("b0 = {default:b0[1]}, {default:no_such}, {const:PAYLOAD_MAX}");
        assert_eq!(text, "b0 = 246, {default:no_such}, 2");
        assert_eq!(unresolved, ["default:no_such"]);
        let (text, unresolved) = render::<ControllerFmu>(
            "{ms:T_inner} {ms:T_outer} {const:LARGEST_STABLE_STEP_MS} {const:MAX_RATIO}",
        );
        assert!(unresolved.is_empty());
        assert_eq!(text, "1 ms 60 ms 3 1e9");
        assert_eq!(render::<CueingFmu>("{const:MAX_SAMPLES_PER_STEP}").0, "1e7");
    }
}
