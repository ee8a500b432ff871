//! The FMI 3.0 modelDescription.xml, read back independently of the generator's structs and
//! compared with the FMI 2.0 description of the same model: every FMI 2.0 scalar appears once,
//! as a scalar of the same name or as an element of one array, at the same value reference,
//! with the same type, unit, causality and start; each array has one `<Dimension>` of its
//! length; `time` is the one independent variable, at the first free value reference; the
//! ModelStructure lists every output and initial unknown; the instantiation token is the one
//! the XML states and changes with the description. The committed
//! `modelDescription/fmi3/*.xml` are what the code generates.

#[macro_use]
mod fmi2_toy_models;

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

use fmi2_toy_models::{
    ToyCombinations, ToyMinimal, ToyPlant, ToyPlantRedescribed, ToyPlantRetuned,
};
use pneumatic_platform::fmi::fmi3::model_description::{
    generate, instantiation_token, model_description_xml, try_instantiation_token,
    DescriptionError, TIME_NAME,
};
use pneumatic_platform::fmi::{fmi2, FmuModel, Getter, Setter};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};
use serde::Deserialize;

// ---- FMI 3.0, read back. ----

#[derive(Deserialize)]
struct Document {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: String,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Deserialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
}

#[derive(Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "EnumerationType", default)]
    enumeration_types: Vec<EnumerationType>,
}

#[derive(Deserialize)]
struct EnumerationType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Item", default)]
    items: Vec<Item>,
}

#[derive(Deserialize)]
struct Item {
    #[serde(rename = "@value")]
    value: i64,
}

#[derive(Deserialize)]
struct ModelVariables {
    #[serde(rename = "$value", default)]
    variables: Vec<Element>,
}

/// The element name is the FMI 3.0 type.
#[derive(Deserialize)]
enum Element {
    Float64(Variable3),
    Int32(Variable3),
    Boolean(Variable3),
    Enumeration(Variable3),
}

impl Element {
    fn split(&self) -> (&'static str, &Variable3) {
        match self {
            Element::Float64(v) => ("Float64", v),
            Element::Int32(v) => ("Int32", v),
            Element::Boolean(v) => ("Boolean", v),
            Element::Enumeration(v) => ("Enumeration", v),
        }
    }
}

#[derive(Deserialize)]
struct Variable3 {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: String,
    #[serde(rename = "@variability")]
    variability: String,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<Dimension>,
}

#[derive(Deserialize)]
struct Dimension {
    #[serde(rename = "@start")]
    start: Option<u64>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<u32>,
}

#[derive(Deserialize)]
struct ModelStructure {
    #[serde(rename = "Output", default)]
    outputs: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", default)]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Deserialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

// ---- FMI 2.0, read back: what the FMI 3.0 description must agree with. ----

#[derive(Deserialize)]
struct Document2 {
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables2,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure2,
}

#[derive(Deserialize)]
struct ModelVariables2 {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<Scalar2>,
}

#[derive(Deserialize)]
struct Scalar2 {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@causality")]
    causality: String,
    #[serde(rename = "@variability")]
    variability: String,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "$value")]
    type_element: Type2,
}

#[derive(Deserialize)]
enum Type2 {
    Real(Attributes2),
    Integer(Attributes2),
    Boolean(Attributes2),
    Enumeration(Attributes2),
}

#[derive(Deserialize)]
struct Attributes2 {
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
}

#[derive(Deserialize)]
struct ModelStructure2 {
    #[serde(rename = "Outputs")]
    outputs: Option<Unknowns2>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<Unknowns2>,
}

#[derive(Deserialize)]
struct Unknowns2 {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<Unknown2>,
}

#[derive(Deserialize)]
struct Unknown2 {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

fn parse3(xml: &str) -> Document {
    quick_xml::de::from_str(xml).unwrap_or_else(|e| panic!("FMI 3.0 XML does not parse: {e}"))
}

fn xml3<M: FmuModel>() -> String {
    model_description_xml::<M>().unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER))
}

fn fmi2_document<M: FmuModel>() -> Document2 {
    let xml = fmi2::model_description::model_description_xml::<M>()
        .unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER));
    quick_xml::de::from_str(&xml).unwrap_or_else(|e| panic!("FMI 2.0 XML does not parse: {e}"))
}

/// The FMI 3.0 type an FMI 2.0 type becomes (fmi3-shared.md, interface 5).
fn fmi3_type(type_element: &Type2) -> (&'static str, &Attributes2) {
    match type_element {
        Type2::Real(a) => ("Float64", a),
        Type2::Integer(a) => ("Int32", a),
        Type2::Boolean(a) => ("Boolean", a),
        Type2::Enumeration(a) => ("Enumeration", a),
    }
}

/// Everything the FMI 3.0 description says per value, checked against the FMI 2.0 one.
fn agrees_with_fmi2<M: FmuModel>() {
    let id = M::MODEL_IDENTIFIER;
    let document = parse3(&xml3::<M>());
    let fmi2 = fmi2_document::<M>();
    assert_eq!(document.fmi_version, "3.0");
    assert_eq!(document.model_name, id);
    assert_eq!(document.naming, "structured");
    assert_eq!(document.co_simulation.model_identifier, id);
    assert!(document.co_simulation.can_get_and_set_fmu_state);
    assert!(document.co_simulation.can_serialize_fmu_state);
    assert!(document.co_simulation.variable_step);

    let scalars: BTreeMap<u32, &Scalar2> = fmi2
        .model_variables
        .variables
        .iter()
        .map(|s| (s.value_reference, s))
        .collect();
    assert_eq!(scalars.len(), fmi2.model_variables.variables.len());
    let time_vr = u32::try_from(fmi2.model_variables.variables.len()).unwrap();

    let mut covered = BTreeSet::new();
    let mut names = BTreeSet::new();
    let mut independent = Vec::new();
    for element in &document.model_variables.variables {
        let (kind, v) = element.split();
        assert!(names.insert(v.name.clone()), "{id}: {} twice", v.name);
        if v.causality == "independent" {
            independent.push(v.name.clone());
            assert_eq!(v.name, TIME_NAME, "{id}");
            assert_eq!(kind, "Float64", "{id}: time");
            assert_eq!(
                v.value_reference, time_vr,
                "{id}: time takes the first free vr"
            );
            assert_eq!(v.variability, "continuous");
            assert_eq!(v.unit.as_deref(), Some("s"));
            assert!(v.start.is_none() && v.initial.is_none() && v.dimensions.is_empty());
            continue;
        }
        // The FMI 2.0 scalars this variable stands for, at vr, vr + 1, ...
        let len = match v.dimensions.as_slice() {
            [] => 1,
            [dimension] => {
                assert!(dimension.value_reference.is_none(), "{id}: {}", v.name);
                let n = dimension.start.expect("a fixed length");
                usize::try_from(n).unwrap()
            }
            more => panic!("{id}: {} has {} Dimensions, not one", v.name, more.len()),
        };
        let elements: Vec<&Scalar2> = (0..len)
            .map(|k| {
                let vr = v.value_reference + u32::try_from(k).unwrap();
                assert!(covered.insert(vr), "{id}: vr {vr} covered twice");
                scalars.get(&vr).copied().unwrap_or_else(|| {
                    panic!(
                        "{id}: {}'s element {} has vr {vr}, unknown to FMI 2.0",
                        v.name,
                        k + 1
                    )
                })
            })
            .collect();
        let expected_names: Vec<String> = if v.dimensions.is_empty() {
            vec![v.name.clone()]
        } else {
            (1..=len).map(|k| format!("{}[{k}]", v.name)).collect()
        };
        let actual_names: Vec<String> = elements.iter().map(|s| s.name.clone()).collect();
        assert_eq!(
            actual_names, expected_names,
            "{id}: names behind vr {}",
            v.value_reference
        );

        let mut starts = Vec::new();
        for scalar in &elements {
            let (fmi3_kind, attributes) = fmi3_type(&scalar.type_element);
            assert_eq!(kind, fmi3_kind, "{id}: {}", scalar.name);
            assert_eq!(v.causality, scalar.causality, "{id}: {}", scalar.name);
            assert_eq!(v.variability, scalar.variability, "{id}: {}", scalar.name);
            assert_eq!(v.initial, scalar.initial, "{id}: {}", scalar.name);
            assert_eq!(v.unit, attributes.unit, "{id}: {}", scalar.name);
            assert_eq!(
                v.display_unit, attributes.display_unit,
                "{id}: {}",
                scalar.name
            );
            assert_eq!(v.min, attributes.min, "{id}: {}", scalar.name);
            assert_eq!(v.max, attributes.max, "{id}: {}", scalar.name);
            assert_eq!(
                v.declared_type, attributes.declared_type,
                "{id}: {}",
                scalar.name
            );
            starts.push(attributes.start.clone());
        }
        // An array's start is its elements' starts, in order; all or none.
        let expected_start = if starts.iter().all(Option::is_some) {
            Some(starts.into_iter().flatten().collect::<Vec<_>>().join(" "))
        } else {
            assert!(starts.iter().all(Option::is_none), "{id}: {}", v.name);
            None
        };
        assert_eq!(v.start, expected_start, "{id}: start of {}", v.name);
        if let Some(start) = &v.start {
            assert_eq!(start.split(' ').count(), len, "{id}: {}", v.name);
        }
        if v.dimensions.is_empty() {
            assert_eq!(v.description, elements[0].description, "{id}: {}", v.name);
        } else {
            assert!(
                v.description.is_some(),
                "{id}: array {} has no description",
                v.name
            );
        }
    }
    assert_eq!(
        independent,
        [TIME_NAME],
        "{id}: exactly one independent variable"
    );
    let all: BTreeSet<u32> = scalars.keys().copied().collect();
    assert_eq!(
        covered, all,
        "{id}: every FMI 2.0 scalar appears exactly once"
    );

    // ModelStructure: the FMI 2.0 unknowns, by the vr of the variable holding them.
    let starting_at: BTreeMap<u32, usize> = document
        .model_variables
        .variables
        .iter()
        .map(|e| {
            let v = e.split().1;
            (v.value_reference, v.dimensions.len())
        })
        .collect();
    let fmi3_vr_of = |index: usize| -> u32 {
        let vr = fmi2.model_variables.variables[index - 1].value_reference;
        // The array holding `vr` is the one starting at the greatest vr <= it.
        *starting_at.range(..=vr).next_back().expect("a variable").0
    };
    let project = |unknowns: &Option<Unknowns2>| -> Vec<(u32, Option<String>)> {
        let mut seen: Vec<(u32, Option<String>)> = Vec::new();
        for u in unknowns.iter().flat_map(|u| &u.unknowns) {
            let entry = (fmi3_vr_of(u.index), u.dependencies.clone());
            if !seen.contains(&entry) {
                seen.push(entry);
            }
        }
        seen
    };
    let outputs: Vec<_> = document
        .model_structure
        .outputs
        .iter()
        .map(|u| (u.value_reference, u.dependencies.clone()))
        .collect();
    assert_eq!(
        outputs,
        project(&fmi2.model_structure.outputs),
        "{id}: Outputs"
    );
    let initial: Vec<_> = document
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| (u.value_reference, u.dependencies.clone()))
        .collect();
    assert_eq!(
        initial,
        project(&fmi2.model_structure.initial_unknowns),
        "{id}: InitialUnknowns"
    );
    let output_variables: Vec<u32> = document
        .model_variables
        .variables
        .iter()
        .map(|e| e.split().1)
        .filter(|v| v.causality == "output")
        .map(|v| v.value_reference)
        .collect();
    let listed: Vec<u32> = outputs.iter().map(|(vr, _)| *vr).collect();
    assert_eq!(
        listed, output_variables,
        "{id}: one Output per output variable"
    );
}

#[test]
fn every_fmu_agrees_with_its_fmi2_description() {
    agrees_with_fmi2::<PlantFmu>();
    agrees_with_fmi2::<ControllerFmu>();
    agrees_with_fmi2::<MotionSystemFmu>();
    agrees_with_fmi2::<CueingFmu>();
    agrees_with_fmi2::<CueingChainFmu>();
}

#[test]
fn toy_models_of_every_type_agree_with_their_fmi2_description() {
    agrees_with_fmi2::<ToyPlant>();
    agrees_with_fmi2::<ToyMinimal>();
    let document = parse3(&xml3::<ToyPlant>());
    let kinds: BTreeSet<&str> = document
        .model_variables
        .variables
        .iter()
        .map(|e| e.split().0)
        .collect();
    assert_eq!(
        kinds,
        BTreeSet::from(["Boolean", "Enumeration", "Float64", "Int32"]),
        "ToyPlant declares every type"
    );
    let types = document.type_definitions.expect("ToyPlant's Mode");
    assert_eq!(types.enumeration_types[0].name, "Mode");
    let values: Vec<i64> = types.enumeration_types[0]
        .items
        .iter()
        .map(|i| i.value)
        .collect();
    assert_eq!(values, [1, 2, 3]);
}

/// FMI 3.0 declares `time` itself; a table that declares its own independent variable (legal
/// in FMI 2.0, as ToyCombinations does) is refused by name, and so is a table entry `time`.
#[test]
fn a_table_declaring_the_independent_variable_is_refused_by_name() {
    let error = model_description_xml::<ToyCombinations>().unwrap_err();
    assert_eq!(
        error,
        DescriptionError::IndependentInTable { variable: "time" },
        "{error}"
    );
    assert!(error.to_string().contains("FMI 3.0 declares"), "{error}");
    assert!(instantiation_token::<ToyCombinations>().contains("no FMI 3.0 description"));
    assert!(try_instantiation_token::<ToyCombinations>().is_err());
    // FMI 2.0 still describes it.
    assert!(fmi2::model_description::model_description_xml::<ToyCombinations>().is_ok());
}

toy_model!(
    ToyTimeClash,
    "ToyTimeClash",
    [real!("time", Output, Continuous, None)],
    &[]
);
toy_model!(
    ToyArrayClash,
    "ToyArrayClash",
    [
        real!("q", Output, Continuous, None),
        real!("q[1]", Output, Continuous, None),
        real!("q[2]", Output, Continuous, None),
    ],
    &[]
);

/// A table entry named `time`, or an array name declared also as a scalar, cannot be
/// described in FMI 3.0; the error names the variable (FMI 2.0 describes both).
#[test]
fn names_fmi3_cannot_declare_are_refused_by_name() {
    let time = model_description_xml::<ToyTimeClash>().unwrap_err();
    assert!(
        matches!(
            time,
            DescriptionError::InvalidVariableName {
                variable: "time",
                ..
            }
        ),
        "{time}"
    );
    let clash = model_description_xml::<ToyArrayClash>().unwrap_err();
    assert!(
        matches!(&clash, DescriptionError::InvalidShape { reason } if reason.contains("\"q\"")),
        "{clash}"
    );
    assert!(fmi2::model_description::model_description_xml::<ToyTimeClash>().is_ok());
    assert!(fmi2::model_description::model_description_xml::<ToyArrayClash>().is_ok());
}

/// The per-leg quantities of the issue are arrays of three, one Dimension each.
#[test]
fn per_leg_quantities_are_arrays_of_three() {
    let dimensions = |xml: &str, name: &str| -> Vec<Option<u64>> {
        let document = parse3(xml);
        let v = document
            .model_variables
            .variables
            .iter()
            .map(|e| e.split().1)
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        v.dimensions.iter().map(|d| d.start).collect()
    };
    let plant = xml3::<PlantFmu>();
    let controller = xml3::<ControllerFmu>();
    let system = xml3::<MotionSystemFmu>();
    for (xml, name) in [
        (&plant, "q"),
        (&plant, "u"),
        (&controller, "q"),
        (&controller, "u"),
        (&controller, "q_ref"),
        (&system, "q"),
        (&system, "u"),
        (&system, "q_ref"),
    ] {
        assert_eq!(dimensions(xml, name), [Some(3)], "{name}");
    }
    // Roll, pitch (rad/s) and heave (m/s) differ in unit: scalars with their FMI 2.0 names.
    assert!(dimensions(&controller, "reference_speed_limit[3]").is_empty());
}

#[test]
fn the_token_is_the_one_the_xml_states_and_follows_the_description() {
    fn stated<M: FmuModel>() -> String {
        let generated = generate::<M>().unwrap();
        let document = parse3(&generated.xml);
        assert_eq!(document.instantiation_token, generated.instantiation_token);
        assert_eq!(instantiation_token::<M>(), generated.instantiation_token);
        assert_eq!(
            try_instantiation_token::<M>(),
            Ok(generated.instantiation_token.clone())
        );
        let token = &generated.instantiation_token;
        assert!(
            token.len() == 38 && token.starts_with('{') && token.ends_with('}'),
            "{token}"
        );
        token.clone()
    }
    let tokens = [
        stated::<ToyPlant>(),
        stated::<ToyPlantRetuned>(),
        stated::<ToyPlantRedescribed>(),
        stated::<PlantFmu>(),
        stated::<ControllerFmu>(),
        stated::<MotionSystemFmu>(),
        stated::<CueingFmu>(),
        stated::<CueingChainFmu>(),
    ];
    let distinct: BTreeSet<&String> = tokens.iter().collect();
    assert_eq!(distinct.len(), tokens.len(), "{tokens:?}");
    // Another document than FMI 2.0's, so another identifier.
    assert_ne!(
        instantiation_token::<PlantFmu>(),
        fmi2::model_description::model_guid::<PlantFmu>().unwrap()
    );
    // Deterministic.
    assert_eq!(instantiation_token::<PlantFmu>(), stated::<PlantFmu>());
}

/// The committed `modelDescription/fmi3/*.xml` are exactly what the code generates, as for
/// FMI 2.0 (tests/model_description_files.rs).
fn committed_file_is_current<M: FmuModel>() {
    let generated = generate::<M>()
        .unwrap_or_else(|e| panic!("{}: the declarations are refused: {e}", M::MODEL_IDENTIFIER));
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3")
        .join(format!("{}.xml", M::MODEL_IDENTIFIER));
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    assert!(
        committed == generated.xml,
        "{} is stale: run `cargo run --release -p fmu-build` and commit the result",
        path.display()
    );
}

#[test]
fn committed_fmi3_descriptions_are_current() {
    committed_file_is_current::<PlantFmu>();
    committed_file_is_current::<ControllerFmu>();
    committed_file_is_current::<MotionSystemFmu>();
    committed_file_is_current::<CueingFmu>();
    committed_file_is_current::<CueingChainFmu>();
}

/// The table of arrays among the connectors in docs/fmi3.md is exactly what the descriptions
/// declare: every input and output array and `time`, with its length and value reference.
#[test]
fn the_guide_lists_the_connector_arrays_as_generated() {
    fn rows<M: FmuModel>() -> Vec<String> {
        let id = M::MODEL_IDENTIFIER;
        parse3(&xml3::<M>())
            .model_variables
            .variables
            .iter()
            .map(|e| e.split().1)
            .filter_map(|v| {
                let vr = v.value_reference;
                if v.causality == "independent" {
                    return Some(format!(
                        "| `{id}` | `{}` | independent | 1 | {vr} | (none: FMI 3.0 only) |",
                        v.name
                    ));
                }
                let io = v.causality == "input" || v.causality == "output";
                let n = u32::try_from(v.dimensions.first()?.start?).unwrap();
                io.then(|| {
                    format!(
                        "| `{id}` | `{0}` | {1} | {n} | {vr} | `{0}[1]`…`{0}[{n}]` ({vr}…{2}) |",
                        v.name,
                        v.causality,
                        vr + n - 1
                    )
                })
            })
            .collect()
    }
    let page = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/fmi3.md");
    let text = std::fs::read_to_string(&page).expect("docs/fmi3.md");
    let table = text
        .split("<!-- fmi3-connector-arrays")
        .nth(1)
        .expect("the marked table in docs/fmi3.md");
    let documented: Vec<String> = table
        .lines()
        .skip(1)
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(str::to_owned)
        .collect();
    let generated: Vec<String> = [
        rows::<PlantFmu>(),
        rows::<ControllerFmu>(),
        rows::<MotionSystemFmu>(),
        rows::<CueingFmu>(),
        rows::<CueingChainFmu>(),
    ]
    .concat();
    assert_eq!(documented, generated, "docs/fmi3.md's table is stale");
}

/// The documentation page names each FMI 3.0 array as the description declares it (name,
/// length, value reference) and FMI 3.0's `time` with its value reference.
#[test]
fn the_documentation_page_names_the_fmi3_arrays() {
    fn check<M: FmuModel>() {
        let page = pneumatic_platform::fmi::documentation_html::<M>();
        let document = parse3(&xml3::<M>());
        let mut arrays = 0;
        for v in document
            .model_variables
            .variables
            .iter()
            .map(|e| e.split().1)
        {
            if v.causality == "independent" {
                let time = format!("<code>time</code> (value reference {})", v.value_reference);
                assert!(page.contains(&time), "{}: no {time}", M::MODEL_IDENTIFIER);
            }
            if let Some(n) = v.dimensions.first().and_then(|d| d.start) {
                arrays += 1;
                let name = &v.name;
                let note = format!(
                    "<code>{name}</code> = <code>{name}[1]</code>…<code>{name}[{n}]</code> \
                     (value reference {})",
                    v.value_reference
                );
                assert!(page.contains(&note), "{}: no {note}", M::MODEL_IDENTIFIER);
            }
        }
        assert_eq!(
            page.matches("</code>…<code>").count(),
            arrays,
            "{}: every array once, no other",
            M::MODEL_IDENTIFIER
        );
    }
    check::<PlantFmu>();
    check::<ControllerFmu>();
    check::<MotionSystemFmu>();
    check::<CueingFmu>();
    check::<CueingChainFmu>();
}
