//! Every settable variable of every adapter is its own storage: set each to a distinct value
//! through its declared setter, and every getter reads back exactly its own value. A
//! copy-paste slip in a table (two entries writing the same field, a getter reading another
//! leg's field) makes two variables share or swap values and fails here. Variables kept in
//! slots must be that same storage when the FMI layer accesses the slot directly.

use pneumatic_platform::fmi::{FmuModel, VariableKind};
use pneumatic_platform::fmus::{
    ControllerFmu, CueingChainFmu, CueingFmu, MotionSystemFmu, PlantFmu,
};

fn each_variable_has_its_own_storage<M: FmuModel>() {
    let mut model = M::new_default();
    let variables = M::variables();
    let mut written = Vec::new();
    for (vr, variable) in variables.iter().enumerate() {
        match &variable.kind {
            VariableKind::Real { set: Some(set), .. } => {
                let value = 1000.0 + vr as f64 + 0.25;
                set.write(&mut model, value);
                written.push((vr, value));
            }
            VariableKind::Integer {
                set: Some(set),
                get,
                min,
                max,
            } => {
                // Inside a declared range (the setter of `mode` ignores other values, which
                // the FMI layer refuses first), else distinct.
                let value = match (min, max) {
                    (Some(min), Some(max)) if get.read(&model) == *max => *min,
                    (Some(_), Some(max)) => *max,
                    _ => 1000 + vr as i32,
                };
                set.write(&mut model, value);
                written.push((vr, f64::from(value)));
            }
            _ => {}
        }
    }
    assert!(
        written.len() > 10,
        "{}: too few settable variables",
        M::MODEL_IDENTIFIER
    );
    for (vr, value) in written {
        let variable = &variables[vr];
        let read = match &variable.kind {
            VariableKind::Real { get, .. } => get.read(&model),
            VariableKind::Integer { get, .. } => f64::from(get.read(&model)),
            _ => unreachable!("only Real and Integer variables were written"),
        };
        assert_eq!(
            read,
            value,
            "{}: {} reads {read}, not the {value} written to it (another entry shares or \
             swaps its field)",
            M::MODEL_IDENTIFIER,
            variable.name
        );
    }
}

/// A variable kept in a slot is read and written by the FMI layer in place, and through its
/// getter and setter elsewhere: both must be the same element, one of the model's own.
fn slots_are_the_variables_storage<M: FmuModel>() {
    let mut model = M::new_default();
    let mut slots = Vec::new();
    for variable in M::variables() {
        let VariableKind::Real {
            get,
            set,
            slot: Some(slot),
            ..
        } = variable.kind
        else {
            continue;
        };
        let name = variable.name;
        assert!(
            slot < model.real_slots().len(),
            "{name}: slot {slot} out of range"
        );
        assert!(!slots.contains(&slot), "{name}: slot {slot} is taken twice");
        slots.push(slot);
        let set = set.unwrap_or_else(|| panic!("{name}: a slot variable without setter"));
        set.write(&mut model, 123.25 + slot as f64);
        assert_eq!(
            model.real_slots()[slot],
            123.25 + slot as f64,
            "{name}: set"
        );
        model.real_slots_mut()[slot] = -7.5;
        assert_eq!(get.read(&model), -7.5, "{name}: get");
    }
    assert_eq!(
        slots.len(),
        model.real_slots().len(),
        "{}: every slot belongs to a variable",
        M::MODEL_IDENTIFIER
    );
}

#[test]
fn slot_variables_read_and_write_their_slot() {
    slots_are_the_variables_storage::<PlantFmu>();
    slots_are_the_variables_storage::<ControllerFmu>();
    slots_are_the_variables_storage::<MotionSystemFmu>();
    slots_are_the_variables_storage::<CueingFmu>();
    slots_are_the_variables_storage::<CueingChainFmu>();
}

#[test]
fn plant_variables_have_their_own_storage() {
    each_variable_has_its_own_storage::<PlantFmu>();
}

#[test]
fn controller_variables_have_their_own_storage() {
    each_variable_has_its_own_storage::<ControllerFmu>();
}

/// The composed table reaches each part's own storage: a slip in the lifting (the wrong
/// part, the wrong index) makes two variables share or swap values.
#[test]
fn motion_system_variables_have_their_own_storage() {
    each_variable_has_its_own_storage::<MotionSystemFmu>();
}

#[test]
fn motion_cueing_variables_have_their_own_storage() {
    each_variable_has_its_own_storage::<CueingFmu>();
    each_variable_has_its_own_storage::<CueingChainFmu>();
}
