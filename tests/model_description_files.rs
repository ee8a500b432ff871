//! The committed `modelDescription/*.xml` are exactly what the code generates: a change to a
//! variable, unit or default that was not regenerated (`cargo run --release -p fmu-build`)
//! fails here, so reviewers always see the description users will import.

use std::path::PathBuf;

use pneumatic_platform::fmi::fmi2::model_description::{generate, model_guid};
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

fn check<M: FmuModel>() {
    let generated = generate::<M>()
        .unwrap_or_else(|e| panic!("{}: the declarations are refused: {e}", M::MODEL_IDENTIFIER));
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(format!("{}.xml", M::MODEL_IDENTIFIER));
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    assert!(
        committed == generated.xml,
        "{} is stale: run `cargo run --release -p fmu-build` and commit the result",
        path.display()
    );
    assert_eq!(model_guid::<M>().unwrap(), generated.guid);
    assert!(generated
        .xml
        .contains(&format!("guid=\"{}\"", generated.guid)));
}

#[test]
fn plant_model_description_is_current() {
    check::<PlantFmu>();
}

#[test]
fn controller_model_description_is_current() {
    check::<ControllerFmu>();
}

#[test]
fn motion_system_model_description_is_current() {
    check::<MotionSystemFmu>();
}

#[test]
fn motion_cueing_model_description_is_current() {
    check::<CueingFmu>();
}

#[test]
fn cueing_chain_model_description_is_current() {
    check::<CueingChainFmu>();
}

#[test]
fn the_two_fmus_have_different_guids() {
    assert_ne!(
        model_guid::<PlantFmu>().unwrap(),
        model_guid::<ControllerFmu>().unwrap()
    );
}

/// Every output of both FMUs changes only in fmi2DoStep, so each `<Outputs>` entry declares
/// `dependencies=""` (no direct feedthrough), while initial unknowns keep FMI's default.
fn outputs_declare_no_direct_feedthrough<M: FmuModel>() {
    use pneumatic_platform::fmi::Causality;
    let xml = generate::<M>().unwrap().xml;
    let block = |tag: &str| {
        let start = xml.find(&format!("<{tag}>")).expect(tag);
        let end = xml.find(&format!("</{tag}>")).expect(tag);
        xml[start..end].to_string()
    };
    let outputs = M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    assert!(outputs > 0);
    assert_eq!(
        block("Outputs").matches("dependencies=\"\"").count(),
        outputs
    );
    assert!(!block("InitialUnknowns").contains("dependencies"));
}

#[test]
fn outputs_have_no_direct_feedthrough() {
    outputs_declare_no_direct_feedthrough::<PlantFmu>();
    outputs_declare_no_direct_feedthrough::<ControllerFmu>();
}
