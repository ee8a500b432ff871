//! The generated modelDescription.xml (of toy models and of both real FMUs) against the
//! FMI 2.0 schema and fmpy's own checks.
//!
//! Needs a Python with fmpy (which brings lxml and the FMI 2.0 XSD): `$FMPY_PYTHON`, or else
//! `<workspace>/.venv/bin/python`. The schema comes from fmpy's package unless `FMI2_XSD_DIR`
//! points at a directory holding `fmi2ModelDescription.xsd`. Without either the test fails
//! and says what to install; it never silently passes.
//!
//! Two deliberately broken descriptions go through the same script, so a validator that
//! accepts everything cannot make this test pass.

#[macro_use]
mod fmi2_toy_models;
#[path = "support/fmpy_python.rs"]
mod fmpy_python;

use std::path::Path;
use std::process::Command;

use fmi2_toy_models::{ToyCombinations, ToyMinimal, ToyPlant};
use fmpy_python::{python, write};
use pneumatic_platform::fmi::fmi2::model_description::model_description_xml;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{ControllerFmu, PlantFmu};

/// Validates each file given on the command line and prints one verdict line per file:
/// `OK <path>` or `INVALID <path>: <problems>`.
const VALIDATOR: &str = r#"
import os, sys
from lxml import etree
import fmpy
from fmpy.model_description import read_model_description

xsd_dir = os.environ.get("FMI2_XSD_DIR") or os.path.join(
    os.path.dirname(fmpy.__file__), "schema", "fmi2")
schema = etree.XMLSchema(file=os.path.join(xsd_dir, "fmi2ModelDescription.xsd"))
for path in sys.argv[1:]:
    problems = []
    if not schema.validate(etree.parse(path)):
        problems += ["XSD: %s (line %d)" % (e.message, e.line) for e in schema.error_log]
    else:
        try:
            read_model_description(path, validate=True, validate_variable_names=True,
                                   validate_model_structure=True)
        except Exception as e:
            problems += ["fmpy: %s" % e]
    if problems:
        print("INVALID %s: %s" % (path, " | ".join(problems).replace("\n", " ")))
    else:
        print("OK %s" % path)
"#;

fn xml_of<M: FmuModel>() -> String {
    model_description_xml::<M>().unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER))
}

#[test]
fn generated_descriptions_pass_the_xsd_and_fmpy_and_broken_ones_do_not() {
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join("model_description_xsd");
    std::fs::create_dir_all(&directory).expect("temp dir");

    let plant = xml_of::<ToyPlant>();
    let valid = [
        write(&directory, "ToyPlant", &plant),
        write(&directory, "ToyCombinations", &xml_of::<ToyCombinations>()),
        write(&directory, "ToyMinimal", &xml_of::<ToyMinimal>()),
        write(&directory, "PneumaticPlatform", &xml_of::<PlantFmu>()),
        write(&directory, "CascadeController", &xml_of::<ControllerFmu>()),
    ];
    // Schema-invalid: an element the schema does not know.
    let misspelt = plant.replacen("<Real ", "<Reel ", 1);
    // Schema-valid but wrong: a parameter without its start value (fmpy's semantic check).
    let unstarted = plant.replacen(" start=\"0.246\"", "", 1);
    // Schema-valid but incomplete: an initial unknown left out of ModelStructure.
    let last_initial_unknown = plant
        .rfind("<Unknown index=")
        .expect("ToyPlant has initial unknowns");
    let line_end = plant[last_initial_unknown..].find('\n').expect("line end") + 1;
    let mut unlisted = plant.clone();
    unlisted.replace_range(last_initial_unknown..last_initial_unknown + line_end, "");
    assert_ne!(misspelt, plant);
    assert_ne!(unstarted, plant);
    let invalid = [
        write(&directory, "BrokenSchema", &misspelt),
        write(&directory, "BrokenStart", &unstarted),
        write(&directory, "BrokenStructure", &unlisted),
    ];

    let output = Command::new(python())
        .arg("-c")
        .arg(VALIDATOR)
        .args(valid.iter().chain(&invalid))
        .output()
        .expect("running the Python validator");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "validator crashed (fmpy or lxml missing, or FMI2_XSD_DIR wrong?):\n{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let verdict = |path: &Path| {
        stdout
            .lines()
            .find(|line| {
                line.split_once(' ')
                    .is_some_and(|(_, rest)| rest.starts_with(&*path.to_string_lossy()))
            })
            .unwrap_or_else(|| panic!("no verdict for {}:\n{stdout}", path.display()))
            .to_owned()
    };
    for path in &valid {
        let line = verdict(path);
        assert!(line.starts_with("OK "), "{line}");
    }
    for path in &invalid {
        let line = verdict(path);
        assert!(line.starts_with("INVALID "), "a broken file passed: {line}");
    }
    assert!(
        verdict(&invalid[0]).contains("XSD"),
        "{}",
        verdict(&invalid[0])
    );
    assert!(
        verdict(&invalid[1]).contains("no start value"),
        "{}",
        verdict(&invalid[1])
    );
    assert!(
        verdict(&invalid[2]).contains("InitialUnknowns"),
        "{}",
        verdict(&invalid[2])
    );
}
