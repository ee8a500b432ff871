//! The units the FMI layer knows, with their SI base-unit exponents.
//!
//! A variable names its unit by string; this table is the one place that says what the string
//! means, so an importing tool can convert and check units across FMUs. A name missing here is
//! a declaration error, not something to guess: add the unit to [`UNITS`] and the XML follows.

use std::f64::consts::PI;

/// Exponents of the SI base units (and of `rad`, which FMI 2.0 lists separately).
///
/// `unit value = factor · base value + offset` is FMI's definition; every unit here is coherent
/// SI, so factor is 1 and offset 0 and neither is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

/// A unit a tool may show instead of the variable's unit:
/// `display value = factor · value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// One entry of the unit table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDefinition {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display_units: &'static [DisplayUnit],
}

const NO_BASE: BaseUnit = BaseUnit {
    kg: 0,
    m: 0,
    s: 0,
    a: 0,
    k: 0,
    mol: 0,
    cd: 0,
    rad: 0,
};

/// Degrees: `deg = 180/π · rad`.
const DEGREE: DisplayUnit = DisplayUnit {
    name: "deg",
    factor: 180.0 / PI,
    offset: 0.0,
};

/// Degrees per second (and per second squared), for angular rates.
const DEGREE_PER_SECOND: DisplayUnit = DisplayUnit {
    name: "deg/s",
    factor: 180.0 / PI,
    offset: 0.0,
};
const DEGREE_PER_SECOND_SQUARED: DisplayUnit = DisplayUnit {
    name: "deg/s2",
    factor: 180.0 / PI,
    offset: 0.0,
};

/// Every unit a variable may use. Volt is kg·m²·s⁻³·A⁻¹; the actuator gain of the paper's
/// transfer functions (stroke per volt per s³) is `m/(V.s3)` = kg⁻¹·m⁻¹·A.
pub const UNITS: &[UnitDefinition] = &[
    UnitDefinition {
        name: "m",
        base: BaseUnit { m: 1, ..NO_BASE },
        display_units: &[],
    },
    UnitDefinition {
        name: "rad",
        base: BaseUnit { rad: 1, ..NO_BASE },
        display_units: &[DEGREE],
    },
    UnitDefinition {
        name: "s",
        base: BaseUnit { s: 1, ..NO_BASE },
        display_units: &[],
    },
    UnitDefinition {
        name: "V",
        base: BaseUnit {
            kg: 1,
            m: 2,
            s: -3,
            a: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        name: "m/s",
        base: BaseUnit {
            m: 1,
            s: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        name: "m/s2",
        base: BaseUnit {
            m: 1,
            s: -2,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        // Jerk (the limit of cascade_ff's followed heave reference).
        name: "m/s3",
        base: BaseUnit {
            m: 1,
            s: -3,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        // Angular jerk (the limit of cascade_ff's followed roll and pitch references).
        name: "rad/s3",
        base: BaseUnit {
            rad: 1,
            s: -3,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        name: "rad/s",
        base: BaseUnit {
            rad: 1,
            s: -1,
            ..NO_BASE
        },
        display_units: &[DEGREE_PER_SECOND],
    },
    UnitDefinition {
        name: "rad/s2",
        base: BaseUnit {
            rad: 1,
            s: -2,
            ..NO_BASE
        },
        display_units: &[DEGREE_PER_SECOND_SQUARED],
    },
    UnitDefinition {
        name: "1/s",
        base: BaseUnit { s: -1, ..NO_BASE },
        display_units: &[],
    },
    UnitDefinition {
        name: "1/s2",
        base: BaseUnit { s: -2, ..NO_BASE },
        display_units: &[],
    },
    UnitDefinition {
        name: "V/m",
        base: BaseUnit {
            kg: 1,
            m: 1,
            s: -3,
            a: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        // Valve command per set-point speed (the controller's velocity feedforward).
        name: "V.s/m",
        base: BaseUnit {
            kg: 1,
            m: 1,
            s: -2,
            a: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        // Valve command per set-point acceleration (the controller's acceleration feedforward).
        name: "V.s2/m",
        base: BaseUnit {
            kg: 1,
            m: 1,
            s: -1,
            a: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        // Valve command per set-point jerk (the controller's jerk feedforward).
        name: "V.s3/m",
        base: BaseUnit {
            kg: 1,
            m: 1,
            a: -1,
            ..NO_BASE
        },
        display_units: &[],
    },
    UnitDefinition {
        name: "m/(V.s3)",
        base: BaseUnit {
            kg: -1,
            m: -1,
            a: 1,
            ..NO_BASE
        },
        display_units: &[],
    },
];

/// The table entry for a unit name.
pub fn find_unit(name: &str) -> Option<&'static UnitDefinition> {
    UNITS.iter().find(|unit| unit.name == name)
}

impl UnitDefinition {
    /// The display unit of that name defined for this unit.
    pub fn display_unit(&self, name: &str) -> Option<&'static DisplayUnit> {
        self.display_units
            .iter()
            .find(|display| display.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exponent arithmetic, written independently of the table: a product adds exponents.
    fn combine(a: BaseUnit, b: BaseUnit, sign: i32) -> BaseUnit {
        BaseUnit {
            kg: a.kg + sign * b.kg,
            m: a.m + sign * b.m,
            s: a.s + sign * b.s,
            a: a.a + sign * b.a,
            k: a.k + sign * b.k,
            mol: a.mol + sign * b.mol,
            cd: a.cd + sign * b.cd,
            rad: a.rad + sign * b.rad,
        }
    }

    fn base(name: &str) -> BaseUnit {
        find_unit(name)
            .unwrap_or_else(|| panic!("unit {name} missing"))
            .base
    }

    #[test]
    fn unit_names_are_unique_and_display_units_unique_per_unit() {
        for (i, unit) in UNITS.iter().enumerate() {
            assert!(
                UNITS[i + 1..].iter().all(|other| other.name != unit.name),
                "unit {} defined twice",
                unit.name
            );
            for (j, display) in unit.display_units.iter().enumerate() {
                assert!(unit.display_units[j + 1..]
                    .iter()
                    .all(|other| other.name != display.name));
                assert!(display.factor.is_finite() && display.factor != 0.0);
            }
        }
    }

    #[test]
    fn volt_is_watt_per_ampere() {
        // W = kg·m²·s⁻³, V = W/A.
        let watt = BaseUnit {
            kg: 1,
            m: 2,
            s: -3,
            ..NO_BASE
        };
        let ampere = BaseUnit { a: 1, ..NO_BASE };
        assert_eq!(base("V"), combine(watt, ampere, -1));
    }

    #[test]
    fn composite_units_follow_from_their_parts() {
        let s = base("s");
        let m = base("m");
        let v = base("V");
        assert_eq!(base("m/s"), combine(m, s, -1));
        assert_eq!(base("1/s"), combine(NO_BASE, s, -1));
        assert_eq!(base("1/s2"), combine(combine(NO_BASE, s, -1), s, -1));
        assert_eq!(base("V/m"), combine(v, m, -1));
        let s3 = combine(combine(s, s, 1), s, 1);
        assert_eq!(base("m/(V.s3)"), combine(m, combine(v, s3, 1), -1));
    }

    #[test]
    fn a_right_angle_displays_as_ninety_degrees() {
        let degree = find_unit("rad")
            .and_then(|rad| rad.display_unit("deg"))
            .expect("deg defined for rad");
        let shown = degree.factor * (PI / 2.0) + degree.offset;
        assert!((shown - 90.0).abs() < 1e-12, "{shown}");
        assert!(find_unit("m").and_then(|m| m.display_unit("deg")).is_none());
    }
}
