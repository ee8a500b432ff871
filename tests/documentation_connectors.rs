//! The connector tables of `docs/connectors.md` list exactly the FMUs' inputs and outputs, with
//! their units.

use pneumatic_platform::fmi::{Causality, FmuModel, VariableKind};
use pneumatic_platform::fmus::{ControllerFmu, PlantFmu};

/// The guide that documents the connectors, relative to the repository root.
const PAGE: &str = "docs/connectors.md";

/// The rows of the table that follows the line `` `IDENTIFIER`: `` in the page.
fn table_rows(page: &str, identifier: &str) -> Vec<String> {
    let heading = format!("`{identifier}`:");
    let start = page
        .lines()
        .position(|l| l.trim() == heading)
        .unwrap_or_else(|| panic!("{PAGE} has no connector table for {identifier}"));
    page.lines()
        .skip(start + 1)
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(str::to_string)
        .collect()
}

fn check<M: FmuModel>() {
    let page = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(PAGE))
        .unwrap_or_else(|e| panic!("{PAGE}: {e}"));
    let rows = table_rows(&page, M::MODEL_IDENTIFIER);
    let expected: Vec<String> = M::variables()
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Output))
        .map(|v| {
            let unit = match &v.kind {
                VariableKind::Real { unit, .. } => unit.unwrap_or(""),
                _ => "",
            };
            let causality = if v.causality == Causality::Input {
                "input"
            } else {
                "output"
            };
            format!(
                "| `{}` | {causality} | {unit} | {} |",
                v.name, v.description
            )
        })
        .collect();
    assert_eq!(
        rows,
        expected,
        "{PAGE}: connector table of {}",
        M::MODEL_IDENTIFIER
    );
}

#[test]
fn plant_connectors_are_documented() {
    check::<PlantFmu>();
}

#[test]
fn controller_connectors_are_documented() {
    check::<ControllerFmu>();
}
