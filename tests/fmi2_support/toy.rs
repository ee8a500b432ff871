//! Toy models for the FMI runtime tests: small enough to predict by hand, with every kind of
//! variable the layer handles and switches for the failure paths.

use pneumatic_platform::fmi::{
    Causality, DefaultExperiment, EnumerationType, FmuModel, Getter, Initial, Setter, StepLog,
    StepOutcome, Variability, Variable, VariableKind,
};
use serde::{Deserialize, Serialize};

/// An integrator `x' = dir·k·u + rate` (when enabled) with a step counter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Toy {
    pub k: f64,
    pub rate: f64,
    pub u: f64,
    pub x: f64,
    pub steps: i32,
    pub mode: i32,
    pub enabled: bool,
    pub offset: f64,
    pub increment: i32,
    pub panic_at_step: i32,
    pub discard_above: f64,
    pub x0: f64,
    pub guess: f64,
    pub initialized_at: f64,
}

pub mod vr {
    pub const K: u32 = 0;
    pub const RATE: u32 = 1;
    pub const U: u32 = 2;
    pub const X: u32 = 3;
    pub const STEPS: u32 = 4;
    pub const MODE: u32 = 5;
    pub const ENABLED: u32 = 6;
    pub const OFFSET: u32 = 7;
    pub const INCREMENT: u32 = 8;
    pub const PANIC_AT_STEP: u32 = 9;
    pub const DISCARD_ABOVE: u32 = 10;
    pub const X0: u32 = 11;
    pub const GUESS: u32 = 12;
    pub const INITIALIZED_AT: u32 = 13;
    /// One past the last variable.
    pub const COUNT: u32 = 14;
}

/// `k` makes `initialize` fail at this value, and panic at [`PANIC_K`].
pub const PANIC_K: f64 = 99.0;

const fn real<M>(
    name: &'static str,
    causality: Causality,
    variability: Variability,
    get: fn(&M) -> f64,
    set: Option<fn(&mut M, f64)>,
) -> Variable<M> {
    bounded_real(name, causality, variability, (None, None), get, set)
}

const fn bounded_real<M>(
    name: &'static str,
    causality: Causality,
    variability: Variability,
    (min, max): (Option<f64>, Option<f64>),
    get: fn(&M) -> f64,
    set: Option<fn(&mut M, f64)>,
) -> Variable<M> {
    Variable {
        name,
        description: "",
        causality,
        variability,
        initial: None,
        kind: VariableKind::Real {
            unit: None,
            display_unit: None,
            min,
            max,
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

static TOY_VARIABLES: [Variable<Toy>; 14] = [
    bounded_real(
        "k",
        Causality::Parameter,
        Variability::Fixed,
        (Some(0.0), Some(100.0)),
        |m| m.k,
        Some(|m, v| m.k = v),
    ),
    real(
        "rate",
        Causality::Parameter,
        Variability::Tunable,
        |m| m.rate,
        Some(|m, v| m.rate = v),
    ),
    real(
        "u",
        Causality::Input,
        Variability::Continuous,
        |m| m.u,
        Some(|m, v| m.u = v),
    ),
    real(
        "x",
        Causality::Output,
        Variability::Continuous,
        |m| m.x,
        None,
    ),
    Variable {
        name: "steps",
        description: "",
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: None,
        kind: VariableKind::Integer {
            min: None,
            max: None,
            get: Getter::Fn(|m: &Toy| m.steps),
            set: None,
        },
    },
    Variable {
        name: "mode",
        description: "",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Enumeration {
            type_name: "Direction",
            get: Getter::Fn(|m: &Toy| m.mode),
            set: Some(Setter::Fn(|m: &mut Toy, v| m.mode = v)),
        },
    },
    Variable {
        name: "enabled",
        description: "",
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
        kind: VariableKind::Boolean {
            get: Getter::Fn(|m: &Toy| m.enabled),
            set: Some(Setter::Fn(|m: &mut Toy, v| m.enabled = v)),
        },
    },
    real(
        "offset",
        Causality::CalculatedParameter,
        Variability::Fixed,
        |m| m.offset,
        None,
    ),
    Variable {
        name: "increment",
        description: "",
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
        kind: VariableKind::Integer {
            min: Some(-10),
            max: Some(10),
            get: Getter::Fn(|m: &Toy| m.increment),
            set: Some(Setter::Fn(|m: &mut Toy, v| m.increment = v)),
        },
    },
    Variable {
        name: "panic_at_step",
        description: "",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        kind: VariableKind::Integer {
            min: None,
            max: None,
            get: Getter::Fn(|m: &Toy| m.panic_at_step),
            set: Some(Setter::Fn(|m: &mut Toy, v| m.panic_at_step = v)),
        },
    },
    real(
        "discard_above",
        Causality::Parameter,
        Variability::Tunable,
        |m| m.discard_above,
        Some(|m, v| m.discard_above = v),
    ),
    real(
        "x0",
        Causality::Parameter,
        Variability::Fixed,
        |m| m.x0,
        Some(|m, v| m.x0 = v),
    ),
    Variable {
        initial: Some(Initial::Approx),
        ..real(
            "guess",
            Causality::Local,
            Variability::Continuous,
            |m| m.guess,
            Some(|m, v| m.guess = v),
        )
    },
    real(
        "initialized_at",
        Causality::Output,
        Variability::Discrete,
        |m| m.initialized_at,
        None,
    ),
];

static DIRECTION: [EnumerationType; 1] = [EnumerationType {
    name: "Direction",
    description: "",
    items: &[("up", 1, ""), ("down", 2, "")],
}];

impl Toy {
    fn derivative(&self) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        let direction = if self.mode == 2 { -1.0 } else { 1.0 };
        direction * self.k * self.u + self.rate
    }
}

impl FmuModel for Toy {
    const MODEL_IDENTIFIER: &'static str = "Toy";
    const DESCRIPTION: &'static str = "A toy integrator";
    const STATE_VERSION: u32 = 1;

    fn new_default() -> Toy {
        Toy {
            k: 1.0,
            rate: 0.5,
            u: 0.0,
            x: 0.0,
            steps: 0,
            mode: 1,
            enabled: true,
            offset: 0.0,
            increment: 1,
            panic_at_step: -1,
            discard_above: 1e9,
            x0: 0.0,
            guess: 0.0,
            initialized_at: -1.0,
        }
    }

    const VARIABLES: &'static [Variable<Toy>] = &TOY_VARIABLES;

    fn enumeration_types() -> &'static [EnumerationType] {
        &DIRECTION
    }

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.01,
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        if self.k == PANIC_K {
            panic!("toy panic in initialize");
        }
        if self.k <= 0.0 {
            return Err(format!("k must be > 0 (k = {})", self.k));
        }
        self.offset = 2.0 * self.k;
        self.x = self.x0;
        self.steps = 0;
        self.initialized_at = start_time;
        Ok(())
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        if self.rate > 10.0 {
            return Err(format!("rate = {} exceeds 10", self.rate));
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        if self.steps == self.panic_at_step {
            panic!("toy panic at step {}", self.steps);
        }
        let next = self.x + h * self.derivative();
        if next > self.discard_above {
            return StepOutcome::Discarded(format!("x would reach {next} > discard_above"));
        }
        self.x = next;
        self.steps += self.increment;
        if self.steps % 5 == 0 {
            log.event(format_args!("step counter reached {}", self.steps));
        }
        if self.u > 5.0 {
            log.warning(format_args!("u = {} is large", self.u));
            return StepOutcome::CompletedWithWarning;
        }
        StepOutcome::Completed
    }
}

/// The same model under another STATE_VERSION (a later build of "Toy").
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ToyV2(pub Toy);

static TOY_V2_VARIABLES: [Variable<ToyV2>; 1] = [real(
    "x",
    Causality::Output,
    Variability::Continuous,
    |m| m.0.x,
    None,
)];

impl FmuModel for ToyV2 {
    const MODEL_IDENTIFIER: &'static str = "Toy";
    const DESCRIPTION: &'static str = "A later version of the toy";
    const STATE_VERSION: u32 = 2;

    fn new_default() -> ToyV2 {
        ToyV2(Toy::new_default())
    }

    const VARIABLES: &'static [Variable<ToyV2>] = &TOY_V2_VARIABLES;

    fn default_experiment() -> DefaultExperiment {
        Toy::default_experiment()
    }

    fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        self.0.initialize(start_time)
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn StepLog) -> StepOutcome {
        self.0.do_step(t, h, log)
    }
}

/// A different model altogether.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Other {
    pub y: f64,
}

static OTHER_VARIABLES: [Variable<Other>; 1] = [real(
    "y",
    Causality::Output,
    Variability::Continuous,
    |m| m.y,
    None,
)];

impl FmuModel for Other {
    const MODEL_IDENTIFIER: &'static str = "Other";
    const DESCRIPTION: &'static str = "Another model";
    const STATE_VERSION: u32 = 1;

    fn new_default() -> Other {
        Other { y: 0.0 }
    }

    const VARIABLES: &'static [Variable<Other>] = &OTHER_VARIABLES;

    fn default_experiment() -> DefaultExperiment {
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        }
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        Ok(())
    }

    fn tunable_parameters_changed(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn StepLog) -> StepOutcome {
        self.y += h;
        StepOutcome::Completed
    }
}
