//! The generated FMI 3.0 modelDescription.xml (of toy models and of the four FMUs) against the
//! FMI 3.0 schema fmpy ships (`fmpy/schema/fmi3`) and fmpy's semantic checks, both on the XML
//! and through `fmpy.validate_fmu` on an FMU assembled here (the description and a placeholder
//! binary: fmpy validates the description, not the binary, and the real FMUs are packaged by
//! fmu-build).
//!
//! Needs a Python with fmpy (which brings lxml): `$FMPY_PYTHON`, or else
//! `<workspace>/.venv/bin/python`. Without it the test fails and says what to install; it never
//! silently passes. Four deliberately broken descriptions go through the same script, so a
//! validator that accepts everything cannot make this test pass.

#[macro_use]
mod fmi2_toy_models;
#[path = "support/fmpy_python.rs"]
mod fmpy_python;

use std::path::Path;
use std::process::Command;

use fmi2_toy_models::{ToyMinimal, ToyPlant};
use fmpy_python::{python, write};
use pneumatic_platform::fmi::fmi3::model_description::model_description_xml;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// Validates each `path=modelIdentifier` given on the command line and prints one verdict line
/// per file: `OK <path>` or `INVALID <path>: <problems>`.
const VALIDATOR: &str = r#"
import os, sys, zipfile
from lxml import etree
import fmpy
from fmpy.model_description import read_model_description
from fmpy.validation import validate_fmu

xsd = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3", "fmi3ModelDescription.xsd")
schema = etree.XMLSchema(file=xsd)
for argument in sys.argv[1:]:
    path, model_identifier = argument.rsplit("=", 1)
    problems = []
    if not schema.validate(etree.parse(path)):
        problems += ["XSD: %s (line %d)" % (e.message, e.line) for e in schema.error_log]
    else:
        try:
            read_model_description(path, validate=True, validate_variable_names=True,
                                   validate_model_structure=True)
        except Exception as e:
            problems += ["fmpy: %s" % e]
        fmu = path[:-len(".xml")] + ".fmu"
        with zipfile.ZipFile(fmu, "w") as archive:
            archive.write(path, "modelDescription.xml")
            archive.writestr("binaries/x86_64-linux/%s.so" % model_identifier, b"placeholder")
        problems += ["validate_fmu: %s" % p for p in validate_fmu(fmu)]
    if problems:
        print("INVALID %s: %s" % (path, " | ".join(problems).replace("\n", " ")))
    else:
        print("OK %s" % path)
"#;

fn xml_of<M: FmuModel>() -> String {
    model_description_xml::<M>().unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER))
}

/// `xml` without the first line containing `needle`.
fn without_line(xml: &str, needle: &str) -> String {
    let at = xml.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    let start = xml[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = at + xml[at..].find('\n').expect("line end") + 1;
    let mut out = xml.to_owned();
    out.replace_range(start..end, "");
    out
}

#[test]
fn generated_descriptions_pass_the_xsd_and_fmpy_and_broken_ones_do_not() {
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmi3_model_description_xsd");
    std::fs::create_dir_all(&directory).expect("temp dir");

    let plant = xml_of::<ToyPlant>();
    let valid = [
        (write(&directory, "ToyPlant", &plant), "ToyPlant"),
        (
            write(&directory, "ToyMinimal", &xml_of::<ToyMinimal>()),
            "ToyMinimal",
        ),
        (
            write(&directory, "PneumaticPlatform", &xml_of::<PlantFmu>()),
            PlantFmu::MODEL_IDENTIFIER,
        ),
        (
            write(&directory, "CascadeController", &xml_of::<ControllerFmu>()),
            ControllerFmu::MODEL_IDENTIFIER,
        ),
        (
            write(&directory, "MotionSystem", &xml_of::<MotionSystemFmu>()),
            MotionSystemFmu::MODEL_IDENTIFIER,
        ),
        (
            write(&directory, "MotionCueing", &xml_of::<CueingFmu>()),
            CueingFmu::MODEL_IDENTIFIER,
        ),
        (
            write(&directory, "CueingChain", &xml_of::<CueingChainFmu>()),
            CueingChainFmu::MODEL_IDENTIFIER,
        ),
    ];
    // Schema-invalid: an element the schema does not know.
    let misspelt = plant.replacen("<Float64 ", "<Float46 ", 1);
    // Schema-valid but wrong: a parameter without its start value (fmpy's semantic check).
    let unstarted = plant.replacen(" start=\"0.246\"", "", 1);
    // Schema-valid but incomplete: an initial unknown left out of ModelStructure.
    let last_initial_unknown = plant.rfind("<InitialUnknown ").expect("initial unknowns");
    let unlisted = without_line(&plant, &plant[last_initial_unknown..]);
    // Schema-valid but without the independent variable FMI 3.0 requires.
    let timeless = without_line(&plant, "causality=\"independent\"");
    for broken in [&misspelt, &unstarted, &unlisted, &timeless] {
        assert_ne!(broken, &plant);
    }
    let invalid = [
        (write(&directory, "BrokenSchema", &misspelt), "ToyPlant"),
        (write(&directory, "BrokenStart", &unstarted), "ToyPlant"),
        (write(&directory, "BrokenStructure", &unlisted), "ToyPlant"),
        (write(&directory, "BrokenTime", &timeless), "ToyPlant"),
    ];

    let output = Command::new(python())
        .arg("-c")
        .arg(VALIDATOR)
        .args(
            valid
                .iter()
                .chain(&invalid)
                .map(|(path, id)| format!("{}={id}", path.display())),
        )
        .output()
        .expect("running the Python validator");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "validator crashed (fmpy or lxml missing?):\n{stdout}\n{}",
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
    for (path, _) in &valid {
        let line = verdict(path);
        assert!(line.starts_with("OK "), "{line}");
    }
    for (path, _) in &invalid {
        let line = verdict(path);
        assert!(line.starts_with("INVALID "), "a broken file passed: {line}");
    }
    let expected = [
        "XSD",
        "no start value",
        "InitialUnknowns",
        "independent variable",
    ];
    for ((path, _), text) in invalid.iter().zip(expected) {
        let line = verdict(path);
        assert!(line.contains(text), "expected {text:?}: {line}");
    }
}
