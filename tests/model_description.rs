//! modelDescription.xml generation, checked by reading the XML back: GUID, start values,
//! ModelStructure, units, the refusal of illegal declarations, and the documentation page.

#[macro_use]
mod fmi2_toy_models;

use std::collections::BTreeSet;

use fmi2_toy_models::{
    ToyCombinations, ToyMinimal, ToyPlant, ToyPlantRedescribed, ToyPlantRetuned,
};
use pneumatic_platform::fmi::fmi2::model_description::{
    generate, model_description_xml, model_guid, DescriptionError,
};
use pneumatic_platform::fmi::{
    documentation_html, Causality, EnumerationType, FmuModel, Getter, Initial, Setter, Variability,
    Variable, VariableKind,
};
use serde::Deserialize;

// ---- The XML read back, independently of the generator's own structs. ----

#[derive(Deserialize)]
struct Document {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: String,
    #[serde(rename = "@generationDateAndTime")]
    generation_date: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Deserialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
}

#[derive(Deserialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    units: Vec<Unit>,
}

#[derive(Deserialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "DisplayUnit", default)]
    display_units: Vec<DisplayUnit>,
}

#[derive(Deserialize)]
struct DisplayUnit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<SimpleType>,
}

#[derive(Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: String,
}

#[derive(Deserialize)]
struct LogCategories {
    #[serde(rename = "Category", default)]
    categories: Vec<Named>,
}

#[derive(Deserialize)]
struct Named {
    #[serde(rename = "@name")]
    name: String,
}

#[derive(Deserialize)]
struct DefaultExperiment {
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

#[derive(Deserialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@causality")]
    causality: String,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    boolean: Option<TypeAttributes>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<TypeAttributes>,
}

#[derive(Deserialize)]
struct TypeAttributes {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
}

impl ScalarVariable {
    fn attributes(&self) -> &TypeAttributes {
        let all = [&self.real, &self.integer, &self.boolean, &self.enumeration];
        let present: Vec<_> = all.into_iter().flatten().collect();
        assert_eq!(present.len(), 1, "{}: exactly one type element", self.name);
        present[0]
    }
}

#[derive(Deserialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives")]
    derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<Unknowns>,
}

#[derive(Deserialize)]
struct Unknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<Index>,
}

#[derive(Deserialize)]
struct Index {
    #[serde(rename = "@index")]
    index: u32,
}

fn indices(unknowns: &Option<Unknowns>) -> Vec<u32> {
    unknowns
        .as_ref()
        .map(|u| u.unknowns.iter().map(|i| i.index).collect())
        .unwrap_or_default()
}

fn parse(xml: &str) -> Document {
    quick_xml::de::from_str(xml).unwrap_or_else(|e| panic!("generated XML does not parse: {e}"))
}

fn xml_of<M: FmuModel>() -> String {
    model_description_xml::<M>().unwrap_or_else(|e| panic!("{}: {e}", M::MODEL_IDENTIFIER))
}

/// FNV-1a 128, written again here so the test does not trust the generator's hash.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    let mut hash: u128 = 0x6c62272e07bb014262b821756295c58d;
    for &byte in bytes {
        hash ^= byte as u128;
        hash = hash.wrapping_mul((1u128 << 88) + 0x13b);
    }
    hash
}

// ---- What the standard expects, computed from the declarations. ----

/// FMI 2.0's default initial for a causality/variability pair.
fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    match (causality, variability) {
        (Causality::Input | Causality::Independent, _) => None,
        (Causality::Parameter, _) | (_, Variability::Constant) => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    }
}

fn effective_initial<M>(variable: &Variable<M>) -> Option<Initial> {
    variable
        .initial
        .or(default_initial(variable.causality, variable.variability))
}

fn expects_start<M>(variable: &Variable<M>) -> bool {
    variable.causality == Causality::Input
        || matches!(
            effective_initial(variable),
            Some(Initial::Exact | Initial::Approx)
        )
}

/// The default value as the getter reports it, in a comparable form.
fn default_value<M: FmuModel>(variable: &Variable<M>, model: &M) -> String {
    match &variable.kind {
        VariableKind::Real { get, .. } => format!("{:?}", get.read(model).to_bits()),
        VariableKind::Integer { get, .. } | VariableKind::Enumeration { get, .. } => {
            get.read(model).to_string()
        }
        VariableKind::Boolean { get, .. } => get.read(model).to_string(),
    }
}

fn written_value<M>(variable: &Variable<M>, start: &str) -> String {
    match &variable.kind {
        VariableKind::Real { .. } => {
            let value: f64 = start.parse().unwrap_or_else(|e| panic!("{start}: {e}"));
            format!("{:?}", value.to_bits())
        }
        _ => start.to_owned(),
    }
}

fn check_against_declarations<M: FmuModel>() {
    let xml = xml_of::<M>();
    let document = parse(&xml);
    let declared = M::variables();
    let written = &document.model_variables.variables;
    let model = M::new_default();

    assert_eq!(document.fmi_version, "2.0");
    assert_eq!(document.model_name, M::MODEL_IDENTIFIER);
    assert_eq!(document.co_simulation.model_identifier, M::MODEL_IDENTIFIER);
    assert_eq!(document.naming, "structured");
    assert!(document.generation_date.is_none());
    assert!(document.co_simulation.can_get_and_set_fmu_state);
    assert!(document.co_simulation.can_serialize_fmu_state);
    assert!(document.co_simulation.variable_step);
    assert_eq!(written.len(), declared.len());

    let mut expected_outputs = Vec::new();
    let mut expected_initial_unknowns = Vec::new();
    for (position, (variable, xml_variable)) in declared.iter().zip(written).enumerate() {
        let index = position as u32 + 1;
        assert_eq!(xml_variable.name, variable.name);
        assert_eq!(
            xml_variable.value_reference, position as u32,
            "{}",
            variable.name
        );
        let attributes = xml_variable.attributes();
        match (&attributes.start, expects_start(variable)) {
            (Some(start), true) => assert_eq!(
                written_value(variable, start),
                default_value(variable, &model),
                "{}: start is not new_default()'s value",
                variable.name
            ),
            (None, false) => {}
            (start, expected) => panic!(
                "{}: start {start:?}, but a start is {}expected",
                variable.name,
                if expected { "" } else { "not " }
            ),
        }
        // `initial` only where declared.
        assert_eq!(xml_variable.initial.is_some(), variable.initial.is_some());

        if variable.causality == Causality::Output {
            assert_eq!(xml_variable.causality, "output");
            expected_outputs.push(index);
        }
        let unknown = match variable.causality {
            Causality::Output => matches!(
                effective_initial(variable),
                Some(Initial::Calculated | Initial::Approx)
            ),
            Causality::CalculatedParameter => true,
            _ => false,
        };
        if unknown {
            expected_initial_unknowns.push(index);
        }
    }
    let structure = &document.model_structure;
    assert_eq!(indices(&structure.outputs), expected_outputs, "Outputs");
    assert_eq!(
        indices(&structure.initial_unknowns),
        expected_initial_unknowns,
        "InitialUnknowns"
    );
    assert!(structure.derivatives.is_none());

    // Every index points at the variable it claims to.
    for index in indices(&structure.outputs) {
        assert_eq!(written[index as usize - 1].causality, "output");
    }

    // Units: exactly the ones used.
    let used: BTreeSet<String> = written
        .iter()
        .filter_map(|v| v.attributes().unit.clone())
        .collect();
    let defined: BTreeSet<String> = document
        .unit_definitions
        .iter()
        .flat_map(|u| u.units.iter().map(|unit| unit.name.clone()))
        .collect();
    assert_eq!(
        defined, used,
        "UnitDefinitions must list exactly the units used"
    );
    for variable in written {
        if let Some(display) = &variable.attributes().display_unit {
            let unit = variable
                .attributes()
                .unit
                .as_ref()
                .expect("display unit needs unit");
            let definition = document
                .unit_definitions
                .iter()
                .flat_map(|u| &u.units)
                .find(|u| &u.name == unit)
                .expect("unit defined");
            assert!(definition.display_units.iter().any(|d| &d.name == display));
        }
    }

    // Types: exactly the ones used.
    let used_types: BTreeSet<String> = written
        .iter()
        .filter_map(|v| v.attributes().declared_type.clone())
        .collect();
    let defined_types: BTreeSet<String> = document
        .type_definitions
        .iter()
        .flat_map(|t| t.simple_types.iter().map(|s| s.name.clone()))
        .collect();
    assert_eq!(defined_types, used_types);

    let experiment = M::default_experiment();
    assert_eq!(document.default_experiment.stop_time, experiment.stop_time);
    assert_eq!(document.default_experiment.step_size, experiment.step_size);
    let categories: Vec<_> = document
        .log_categories
        .categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    for expected in [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
    ] {
        assert!(categories.contains(&expected), "{expected} missing");
    }
}

#[test]
fn toy_models_are_described_as_declared() {
    check_against_declarations::<ToyPlant>();
    check_against_declarations::<ToyCombinations>();
    check_against_declarations::<ToyMinimal>();
}

#[test]
fn xml_is_utf8_declared_and_indented_by_two() {
    let xml = xml_of::<ToyPlant>();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    assert!(xml.contains("\n  <CoSimulation "));
    assert!(xml.contains("\n    <ScalarVariable "));
    assert!(xml.ends_with("</fmiModelDescription>\n"));
}

#[test]
fn radian_is_shown_in_degrees() {
    let document = parse(&xml_of::<ToyPlant>());
    let rad = document
        .unit_definitions
        .iter()
        .flat_map(|u| &u.units)
        .find(|u| u.name == "rad")
        .expect("rad is used by roll");
    let deg = rad
        .display_units
        .iter()
        .find(|d| d.name == "deg")
        .expect("deg");
    assert_eq!(deg.factor, 180.0 / std::f64::consts::PI);
}

#[test]
fn tiny_and_exact_numbers_are_written_as_valid_doubles() {
    let xml = xml_of::<ToyPlant>();
    assert!(xml.contains("start=\"1e-9\""), "tiny");
    assert!(xml.contains("start=\"0.246\""), "gain");
    assert!(!xml.contains("NaN") && !xml.contains("inf"));
}

#[test]
fn guid_is_the_hash_of_the_description_with_an_empty_guid() {
    let generated = generate::<ToyPlant>().expect("generates");
    let document = parse(&generated.xml);
    assert_eq!(document.guid, generated.guid);
    let unsigned = generated
        .xml
        .replacen(&format!("guid=\"{}\"", generated.guid), "guid=\"\"", 1);
    let hex = format!("{:032x}", fnv1a_128(unsigned.as_bytes()));
    let expected = format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..]
    );
    assert_eq!(generated.guid, expected);
    assert_eq!(model_guid::<ToyPlant>().as_deref(), Ok(expected.as_str()));
}

#[test]
fn generation_is_deterministic() {
    assert_eq!(generate::<ToyPlant>(), generate::<ToyPlant>());
    assert_eq!(
        model_guid::<ToyCombinations>(),
        model_guid::<ToyCombinations>()
    );
}

#[test]
fn a_changed_default_changes_its_start_value_and_the_guid_only() {
    let original = xml_of::<ToyPlant>();
    let retuned = xml_of::<ToyPlantRetuned>();
    let differing: Vec<(&str, &str)> = original
        .lines()
        .zip(retuned.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(original.lines().count(), retuned.lines().count());
    assert_eq!(differing.len(), 2, "{differing:#?}");
    assert!(differing[0].0.contains("guid=\"{"));
    assert!(
        differing[1].0.contains("start=\"0.246\""),
        "{:?}",
        differing[1]
    );
    assert!(
        differing[1].1.contains("start=\"0.5\""),
        "{:?}",
        differing[1]
    );
    assert_ne!(model_guid::<ToyPlant>(), model_guid::<ToyPlantRetuned>());
}

#[test]
fn a_changed_description_changes_the_guid() {
    let guids = [
        model_guid::<ToyPlant>(),
        model_guid::<ToyPlantRetuned>(),
        model_guid::<ToyPlantRedescribed>(),
    ];
    assert_ne!(guids[0], guids[2]);
    assert_ne!(guids[1], guids[2]);
}

#[test]
fn optional_elements_vanish_when_empty() {
    let xml = xml_of::<ToyMinimal>();
    for absent in [
        "<UnitDefinitions",
        "<TypeDefinitions",
        "<Outputs",
        "<InitialUnknowns",
    ] {
        assert!(!xml.contains(absent), "{absent} in\n{xml}");
    }
    assert!(xml.contains("<ModelStructure/>"), "{xml}");
}

// ---- Declarations FMI 2.0 does not allow. ----

const SPARSE: EnumerationType = EnumerationType {
    name: "Sparse",
    description: "",
    items: &[("one", 1, ""), ("three", 3, "")],
};

toy_model!(
    ParameterContinuous,
    "Bad",
    [real!("k", Parameter, Continuous, None)]
);
toy_model!(OutputFixed, "Bad", [real!("y", Output, Fixed, None)]);
toy_model!(
    InputWithInitial,
    "Bad",
    [real!("u[1]", Input, Continuous, Some(Initial::Exact))]
);
toy_model!(
    ParameterApprox,
    "Bad",
    [real!("k", Parameter, Fixed, Some(Initial::Approx))]
);
toy_model!(
    ConstantApprox,
    "Bad",
    [real!("c", Output, Constant, Some(Initial::Approx))]
);
toy_model!(
    TwoIndependents,
    "Bad",
    [
        real!("t", Independent, Continuous, None),
        real!("t2", Independent, Continuous, None)
    ]
);
toy_model!(
    IntegerContinuous,
    "Bad",
    [Variable {
        name: "n",
        description: "",
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: None,
        kind: VariableKind::Integer {
            min: None,
            max: None,
            get: Getter::Fn(|m| m.n),
            set: None
        },
    }]
);
toy_model!(
    UnknownUnit,
    "Bad",
    [real!(
        "d",
        Parameter,
        Fixed,
        None,
        Some("mm"),
        None,
        None,
        None
    )]
);
toy_model!(
    UnknownDisplayUnit,
    "Bad",
    [real!(
        "d",
        Parameter,
        Fixed,
        None,
        Some("m"),
        Some("deg"),
        None,
        None
    )]
);
toy_model!(
    DisplayWithoutUnit,
    "Bad",
    [real!(
        "d",
        Parameter,
        Fixed,
        None,
        None,
        Some("deg"),
        None,
        None
    )]
);
toy_model!(
    DefaultBelowMin,
    "Bad",
    [real!(
        "d",
        Parameter,
        Fixed,
        None,
        Some("m"),
        None,
        Some(1.0),
        None
    )]
);
toy_model!(
    EmptyRange,
    "Bad",
    [real!(
        "d",
        Output,
        Continuous,
        None,
        None,
        None,
        Some(2.0),
        Some(1.0)
    )]
);
toy_model!(
    NanDefault,
    "Bad",
    [Variable {
        name: "k",
        description: "",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            min_exclusive: false,
            get: Getter::Fn(|_| f64::NAN),
            set: None,
            slot: None,
        },
    }]
);
toy_model!(
    DuplicateName,
    "Bad",
    [
        real!("q[1]", Output, Continuous, None),
        real!("q[1]", Output, Continuous, None)
    ]
);
toy_model!(BadName, "Bad", [real!("q 1", Output, Continuous, None)]);
toy_model!(
    BadIdentifier,
    "Bad-Identifier",
    [real!("x", Output, Continuous, None)]
);
toy_model!(NoVariables, "Bad", []);
toy_model!(
    UnknownEnumeration,
    "Bad",
    [Variable {
        name: "mode",
        description: "",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Enumeration {
            type_name: "Nope",
            get: Getter::Fn(|m| m.n),
            set: None
        },
    }]
);
toy_model!(
    EnumerationDefaultNotAnItem,
    "Bad",
    [Variable {
        name: "mode",
        description: "",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Enumeration {
            type_name: "Sparse",
            get: Getter::Fn(|m| m.n),
            set: None
        },
    }],
    &[SPARSE]
);

fn refusal<M: FmuModel>() -> DescriptionError {
    let error = model_description_xml::<M>().expect_err("an illegal declaration was accepted");
    assert_eq!(
        model_guid::<M>(),
        Err(error.clone()),
        "the GUID must fail the same way"
    );
    error
}

#[test]
fn illegal_causality_variability_pairs_are_refused() {
    assert_eq!(
        refusal::<ParameterContinuous>(),
        DescriptionError::IllegalCausalityVariability {
            variable: "k",
            causality: Causality::Parameter,
            variability: Variability::Continuous,
        }
    );
    assert!(matches!(
        refusal::<OutputFixed>(),
        DescriptionError::IllegalCausalityVariability { variable: "y", .. }
    ));
    assert_eq!(
        refusal::<IntegerContinuous>(),
        DescriptionError::ContinuousNonReal { variable: "n" }
    );
}

#[test]
fn illegal_initials_are_refused() {
    assert_eq!(
        refusal::<InputWithInitial>(),
        DescriptionError::InitialNotAllowed {
            variable: "u[1]",
            causality: Causality::Input
        }
    );
    assert!(matches!(
        refusal::<ParameterApprox>(),
        DescriptionError::IllegalInitial {
            variable: "k",
            initial: Initial::Approx,
            ..
        }
    ));
    assert!(matches!(
        refusal::<ConstantApprox>(),
        DescriptionError::IllegalInitial { variable: "c", .. }
    ));
    assert_eq!(
        refusal::<TwoIndependents>(),
        DescriptionError::MultipleIndependentVariables {
            first: "t",
            second: "t2"
        }
    );
}

#[test]
fn unknown_units_are_refused_with_the_variable_named() {
    let error = refusal::<UnknownUnit>();
    assert_eq!(
        error,
        DescriptionError::UnknownUnit {
            variable: "d",
            unit: "mm"
        }
    );
    let message = error.to_string();
    assert!(
        message.contains("\"mm\"") && message.contains("variable d"),
        "{message}"
    );
    assert!(matches!(
        refusal::<UnknownDisplayUnit>(),
        DescriptionError::UnknownDisplayUnit {
            display_unit: "deg",
            unit: "m",
            ..
        }
    ));
    assert!(matches!(
        refusal::<DisplayWithoutUnit>(),
        DescriptionError::DisplayUnitWithoutUnit { .. }
    ));
}

#[test]
fn bad_values_are_refused() {
    assert!(matches!(
        refusal::<DefaultBelowMin>(),
        DescriptionError::StartOutOfRange { variable: "d", .. }
    ));
    assert!(matches!(
        refusal::<EmptyRange>(),
        DescriptionError::EmptyRange { variable: "d", .. }
    ));
    assert!(matches!(
        refusal::<NanDefault>(),
        DescriptionError::NonFinite { variable: "k", .. }
    ));
    assert_eq!(
        refusal::<EnumerationDefaultNotAnItem>(),
        DescriptionError::EnumerationStartNotAnItem {
            variable: "mode",
            type_name: "Sparse",
            start: 2
        }
    );
    assert!(matches!(
        refusal::<UnknownEnumeration>(),
        DescriptionError::UnknownEnumerationType {
            type_name: "Nope",
            ..
        }
    ));
}

#[test]
fn bad_names_are_refused() {
    assert_eq!(
        refusal::<DuplicateName>(),
        DescriptionError::DuplicateVariableName { variable: "q[1]" }
    );
    assert!(matches!(
        refusal::<BadName>(),
        DescriptionError::InvalidVariableName {
            variable: "q 1",
            ..
        }
    ));
    assert!(matches!(
        refusal::<BadIdentifier>(),
        DescriptionError::InvalidModelIdentifier { .. }
    ));
    assert_eq!(refusal::<NoVariables>(), DescriptionError::NoVariables);
}

// ---- documentation/index.html ----

#[test]
fn documentation_lists_connectors_and_parameters_escaped() {
    let html = documentation_html::<ToyPlant>();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("A toy plant &amp; its &lt;gain&gt;"));
    assert!(!html.contains("<gain>"));
    assert!(html.contains("Roll angle &quot;theta&quot;"));
    assert!(html.contains("feed-forward &amp; integrator &lt;ours&gt;"));

    let section = |title: &str| {
        let start = html.find(&format!(">{title}</h2>")).expect(title);
        let end = html[start..].find("</table>").expect("table end") + start;
        html[start..end].to_owned()
    };
    let connectors = section("Connectors");
    let parameters = section("Parameters and valid ranges");
    let row = |table: &str, name: &str| {
        table
            .lines()
            .find(|line| line.contains(&format!("<code>{name}</code>")))
            .map(str::to_owned)
    };
    for variable in ToyPlant::variables() {
        let in_connectors = row(&connectors, variable.name).is_some();
        let in_parameters = row(&parameters, variable.name).is_some();
        assert_eq!(
            in_connectors,
            matches!(variable.causality, Causality::Input | Causality::Output),
            "{}",
            variable.name
        );
        // Calculated parameters are listed with the parameters, their value "(calculated)".
        assert_eq!(
            in_parameters,
            matches!(
                variable.causality,
                Causality::Parameter | Causality::CalculatedParameter
            ),
            "{}",
            variable.name
        );
    }
    let roll = row(&connectors, "roll").expect("roll");
    assert!(
        roll.contains("rad (shown in deg)") && roll.contains("output"),
        "{roll}"
    );
    let gain = row(&parameters, "gain").expect("gain");
    assert!(
        gain.contains("<td>0.246 m/(V.s3)</td>") && gain.contains("<td>m/(V.s3)</td>"),
        "{gain}"
    );
    let mode = row(&parameters, "mode").expect("mode");
    assert!(
        mode.contains("cascade (2)") && mode.contains("tunable"),
        "{mode}"
    );
    // Default from new_default: the retuned toy documents its own gain.
    let retuned = documentation_html::<ToyPlantRetuned>();
    assert!(retuned.contains("<td>0.5 m/(V.s3)</td>"));
}
