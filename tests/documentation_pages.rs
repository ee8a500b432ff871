//! Each FMU's `documentation/index.html`: well-formed, self-contained, with the model's
//! equations, wiring and communication-step sections, and every parameter with its unit,
//! default (in the display unit) and the valid range it declares. The rendering itself is
//! checked by `tests/python/test_documentation.py` (headless Chromium).

use quick_xml::events::Event;
use quick_xml::Reader;

use pneumatic_platform::fmi::documentation_html;
use pneumatic_platform::fmi::{Causality, FmuModel, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu, LARGEST_STABLE_STEP,
};

/// Ends each cell of a row's text (descriptions contain `|`).
const CELL: char = '\u{1f}';

/// The page's elements must nest and close (void elements written `<meta/>`), so any XML
/// parser reads it; returns the text of the table row of each parameter, by name.
fn parse(page: &str) -> Vec<(String, String)> {
    let mut reader = Reader::from_str(page);
    let mut open: Vec<String> = Vec::new();
    let mut rows = Vec::new();
    let mut row: Option<String> = None;
    loop {
        match reader.read_event() {
            Ok(Event::Start(tag)) => {
                let name = tag.name().as_ref().to_string();
                if name == "tr" {
                    row = Some(String::new());
                }
                open.push(name);
            }
            Ok(Event::End(tag)) => {
                let name = tag.name().as_ref().to_string();
                assert_eq!(
                    open.pop().as_deref(),
                    Some(name.as_str()),
                    "unbalanced </{name}>"
                );
                match (name.as_str(), row.as_mut()) {
                    ("tr", Some(_)) => {
                        let text = row.take().unwrap_or_default();
                        let first = text.split(CELL).next().unwrap_or("").trim().to_string();
                        rows.push((first, text));
                    }
                    ("td" | "th", Some(text)) => text.push(CELL),
                    _ => {}
                }
            }
            Ok(Event::Text(text)) => {
                if let Some(row) = row.as_mut() {
                    row.push_str(&text.xml10_content());
                }
            }
            Ok(Event::GeneralRef(reference)) => {
                let named = match reference.as_ref() {
                    "amp" => Some('&'),
                    "lt" => Some('<'),
                    "gt" => Some('>'),
                    "quot" => Some('"'),
                    _ => None,
                };
                let c = match named {
                    Some(c) => c,
                    None => reference
                        .resolve_char_ref()
                        .ok()
                        .flatten()
                        .unwrap_or_else(|| panic!("unknown entity &{};", reference.as_ref())),
                };
                if let Some(row) = row.as_mut() {
                    row.push(c);
                }
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("not well-formed at {}: {e}", reader.buffer_position()),
        }
    }
    assert!(open.is_empty(), "unclosed elements: {open:?}");
    rows
}

/// The row of a parameter in the parameter table (the table whose rows have six cells).
fn parameter_row<'a>(rows: &'a [(String, String)], name: &str) -> &'a str {
    rows.iter()
        .find(|(first, text)| first == name && text.matches(CELL).count() == 6)
        .map(|(_, text)| text.as_str())
        .unwrap_or_else(|| panic!("no parameter row for {name}"))
}

fn check_page<M: FmuModel>(must_contain: &[&str]) -> String {
    let page = documentation_html::<M>();
    let id = M::MODEL_IDENTIFIER;
    let rows = parse(page.trim_start_matches("<!DOCTYPE html>\n"));
    for forbidden in ["<script", "src=", "<link", "<img", "@import", "url(http"] {
        assert!(!page.contains(forbidden), "{id}: the page has {forbidden}");
    }
    // Links only to its own sections (the one namespace URI is not a resource).
    for (k, _) in page.match_indices("href=\"") {
        assert!(page[k + 6..].starts_with('#'), "{id}: an external link");
    }
    for title in ["Model and equations", "Wiring", "Communication step"] {
        assert!(page.contains(&format!("{title}</h2>")), "{id}: no {title}");
    }
    for text in must_contain {
        assert!(page.contains(text), "{id}: the page lacks {text:?}");
    }
    // Every placeholder of the fragments was substituted (`src/fmus/pages.rs`).
    for placeholder in [
        "{default:",
        "{ms:",
        "{const:",
        "{experiment:",
        "{figure:",
        "{label}",
    ] {
        assert!(
            !page.contains(placeholder),
            "{id}: {placeholder} left in the page"
        );
    }
    let model = M::new_default();
    for variable in M::variables() {
        if variable.causality != Causality::Parameter {
            continue;
        }
        let row = parameter_row(&rows, variable.name);
        if let VariableKind::Real {
            unit,
            min,
            max,
            min_exclusive,
            get,
            ..
        } = &variable.kind
        {
            if let Some(unit) = unit {
                assert!(
                    row.contains(unit),
                    "{id}: {} row lacks its unit: {row}",
                    variable.name
                );
            }
            let default = get.read(&model);
            assert!(
                format_default(default)
                    .iter()
                    .any(|text| row.contains(text.as_str())),
                "{id}: {} row lacks its default {default}: {row}",
                variable.name
            );
            match (min, max) {
                (None, None) => assert!(
                    row.contains("any finite value")
                        || M::parameter_rules()
                            .iter()
                            .any(|r| r.parameter == variable.name),
                    "{id}: {} row: {row}",
                    variable.name
                ),
                _ => assert!(
                    row.contains('≥') || row.contains('>') || row.contains(" to "),
                    "{id}: {} row does not give its declared range: {row}",
                    variable.name
                ),
            }
            // The strictness the declaration says, and no other.
            if min.is_some() {
                let range_cell = row.split(CELL).nth(4).unwrap_or_default();
                assert_eq!(
                    range_cell.trim_start().starts_with("> "),
                    *min_exclusive,
                    "{id}: {} range cell: {range_cell}",
                    variable.name
                );
            }
        }
    }
    page
}

/// The texts a default may be written as: Rust's shortest round-trip form, plain or
/// scientific (the XML layer's choice).
fn format_default(value: f64) -> [String; 2] {
    [format!("{value}"), format!("{value:e}")]
}

#[test]
fn the_plant_page_has_its_equations_wiring_ranges_and_step() {
    let page = check_page::<PlantFmu>(&[
        "b0[i]/m",
        "c1[i]/m",
        "<code>u_max</code>",
        "<code>v_max</code>",
        "<code>leg_length_offset[i]</code>",
        "<code>K_M_roll</code>",
        "<code>sigma_q</code>",
        "1 ms",
        &format!("{} ms", LARGEST_STABLE_STEP * 1e3),
        "<svg",
    ]);
    // The identified coefficients are the declared defaults, not typed into the text.
    let model = PlantFmu::new_default();
    let default = |name: &str| {
        PlantFmu::variables()
            .iter()
            .find_map(|v| match &v.kind {
                VariableKind::Real { get, .. } if v.name == name => Some(get.read(&model)),
                _ => None,
            })
            .unwrap()
    };
    let leg1 = format!(
        "b0 = {}, c1 = {}, c0 = {}",
        default("b0[1]"),
        default("c1[1]"),
        default("c0[1]")
    );
    assert!(page.contains(&leg1), "the plant page lacks {leg1}");
    let rows = parse(page.trim_start_matches("<!DOCTYPE html>\n"));
    // The azimuth's default in its display unit first, the SI value beside it.
    let azimuth = parameter_row(&rows, "azimuth[1]");
    assert!(azimuth.contains("180 deg (3.14159"), "{azimuth}");
    assert!(parameter_row(&rows, "payload").contains("0.5 to 2"));
    assert!(parameter_row(&rows, "b0[1]").contains("> 0 m/(V.s3)"));
    assert!(parameter_row(&rows, "sigma_q").contains("≥ 0 m"));
    let home = parameter_row(&rows, "home_stroke");
    assert!(
        home.contains("≥ 0 m") && home.contains("at most stroke"),
        "{home}"
    );
}

#[test]
fn the_controller_page_has_its_equations_wiring_ranges_and_step() {
    let page = check_page::<ControllerFmu>(&[
        "jc_gain[i]",
        "jc_num_b1[i]",
        "jc_den_a0[i]",
        "rjc_gain[i]",
        "Tustin",
        "<code>T_inner</code>",
        "eq. 16",
        "T_outer · K_I",
        "cascade_ff",
        "<code>design</code> = 2",
        &format!("{} ms", LARGEST_STABLE_STEP * 1e3),
    ]);
    let rows = parse(page.trim_start_matches("<!DOCTYPE html>\n"));
    assert!(parameter_row(&rows, "K_I[1]").contains("≥ 0 1/s"));
    assert!(parameter_row(&rows, "T_outer").contains("whole multiple of T_inner"));
    assert!(parameter_row(&rows, "mode").contains("1 to 3"));
}

#[test]
fn the_motion_system_page_has_both_parts_and_any_step() {
    let page =
        check_page::<MotionSystemFmu>(&["b0[i]/m", "jc_gain[i]", "Any communication step", "<svg"]);
    assert_eq!(page.matches("id=\"loop-arrow\"").count(), 1);
    // One figure source: the two-FMU page's figure is the same drawing, without the frame.
    let figure = |page: &str| {
        let start = page.find("<rect x=\"20\"").unwrap();
        let end = page[start..].find("</svg>").unwrap();
        page[start..start + end].to_owned()
    };
    let two_fmu = documentation_html::<PlantFmu>();
    let strip = |f: String| {
        f.replace("CascadeController", "controller")
            .replace("PneumaticPlatform", "plant")
    };
    assert_eq!(
        strip(figure(&two_fmu)),
        strip(figure(&page)).replace(" (every T_inner)", "")
    );
}

#[test]
fn the_cueing_page_has_its_channels_and_step() {
    let page = check_page::<CueingFmu>(&[
        "<code>omega_tilt</code>",
        "<code>zeta_rotation</code>",
        "<code>omega_heave_break</code>",
        "<code>tilt_rate_max</code>",
        "<code>guard_knee</code>",
        "<code>T_cueing</code>",
        "ISO 8855",
    ]);
    let rows = parse(page.trim_start_matches("<!DOCTYPE html>\n"));
    let omega = parameter_row(&rows, "omega_tilt");
    assert!(omega.contains("0.001 1/s to 100000 1/s"), "{omega}");
    assert!(omega.contains("Nyquist"), "{omega}");
    let tilt = parameter_row(&rows, "tilt_max");
    assert!(tilt.contains("deg (0.99 rad)"), "{tilt}");
}

/// The cueing chain's page: its own wiring and step, then its parts' equations.
#[test]
fn the_cueing_chain_page_has_its_parts_and_step() {
    check_page::<CueingChainFmu>(&[
        "<code>omega_tilt</code>",
        "b0[i]/m",
        "<code>T_cueing</code>",
        "in-process chain",
        "Any communication step",
    ]);
}

/// The well-formedness check can fail.
#[test]
#[should_panic(expected = "not well-formed")]
fn a_page_with_an_unclosed_element_is_refused() {
    parse("<html><body><p>text</body></html>");
}
