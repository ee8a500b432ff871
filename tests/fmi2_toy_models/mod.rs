//! Toy models for the modelDescription tests: small, but declaring every kind of variable
//! the generic FMI layer supports. Not physics; `do_step` only moves values around.
#![allow(dead_code)]

use pneumatic_platform::fmi::{
    Causality, DefaultExperiment, EnumerationType, FmuModel, Getter, Initial, Setter, StepLog,
    StepOutcome, Variability, Variable, VariableKind,
};
use serde::{Deserialize, Serialize};

pub const MODE: EnumerationType = EnumerationType {
    name: "Mode",
    description: "How the toy follows its reference",
    items: &[
        ("joint", 1, "joint loops only"),
        ("cascade", 2, "task-space integrator"),
        ("cascade_ff", 3, "feed-forward & integrator <ours>"),
    ],
};

/// A plant-like toy: an input, outputs, parameters of every type, each unit of the table.
/// `toy_plant!(Name, description, default gain)` so tests can compare two models that differ
/// in exactly one declaration.
macro_rules! toy_plant {
    ($name:ident, $description:expr, $gain:expr) => {
        #[derive(Clone, Debug, Serialize, Deserialize)]
        pub struct $name {
            pub u: f64,
            pub q: f64,
            pub roll: f64,
            pub gain: f64,
            pub omega: f64,
            pub mode: i32,
            pub noise: bool,
            pub seed: i32,
            pub steps: i32,
            pub natural_frequency: f64,
            pub speed: f64,
            pub tiny: f64,
            pub accel: f64,
            pub field: f64,
        }

        impl FmuModel for $name {
            const MODEL_IDENTIFIER: &'static str = "ToyPlant";
            const DESCRIPTION: &'static str = $description;
            const STATE_VERSION: u32 = 1;

            fn new_default() -> Self {
                Self {
                    u: 0.0,
                    q: 0.25,
                    roll: 0.0,
                    gain: $gain,
                    omega: 10.0,
                    mode: 2,
                    noise: false,
                    seed: 42,
                    steps: 0,
                    natural_frequency: 0.0,
                    speed: 0.0,
                    tiny: 1e-9,
                    accel: 253.0,
                    field: 0.5,
                }
            }

            const VARIABLES: &'static [Variable<Self>] = &[
                Variable {
                    name: "u[1]",
                    description: "Valve command relative to neutral",
                    causality: Causality::Input,
                    variability: Variability::Continuous,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("V"),
                        display_unit: None,
                        min: Some(-5.0),
                        max: Some(5.0),
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.u),
                        set: Some(Setter::Fn(|m, v| m.u = v)),
                        slot: None,
                    },
                },
                Variable {
                    name: "q[1]",
                    description: "Stroke",
                    causality: Causality::Output,
                    variability: Variability::Continuous,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("m"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.q),
                        set: None,
                        slot: None,
                    },
                },
                Variable {
                    name: "roll",
                    description: "Roll angle \"theta\"",
                    causality: Causality::Output,
                    variability: Variability::Continuous,
                    initial: Some(Initial::Exact),
                    kind: VariableKind::Real {
                        unit: Some("rad"),
                        display_unit: Some("deg"),
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.roll),
                        set: None,
                        slot: None,
                    },
                },
                Variable {
                    name: "gain",
                    description: "Actuator gain",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("m/(V.s3)"),
                        display_unit: None,
                        min: Some(0.0),
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.gain),
                        set: Some(Setter::Fn(|m, v| m.gain = v)),
                        slot: None,
                    },
                },
                Variable {
                    name: "omega",
                    description: "Bandwidth",
                    causality: Causality::Parameter,
                    variability: Variability::Tunable,
                    initial: Some(Initial::Exact),
                    kind: VariableKind::Real {
                        unit: Some("1/s"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.omega),
                        set: Some(Setter::Fn(|m, v| m.omega = v)),
                        slot: None,
                    },
                },
                Variable {
                    name: "mode",
                    description: "Control mode",
                    causality: Causality::Parameter,
                    variability: Variability::Tunable,
                    initial: None,
                    kind: VariableKind::Enumeration {
                        type_name: "Mode",
                        get: Getter::Fn(|m| m.mode),
                        set: Some(Setter::Fn(|m, v| m.mode = v)),
                    },
                },
                Variable {
                    name: "noise",
                    description: "Add sensor noise",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Boolean {
                        get: Getter::Fn(|m| m.noise),
                        set: Some(Setter::Fn(|m, v| m.noise = v)),
                    },
                },
                Variable {
                    name: "seed",
                    description: "Noise seed",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Integer {
                        min: Some(0),
                        max: None,
                        get: Getter::Fn(|m| m.seed),
                        set: Some(Setter::Fn(|m, v| m.seed = v)),
                    },
                },
                Variable {
                    name: "steps",
                    description: "Steps taken",
                    causality: Causality::Output,
                    variability: Variability::Discrete,
                    initial: None,
                    kind: VariableKind::Integer {
                        min: None,
                        max: None,
                        get: Getter::Fn(|m| m.steps),
                        set: None,
                    },
                },
                Variable {
                    name: "natural_frequency",
                    description: "sqrt of the accel coefficient",
                    causality: Causality::CalculatedParameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("1/s"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.natural_frequency),
                        set: None,
                        slot: None,
                    },
                },
                Variable {
                    name: "speed",
                    description: "Piston speed",
                    causality: Causality::Local,
                    variability: Variability::Continuous,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("m/s"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.speed),
                        set: None,
                        slot: None,
                    },
                },
                Variable {
                    name: "tiny",
                    description: "A very small time constant",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("s"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.tiny),
                        set: Some(Setter::Fn(|m, v| m.tiny = v)),
                        slot: None,
                    },
                },
                Variable {
                    name: "accel",
                    description: "Acceleration coefficient",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("1/s2"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.accel),
                        set: Some(Setter::Fn(|m, v| m.accel = v)),
                        slot: None,
                    },
                },
                Variable {
                    name: "field",
                    description: "Field strength",
                    causality: Causality::Parameter,
                    variability: Variability::Fixed,
                    initial: None,
                    kind: VariableKind::Real {
                        unit: Some("V/m"),
                        display_unit: None,
                        min: None,
                        max: None,
                        min_exclusive: false,
                        get: Getter::Fn(|m| m.field),
                        set: Some(Setter::Fn(|m, v| m.field = v)),
                        slot: None,
                    },
                },
            ];

            fn enumeration_types() -> &'static [EnumerationType] {
                &[MODE]
            }

            fn default_experiment() -> DefaultExperiment {
                DefaultExperiment {
                    start_time: 0.0,
                    stop_time: 26.0,
                    step_size: 0.001,
                }
            }

            fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
                self.natural_frequency = self.accel.sqrt();
                Ok(())
            }

            fn tunable_parameters_changed(&mut self) -> Result<(), String> {
                Ok(())
            }

            fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn StepLog) -> StepOutcome {
                self.q += h * self.u;
                self.steps += 1;
                StepOutcome::Completed
            }
        }
    };
}

toy_plant!(ToyPlant, "A toy plant & its <gain>", 0.246);
toy_plant!(ToyPlantRetuned, "A toy plant & its <gain>", 0.5);
toy_plant!(ToyPlantRedescribed, "A toy plant & its gain", 0.246);

/// Declares a toy with the given variables over a plain state (`x`, `n`, `b`), for the
/// combination and error tests.
macro_rules! toy_model {
    ($name:ident, $identifier:expr, [$($variable:expr),* $(,)?]) => {
        toy_model!($name, $identifier, [$($variable),*], &[crate::fmi2_toy_models::MODE]);
    };
    ($name:ident, $identifier:expr, [$($variable:expr),* $(,)?], $types:expr) => {
        #[derive(Clone, Debug, Default, ::serde::Serialize, ::serde::Deserialize)]
        pub struct $name {
            pub x: f64,
            pub n: i32,
            pub b: bool,
        }

        impl ::pneumatic_platform::fmi::FmuModel for $name {
            const MODEL_IDENTIFIER: &'static str = $identifier;
            const DESCRIPTION: &'static str = "toy";
            const STATE_VERSION: u32 = 1;

            fn new_default() -> Self {
                Self { x: 0.5, n: 2, b: true }
            }

            const VARIABLES: &'static [::pneumatic_platform::fmi::Variable<Self>] = &[$($variable),*];

            fn enumeration_types() -> &'static [::pneumatic_platform::fmi::EnumerationType] {
                $types
            }

            fn default_experiment() -> ::pneumatic_platform::fmi::DefaultExperiment {
                ::pneumatic_platform::fmi::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.01 }
            }

            fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
                Ok(())
            }

            fn tunable_parameters_changed(&mut self) -> Result<(), String> {
                Ok(())
            }

            fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn ::pneumatic_platform::fmi::StepLog) -> ::pneumatic_platform::fmi::StepOutcome {
                ::pneumatic_platform::fmi::StepOutcome::Completed
            }
        }
    };
}

/// A Real variable of the plain toy state.
macro_rules! real {
    ($name:expr, $causality:ident, $variability:ident, $initial:expr) => {
        real!(
            $name,
            $causality,
            $variability,
            $initial,
            None,
            None,
            None,
            None
        )
    };
    ($name:expr, $causality:ident, $variability:ident, $initial:expr,
     $unit:expr, $display:expr, $min:expr, $max:expr) => {
        ::pneumatic_platform::fmi::Variable {
            name: $name,
            description: "",
            causality: ::pneumatic_platform::fmi::Causality::$causality,
            variability: ::pneumatic_platform::fmi::Variability::$variability,
            initial: $initial,
            kind: ::pneumatic_platform::fmi::VariableKind::Real {
                unit: $unit,
                display_unit: $display,
                min: $min,
                max: $max,
                min_exclusive: false,
                get: Getter::Fn(|m| m.x),
                set: Some(Setter::Fn(|m, v| m.x = v)),
                slot: None,
            },
        }
    };
}

// Every other legal combination the plant does not use, including the independent variable.
toy_model!(
    ToyCombinations,
    "ToyCombinations",
    [
        real!(
            "time",
            Independent,
            Continuous,
            None,
            Some("s"),
            None,
            None,
            None
        ),
        real!("c", Output, Constant, None),
        real!("local_fixed", Local, Fixed, Some(Initial::Approx)),
        real!("local_tunable", Local, Tunable, None),
        real!("local_constant", Local, Constant, Some(Initial::Exact)),
        real!(
            "derived",
            CalculatedParameter,
            Tunable,
            Some(Initial::Approx)
        ),
        real!("guess", Output, Continuous, Some(Initial::Approx)),
        real!("held", Output, Discrete, Some(Initial::Exact)),
        real!("sampled_input", Input, Discrete, None),
        Variable {
            name: "count_in",
            description: "",
            causality: Causality::Input,
            variability: Variability::Discrete,
            initial: None,
            kind: VariableKind::Integer {
                min: Some(-3),
                max: Some(3),
                get: Getter::Fn(|m| m.n),
                set: Some(Setter::Fn(|m, v| m.n = v)),
            },
        },
        Variable {
            name: "enable",
            description: "",
            causality: Causality::Input,
            variability: Variability::Discrete,
            initial: None,
            kind: VariableKind::Boolean {
                get: Getter::Fn(|m| m.b),
                set: Some(Setter::Fn(|m, v| m.b = v)),
            },
        },
        Variable {
            name: "mode_in",
            description: "",
            causality: Causality::Input,
            variability: Variability::Discrete,
            initial: None,
            kind: VariableKind::Enumeration {
                type_name: "Mode",
                get: Getter::Fn(|m| m.n),
                set: Some(Setter::Fn(|m, v| m.n = v)),
            },
        },
        Variable {
            name: "flag",
            description: "",
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Exact),
            kind: VariableKind::Boolean {
                get: Getter::Fn(|m| m.b),
                set: None,
            },
        },
        Variable {
            name: "a.b[1,2].'odd name'",
            description: "",
            causality: Causality::Local,
            variability: Variability::Discrete,
            initial: None,
            kind: VariableKind::Integer {
                min: None,
                max: None,
                get: Getter::Fn(|m| m.n),
                set: None,
            },
        },
    ]
);

// A model without units, enumerations or outputs: the optional elements must disappear.
toy_model!(
    ToyMinimal,
    "ToyMinimal",
    [real!("k", Parameter, Fixed, None)],
    &[]
);
