//! A toy with arrays, for FMI 3.0's view of the scalar table: three inputs `u[1..3]` and three
//! outputs `y[1..3]` that FMI 3.0 sees as two arrays, a scalar tunable `gain` and a step
//! counter. Each step integrates `y[i] += gain · u[i] · h`, which a test recomputes by hand.

use pneumatic_platform::fmi::{
    Causality, DefaultExperiment, FmuModel, Getter, Setter, StepLog, StepOutcome, Variability,
    Variable, VariableKind,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArrayToy {
    pub u: [f64; 3],
    pub y: [f64; 3],
    pub gain: f64,
    pub count: i32,
}

/// FMI 3.0 value references: an array's is its first element's table index; `time` takes
/// the first free one.
pub mod vr {
    pub const U: u32 = 0;
    pub const Y: u32 = 3;
    pub const GAIN: u32 = 6;
    pub const COUNT: u32 = 7;
    pub const TIME: u32 = 8;
}

const fn real(
    name: &'static str,
    causality: Causality,
    variability: Variability,
    get: fn(&ArrayToy) -> f64,
    set: Option<fn(&mut ArrayToy, f64)>,
) -> Variable<ArrayToy> {
    Variable {
        name,
        description: "",
        causality,
        variability,
        initial: None,
        kind: VariableKind::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            min_exclusive: false,
            get: Getter::Fn(get),
            set: match set {
                Some(set) => Some(Setter::Fn(set)),
                None => None,
            },
            slot: None,
        },
    }
}

const IN: Causality = Causality::Input;
const OUT: Causality = Causality::Output;
const CONT: Variability = Variability::Continuous;

static VARIABLES: [Variable<ArrayToy>; 8] = [
    real("u[1]", IN, CONT, |m| m.u[0], Some(|m, v| m.u[0] = v)),
    real("u[2]", IN, CONT, |m| m.u[1], Some(|m, v| m.u[1] = v)),
    real("u[3]", IN, CONT, |m| m.u[2], Some(|m, v| m.u[2] = v)),
    real("y[1]", OUT, CONT, |m| m.y[0], None),
    real("y[2]", OUT, CONT, |m| m.y[1], None),
    real("y[3]", OUT, CONT, |m| m.y[2], None),
    real(
        "gain",
        Causality::Parameter,
        Variability::Tunable,
        |m| m.gain,
        Some(|m, v| m.gain = v),
    ),
    Variable {
        name: "count",
        description: "",
        causality: OUT,
        variability: Variability::Discrete,
        initial: None,
        kind: VariableKind::Integer {
            min: None,
            max: None,
            get: Getter::Fn(|m: &ArrayToy| m.count),
            set: None,
        },
    },
];

impl FmuModel for ArrayToy {
    const MODEL_IDENTIFIER: &'static str = "ArrayToy";
    const DESCRIPTION: &'static str = "Three integrators, declared as arrays in FMI 3.0";
    const STATE_VERSION: u32 = 1;
    const VARIABLES: &'static [Variable<ArrayToy>] = &VARIABLES;

    fn new_default() -> ArrayToy {
        ArrayToy {
            u: [0.0; 3],
            y: [0.0; 3],
            gain: 1.0,
            count: 0,
        }
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.01,
        }
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        Ok(())
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn StepLog) -> StepOutcome {
        for i in 0..3 {
            self.y[i] += self.gain * self.u[i] * h;
        }
        self.count += 1;
        StepOutcome::Completed
    }
}
