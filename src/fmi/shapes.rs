//! The shapes of a model's variables: how the one scalar table every adapter declares appears in
//! each standard.
//!
//! FMI 2.0 knows scalars only, so a per-leg quantity is declared as `q[1]`, `q[2]`, `q[3]`, one
//! table entry (and one value reference) each. FMI 3.0 has arrays: the same three entries are
//! one `Float64` variable `q` with `<Dimension start="3"/>`. The adapters declare each scalar
//! once, as today, and this module derives the FMI 3 view from the table, so neither standard's
//! variables are written down twice and the FMI 2 value references never change:
//!
//! - a run of consecutive entries named `base[1]`, `base[2]`, …, `base[n]` is one array `base`
//!   of length `n`; its elements must agree on everything FMI 3 declares once per array
//!   (causality, variability, initial, type, unit, display unit, bounds), or the table is
//!   refused with the name of the element that differs;
//! - every other entry is a scalar of the same name;
//! - the FMI 3 value reference of a variable is the FMI 2 value reference (table index) of its
//!   first element, so an array's elements are `vr .. vr + len`; the independent variable
//!   `time`, which FMI 3 requires and FMI 2 tables do not declare, takes the first free value
//!   reference, [`time_value_reference`] (the table's length).

use super::{Variable, VariableKind};

/// One FMI 3 variable: a run of `len` consecutive entries of the scalar table, starting at
/// `first` (its FMI 3 value reference).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fmi3Variable {
    /// The FMI 3 name: the entry's name for a scalar, the base name (`q` of `q[1]`) for an array.
    pub name: &'static str,
    /// The table index of the first element: the FMI 3 value reference.
    pub first: usize,
    /// The number of elements; 1 for a scalar.
    pub len: usize,
    /// Whether it is declared with a `<Dimension>` (an array, even of one element).
    pub is_array: bool,
}

impl Fmi3Variable {
    /// The table indices (FMI 2 value references) of its elements.
    pub fn elements(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.len
    }
}

/// The value reference FMI 3's `time` takes: the first one the table leaves free.
pub fn time_value_reference<M>(table: &[Variable<M>]) -> usize {
    table.len()
}

/// `("q", 2)` for `"q[2]"`; `None` for a name without a trailing one-based index.
pub fn split_index(name: &'static str) -> Option<(&'static str, usize)> {
    let open = name.rfind('[')?;
    let inner = name[open + 1..].strip_suffix(']')?;
    if open == 0 || inner.is_empty() || !inner.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let index: usize = inner.parse().ok()?;
    (index >= 1 && !inner.starts_with('0')).then_some((&name[..open], index))
}

/// The FMI 3 variables of a scalar table, in table order (see the module documentation). The
/// error names an entry whose array name is also declared otherwise.
pub fn fmi3_variables<M>(table: &[Variable<M>]) -> Result<Vec<Fmi3Variable>, String> {
    let mut variables = Vec::new();
    let mut i = 0;
    while i < table.len() {
        let len = array_run(table, i);
        if len == 0 {
            variables.push(Fmi3Variable {
                name: table[i].name,
                first: i,
                len: 1,
                is_array: false,
            });
            i += 1;
            continue;
        }
        let (base, _) = split_index(table[i].name).unwrap_or((table[i].name, 1));
        if variables.iter().any(|v: &Fmi3Variable| v.name == base)
            || table.iter().any(|v| v.name == base)
        {
            return Err(format!(
                "variable {:?}: the array name {base:?} is declared more than once",
                table[i].name
            ));
        }
        variables.push(Fmi3Variable {
            name: base,
            first: i,
            len,
            is_array: true,
        });
        i += len;
    }
    Ok(variables)
}

/// The length of the array starting at `table[i]`: the run `base[1]`, `base[2]`, … of entries
/// declared alike. 0 where none starts there, and for a run whose elements differ in something
/// FMI 3 declares once per array (the task-space limits, whose roll and pitch are in rad/s and
/// heave in m/s): such entries stay scalars and keep their FMI 2 names, which FMI 3's
/// structured naming convention allows.
fn array_run<M>(table: &[Variable<M>], i: usize) -> usize {
    let Some((base, 1)) = split_index(table[i].name) else {
        return 0;
    };
    let mut len = 1;
    while let Some(next) = table.get(i + len) {
        match split_index(next.name) {
            Some((b, k)) if b == base && k == len + 1 => len += 1,
            _ => break,
        }
    }
    let alike = table[i + 1..i + len]
        .iter()
        .all(|element| same_declaration(&table[i], element).is_ok());
    if alike {
        len
    } else {
        0
    }
}

/// Why `element` cannot share an array with `first`: an attribute FMI 3 declares once per array
/// differs.
fn same_declaration<M>(first: &Variable<M>, element: &Variable<M>) -> Result<(), String> {
    let differs = |what: &str| {
        Err(format!(
            "variable {:?}: its {what} differs from {:?}'s, so FMI 3.0 cannot declare them as \
             one array",
            element.name, first.name
        ))
    };
    if first.causality != element.causality {
        return differs("causality");
    }
    if first.variability != element.variability {
        return differs("variability");
    }
    if first.initial != element.initial {
        return differs("initial");
    }
    match (&first.kind, &element.kind) {
        (
            VariableKind::Real {
                unit: u1,
                display_unit: d1,
                min: lo1,
                max: hi1,
                min_exclusive: x1,
                ..
            },
            VariableKind::Real {
                unit: u2,
                display_unit: d2,
                min: lo2,
                max: hi2,
                min_exclusive: x2,
                ..
            },
        ) => {
            if u1 != u2 || d1 != d2 {
                return differs("unit");
            }
            if lo1.map(f64::to_bits) != lo2.map(f64::to_bits)
                || hi1.map(f64::to_bits) != hi2.map(f64::to_bits)
                || x1 != x2
            {
                return differs("range");
            }
        }
        (
            VariableKind::Integer {
                min: lo1, max: hi1, ..
            },
            VariableKind::Integer {
                min: lo2, max: hi2, ..
            },
        ) => {
            if lo1 != lo2 || hi1 != hi2 {
                return differs("range");
            }
        }
        (
            VariableKind::Enumeration { type_name: t1, .. },
            VariableKind::Enumeration { type_name: t2, .. },
        ) => {
            if t1 != t2 {
                return differs("enumeration type");
            }
        }
        (VariableKind::Boolean { .. }, VariableKind::Boolean { .. }) => {}
        _ => return differs("type"),
    }
    Ok(())
}

/// The description of an array, from its elements' descriptions: their common beginning and
/// end around what differs, the differing parts listed ("Measured stroke of actuator 1",
/// "…2", "…3" give "Measured stroke of actuator 1, 2, 3"; "Task gain of roll, eq. (14)",
/// "…pitch…", "…heave…" give "Task gain of roll, pitch, heave, eq. (14)"). Identical
/// descriptions stay as they are. Where the differing parts are more than words (they hold
/// punctuation or brackets: "Gain of actuator 1, eq. (4)", "…2, eq. (5)"), a shared end would cut
/// through them, so only the beginning is shared and the rest of each element's description
/// is listed whole, separated by semicolons ("Gain of actuator 1, eq. (4); 2, eq. (5)").
pub fn array_description(descriptions: &[&str]) -> String {
    let Some(first) = descriptions.first() else {
        return String::new();
    };
    if descriptions.iter().all(|d| d == first) {
        return (*first).to_string();
    }
    let prefix = descriptions
        .iter()
        .map(|d| common_prefix(first, d))
        .min()
        .unwrap_or(0);
    let suffix = descriptions
        .iter()
        .map(|d| common_suffix(&first[prefix..], &d[prefix.min(d.len())..]))
        .min()
        .unwrap_or(0);
    // Back up to a word boundary, so "actuator 1"/"actuator 2" keeps "actuator " whole and a
    // shared letter inside differing words ("roll"/"pitch") is not split off.
    let prefix = word_start(first, prefix);
    let middles: Vec<&str> = descriptions
        .iter()
        .map(|d| {
            let end = d.len() - suffix;
            &d[prefix.min(end)..end]
        })
        .collect();
    let is_words = |middle: &&str| !middle.contains(['(', ')', '[', ']', '{', '}', ':', ';', ',']);
    if !middles.iter().all(is_words) {
        let rests: Vec<&str> = descriptions.iter().map(|d| &d[prefix..]).collect();
        return format!("{}{}", &first[..prefix], rests.join("; "));
    }
    format!(
        "{}{}{}",
        &first[..prefix],
        middles.join(", "),
        &first[first.len() - suffix..]
    )
}

/// The length, in bytes and on a character boundary, of the common beginning of `a` and `b`.
fn common_prefix(a: &str, b: &str) -> usize {
    a.char_indices()
        .zip(b.chars())
        .find(|((_, x), y)| x != y)
        .map_or(a.len().min(b.len()), |((i, _), _)| i)
}

/// The length, in bytes and on a character boundary, of the common end of `a` and `b`.
fn common_suffix(a: &str, b: &str) -> usize {
    a.chars()
        .rev()
        .zip(b.chars().rev())
        .take_while(|(x, y)| x == y)
        .map(|(x, _)| x.len_utf8())
        .sum()
}

/// `at`, moved back to the start of the word it falls inside.
fn word_start(text: &str, at: usize) -> usize {
    if at == 0 || text[..at].ends_with(|c: char| !c.is_alphanumeric()) {
        return at;
    }
    text[..at]
        .rfind(|c: char| !c.is_alphanumeric())
        .map_or(0, |i| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::{Causality, Getter, Variability};

    struct M;

    fn real(name: &'static str, unit: &'static str) -> Variable<M> {
        Variable {
            name,
            description: "",
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: None,
            kind: VariableKind::Real {
                unit: Some(unit),
                display_unit: None,
                min: None,
                max: None,
                min_exclusive: false,
                get: Getter::Fn(|_| 0.0),
                set: None,
                slot: None,
            },
        }
    }

    #[test]
    fn indexed_names_split_and_others_do_not() {
        assert_eq!(split_index("q[2]"), Some(("q", 2)));
        assert_eq!(split_index("K_I[12]"), Some(("K_I", 12)));
        for name in ["q", "q[0]", "q[01]", "[1]", "q[]", "q[x]", "q[1]x"] {
            assert_eq!(split_index(name), None, "{name}");
        }
    }

    #[test]
    fn consecutive_elements_become_one_array_and_keep_their_references() {
        let table = [
            real("t", "s"),
            real("q[1]", "m"),
            real("q[2]", "m"),
            real("q[3]", "m"),
            real("u[1]", "V"),
        ];
        let v = fmi3_variables(&table).unwrap();
        let summary: Vec<_> = v
            .iter()
            .map(|v| (v.name, v.first, v.len, v.is_array))
            .collect();
        assert_eq!(
            summary,
            [("t", 0, 1, false), ("q", 1, 3, true), ("u", 4, 1, true)]
        );
        assert_eq!(v[1].elements(), 1..4);
        assert_eq!(time_value_reference(&table), 5);
    }

    #[test]
    fn runs_that_are_not_arrays_stay_scalars() {
        let names = |table: &[Variable<M>]| -> Vec<(&str, bool)> {
            fmi3_variables(table)
                .unwrap()
                .iter()
                .map(|v| (v.name, v.is_array))
                .collect()
        };
        let gap = [real("q[1]", "m"), real("q[3]", "m")];
        assert_eq!(names(&gap), [("q", true), ("q[3]", false)]);
        let late = [real("q[2]", "m")];
        assert_eq!(names(&late), [("q[2]", false)]);
        let units = [real("v[1]", "rad/s"), real("v[2]", "m/s")];
        assert_eq!(names(&units), [("v[1]", false), ("v[2]", false)]);
        assert!(same_declaration(&units[0], &units[1])
            .unwrap_err()
            .contains("unit"));
        let clash = [real("q", "m"), real("q[1]", "m")];
        assert!(fmi3_variables(&clash)
            .unwrap_err()
            .contains("more than once"));
    }

    #[test]
    fn an_array_description_lists_what_differs() {
        assert_eq!(
            array_description(&[
                "Measured stroke of actuator 1",
                "Measured stroke of actuator 2",
                "Measured stroke of actuator 3",
            ]),
            "Measured stroke of actuator 1, 2, 3"
        );
        assert_eq!(
            array_description(&[
                "Task gain of roll, eq. (14)",
                "Task gain of pitch, eq. (14)",
                "Task gain of heave, eq. (14)",
            ]),
            "Task gain of roll, pitch, heave, eq. (14)"
        );
        assert_eq!(
            array_description(&[
                "Gain b0 of actuator 1, eq. (4)",
                "Gain b0 of actuator 2, eq. (5)",
                "Gain b0 of actuator 3, eq. (5)",
            ]),
            "Gain b0 of actuator 1, eq. (4); 2, eq. (5); 3, eq. (5)"
        );
        assert_eq!(
            array_description(&[
                "Azimuth of leg 1 about z (180 deg: front)",
                "Azimuth of leg 2 about z",
            ]),
            "Azimuth of leg 1 about z (180 deg: front); 2 about z"
        );
        assert_eq!(
            array_description(&["Gain (leg 1)", "Gain (leg 2)"]),
            "Gain (leg 1, 2)"
        );
        assert_eq!(array_description(&["Same", "Same"]), "Same");
        assert_eq!(array_description(&["Only"]), "Only");
    }

    /// Every FMU's table has an FMI 3 shape, and the arrays it forms are the ones expected.
    fn arrays_of<F: crate::fmi::FmuModel>() -> Vec<(&'static str, usize)> {
        let variables = fmi3_variables(F::VARIABLES).unwrap_or_else(|e| panic!("{e}"));
        let covered: usize = variables.iter().map(|v| v.len).sum();
        assert_eq!(covered, F::VARIABLES.len(), "{}", F::MODEL_IDENTIFIER);
        variables
            .iter()
            .filter(|v| v.is_array)
            .map(|v| (v.name, v.len))
            .collect()
    }

    #[test]
    fn every_fmu_table_has_an_fmi3_shape() {
        use crate::fmus::{ControllerFmu, CueingFmu, MotionSystemFmu, PlantFmu};
        let plant = arrays_of::<PlantFmu>();
        assert!(
            plant.contains(&("q", 3)) && plant.contains(&("u", 3)),
            "{plant:?}"
        );
        let controller = arrays_of::<ControllerFmu>();
        assert!(controller.contains(&("q_ref", 3)), "{controller:?}");
        // Roll, pitch (rad/s) and heave (m/s): no FMI 3 array.
        assert!(!controller
            .iter()
            .any(|(n, _)| *n == "reference_speed_limit"));
        let system = arrays_of::<MotionSystemFmu>();
        assert!(system.contains(&("q", 3)), "{system:?}");
        arrays_of::<CueingFmu>();
    }
}
