//! Every range an FMU enforces on a single Real parameter is declared as `min`/`max` in its
//! modelDescription.xml: a value the model refuses on its own, naming that parameter, lies
//! outside the declared `[min, max]`, and a value at a declared bound is accepted (with the
//! other parameters at their defaults). So a validation added to a model without declaring
//! its range fails here, and so does a declared bound the model does not keep.
//!
//! Two kinds of refusal may fall inside the declared range, both stated on the
//! documentation page: at exactly `min` where the declaration says the bound is strict
//! (`min_exclusive`: FMI 2.0 bounds are inclusive, so `> 0` is declared `min="0"`; the
//! model must then refuse `min` itself, and take it when the bound is not strict), and a
//! rule that involves other parameters (`home_stroke <= stroke`), which the model lists in
//! [`FmuModel::parameter_rules`] with the text of its refusal. A refusal is
//! excused as a rule's only when its message is that rule's, so a parameter with a rule
//! still needs its own range declared.

use pneumatic_platform::fmi::{Causality, FmuModel, ParameterRule, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

/// Values tried on every Real parameter, besides those around its declared bounds: the
/// validations a model grows are sign, zero, tiny and huge checks.
const PROBES: [f64; 11] = [
    -1e6, -10.0, -1.0, -1e-9, 0.0, 1e-9, 0.5, 1.0, 10.0, 1e3, 1e6,
];

/// The model's refusal of `value` for `name`, if it names that parameter: its requirement
/// (the message after `invalid parameter NAME = VALUE: `).
fn refusal<M: FmuModel>(vr: usize, value: f64) -> Option<String> {
    let variable = &M::variables()[vr];
    let VariableKind::Real { set: Some(set), .. } = &variable.kind else {
        unreachable!("only settable Reals are probed");
    };
    let mut model = M::new_default();
    set.write(&mut model, value);
    let message = model.initialize(0.0).err()?;
    let prefix = format!("invalid parameter {} = ", variable.name);
    let rest = message.strip_prefix(&prefix)?;
    Some(
        rest.split_once(": ")
            .map_or(rest, |(_, why)| why)
            .to_owned(),
    )
}

/// Values around the declared bounds: just outside, exactly at, and just inside each.
fn bound_probes(min: Option<f64>, max: Option<f64>) -> Vec<f64> {
    let step = |bound: f64| 1e-3 * bound.abs().max(1.0);
    let mut values = Vec::new();
    if let Some(min) = min {
        values.extend([min - step(min), min - 1.0, min, min + step(min)]);
    }
    if let Some(max) = max {
        values.extend([max + step(max), max + 1.0, max, max - step(max)]);
    }
    values
}

fn every_enforced_range_is_declared<M: FmuModel>() -> usize {
    let rules = M::parameter_rules();
    let mut checked = 0;
    let mut problems = Vec::new();
    for (vr, variable) in M::variables().iter().enumerate() {
        let VariableKind::Real {
            min,
            max,
            min_exclusive,
            set: Some(_),
            ..
        } = variable.kind
        else {
            continue;
        };
        if variable.causality != Causality::Parameter {
            continue;
        }
        let name = variable.name;
        // The refusal of a rule between parameters: its requirement contains the rule's text.
        let rule_refusal = |why: &str| {
            rules
                .iter()
                .filter(|rule| rule.parameter == name)
                .flat_map(|rule| rule.refusals)
                .any(|start| why.contains(start))
        };
        let inside = |v: f64| min.is_none_or(|m| v >= m) && max.is_none_or(|m| v <= m);
        let mut values = PROBES.to_vec();
        values.extend(bound_probes(min, max));
        for value in values {
            checked += 1;
            let Some(why) = refusal::<M>(vr, value) else {
                continue;
            };
            let strict_min = min_exclusive && min == Some(value);
            if inside(value) && !strict_min && !rule_refusal(&why) {
                problems.push(format!(
                    "{name} = {value} is refused ({why}) yet inside the declared \
                     [{min:?}, {max:?}]: declare the range (declare::within) or list the rule \
                     and its refusal in FmuModel::parameter_rules"
                ));
            }
        }
        // A declared bound is a value the model takes, except a strict min, which it refuses.
        if let Some(min) = min {
            match (min_exclusive, refusal::<M>(vr, min)) {
                (true, None) => problems.push(format!(
                    "{name} = {min}: declared strict (> {min}) yet accepted"
                )),
                (false, Some(why)) if !rule_refusal(&why) => problems.push(format!(
                    "{name} = {min}, the declared min (not strict), is refused: {why}"
                )),
                _ => {}
            }
        }
        if let Some(max) = max {
            if let Some(why) = refusal::<M>(vr, max).filter(|why| !rule_refusal(why)) {
                problems.push(format!(
                    "{name} = {max}, the declared max, is refused: {why}"
                ));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{}:\n{}",
        M::MODEL_IDENTIFIER,
        problems.join("\n")
    );
    checked
}

/// Every rule names a declared parameter, so none is stale after a rename.
fn every_rule_names_a_parameter<M: FmuModel>() {
    for ParameterRule {
        parameter: name,
        text: rule,
        ..
    } in M::parameter_rules()
    {
        assert!(
            M::variables()
                .iter()
                .any(|v| v.name == name && v.causality == Causality::Parameter),
            "{}: the rule for {name} ({rule}) names no parameter",
            M::MODEL_IDENTIFIER
        );
    }
}

#[test]
fn plant_declares_every_range_it_enforces() {
    assert!(every_enforced_range_is_declared::<PlantFmu>() > 100);
    every_rule_names_a_parameter::<PlantFmu>();
}

#[test]
fn controller_declares_every_range_it_enforces() {
    assert!(every_enforced_range_is_declared::<ControllerFmu>() > 100);
    every_rule_names_a_parameter::<ControllerFmu>();
}

#[test]
fn motion_system_declares_every_range_it_enforces() {
    assert!(every_enforced_range_is_declared::<MotionSystemFmu>() > 100);
    every_rule_names_a_parameter::<MotionSystemFmu>();
}

#[test]
fn motion_cueing_declares_every_range_it_enforces() {
    assert!(every_enforced_range_is_declared::<CueingFmu>() > 100);
    every_rule_names_a_parameter::<CueingFmu>();
}

#[test]
fn cueing_chain_declares_every_range_it_enforces() {
    assert!(every_enforced_range_is_declared::<CueingChainFmu>() > 100);
    every_rule_names_a_parameter::<CueingChainFmu>();
}

/// The probe can fail: a parameter whose declared range is dropped (here `payload`, which
/// the plant keeps in [0.5, 2]) is reported.
#[test]
fn an_undeclared_range_is_found() {
    let vr = PlantFmu::variables()
        .iter()
        .position(|v| v.name == "payload")
        .unwrap();
    let VariableKind::Real { min, max, .. } = PlantFmu::variables()[vr].kind else {
        panic!("payload is not a Real");
    };
    assert_eq!((min, max), (Some(0.5), Some(2.0)));
    // As if undeclared: 0 lies inside (-inf, inf), and the plant refuses it naming payload.
    let why = refusal::<PlantFmu>(vr, 0.0).expect("payload = 0 is refused");
    assert!(why.contains("[0.5, 2]"), "{why}");
    assert!(refusal::<PlantFmu>(vr, 2.0).is_none() && refusal::<PlantFmu>(vr, 0.5).is_none());
}

/// A refusal is excused as a rule's only by its message: `T_outer` has a rule (a whole
/// multiple of `T_inner`), yet `T_outer = -1` is refused as out of its own range, which no
/// rule excuses, so dropping `T_outer`'s declared range would be reported.
#[test]
fn a_rule_excuses_only_its_own_refusal() {
    let vr = ControllerFmu::variables()
        .iter()
        .position(|v| v.name == "T_outer")
        .unwrap();
    let rule = ControllerFmu::parameter_rules()
        .into_iter()
        .find(|r| r.parameter == "T_outer")
        .expect("T_outer has a rule");
    let out_of_range = refusal::<ControllerFmu>(vr, -1.0).expect("T_outer = -1 is refused");
    assert!(
        !rule.refusals.iter().any(|s| out_of_range.contains(s)),
        "{out_of_range}"
    );
    // 1.5 ms is no whole multiple of T_inner = 1 ms: the rule's own refusal.
    let not_whole = refusal::<ControllerFmu>(vr, 1.5e-3).expect("T_outer = 1.5 ms is refused");
    assert!(
        rule.refusals.iter().any(|s| not_whole.contains(s)),
        "{not_whole}"
    );
}

/// The rules' refusals are what the models say: each rule with refusals is broken by some
/// probe of its parameter alone with one of them (so a rewording of the model's message is
/// noticed). `home_stroke`'s unreachable home pose needs other radii, which no single probe
/// sets, so one refusal per rule is required.
#[test]
fn every_rule_refusal_is_said_by_its_model() {
    fn check<M: FmuModel>() {
        for rule in M::parameter_rules()
            .iter()
            .filter(|r| !r.refusals.is_empty())
        {
            let vr = M::variables()
                .iter()
                .position(|v| v.name == rule.parameter)
                .unwrap();
            let said = PROBES
                .iter()
                .chain(&[0.3, 0.6, 1.5e-3])
                .filter_map(|&v| refusal::<M>(vr, v))
                .any(|why| rule.refusals.iter().any(|text| why.contains(text)));
            assert!(
                said,
                "{}: no probe of {} is refused with any of {:?}",
                M::MODEL_IDENTIFIER,
                rule.parameter,
                rule.refusals
            );
        }
    }
    check::<PlantFmu>();
    check::<ControllerFmu>();
    check::<CueingFmu>();
    check::<MotionSystemFmu>();
    check::<CueingChainFmu>();
}
