//! Composed models: an FMU made of other models (its parts), whose variables are the parts'
//! own declarations, so nothing a part declares is declared again.
//!
//! A composed model `M` holds each part `P` as a field and says how to reach it
//! ([`PartOf`]). Its variable table is built once from the parts' tables:
//! - every variable of every part appears once, under its own name, with its own
//!   description, unit and limits, read and written through the part's own getter and setter;
//! - a part's input that the composed model feeds itself is hidden; [`Composition::builder`]
//!   connects it by name to the output of another part with the same name, type and unit (the
//!   SPEC's "same name, same unit, same meaning on both sides");
//! - a parameter declared by several parts with the same type, unit, variability and default
//!   (the nominal geometry both plant and controller use) appears once and writes every part;
//! - any other clash of names is a bug in the composition, reported when the table is built.
//!
//! The table is a constant that Rust cannot write as one (it is computed from other tables),
//! so each composed model builds it lazily, once per process, and never changes it.

use std::any::TypeId;

use super::model::EnumerationType;
use super::{Causality, FmuModel, Getter, Setter, Variability, Variable, VariableKind};

/// How a composed model reaches its part `P`. Each part type appears once in a model.
pub trait PartOf<P: FmuModel> {
    fn part(&self) -> &P;
    fn part_mut(&mut self) -> &mut P;
}

/// A composed model: its table, computed once (see the module's documentation).
pub trait Composed: FmuModel {
    fn composition() -> &'static Composition<Self>;
}

/// The variable table of a composed model `M`, and the connections between its parts.
pub struct Composition<M> {
    variables: Box<[Variable<M>]>,
    enumeration_types: Box<[EnumerationType]>,
    /// For each shared parameter, the setters of every part that declares it, by type.
    shared_real: Vec<Vec<Setter<M, f64>>>,
    shared_integer: Vec<Vec<Setter<M, i32>>>,
    shared_boolean: Vec<Vec<Setter<M, bool>>>,
    /// Each shared parameter's name and the lifted getter of every part that declares it.
    shared_values: Vec<(&'static str, Vec<SharedValue<M>>)>,
    /// The connections, grouped by the part they feed (its type).
    connections: Vec<(TypeId, Box<[Connection<M>]>)>,
}

/// A shared parameter's value in one part, read as bits so that any type compares.
enum SharedValue<M> {
    Real(Getter<M, f64>),
    Integer(Getter<M, i32>),
    Boolean(Getter<M, bool>),
}

impl<M> SharedValue<M> {
    fn of(kind: &VariableKind<M>) -> Self {
        match *kind {
            VariableKind::Real { get, .. } => SharedValue::Real(get),
            VariableKind::Integer { get, .. } | VariableKind::Enumeration { get, .. } => {
                SharedValue::Integer(get)
            }
            VariableKind::Boolean { get, .. } => SharedValue::Boolean(get),
        }
    }

    fn bits(&self, model: &M) -> u64 {
        match self {
            SharedValue::Real(get) => get.read(model).to_bits(),
            SharedValue::Integer(get) => get.read(model) as u32 as u64,
            SharedValue::Boolean(get) => u64::from(get.read(model)),
        }
    }
}

/// A hidden input fed from another part's output of the same name: `from` read, `to`
/// written, before the receiving part steps.
pub struct Connection<M> {
    pub name: &'static str,
    to_type: TypeId,
    pub from_part: &'static str,
    pub to_part: &'static str,
    pub from: Getter<M, f64>,
    pub to: Setter<M, f64>,
}

impl<M> Composition<M> {
    pub fn builder() -> Builder<M> {
        Builder {
            entries: Vec::new(),
            hidden: Vec::new(),
        }
    }

    pub fn variables(&self) -> &[Variable<M>] {
        &self.variables
    }

    pub fn enumeration_types(&self) -> &[EnumerationType] {
        &self.enumeration_types
    }

    /// Checks that every shared parameter holds one value in all its parts, as its setter
    /// leaves it: a model decoded from serialized bytes may not.
    pub fn check_shared(&self, model: &M) -> Result<(), String> {
        for (name, values) in &self.shared_values {
            let first = values[0].bits(model);
            if values.iter().any(|value| value.bits(model) != first) {
                return Err(format!(
                    "the shared parameter {name} differs between the parts"
                ));
            }
        }
        Ok(())
    }

    /// The connections into part `P`, in the order of its inputs.
    #[inline]
    pub fn connections_into<P: FmuModel>(&self) -> &[Connection<M>] {
        let part = TypeId::of::<P>();
        self.connections
            .iter()
            .find(|(of, _)| *of == part)
            .map_or(&[], |(_, connections)| connections)
    }

    /// Every connection, for tests and documentation.
    pub fn connections(&self) -> impl Iterator<Item = &Connection<M>> {
        self.connections.iter().flat_map(|(_, c)| c.iter())
    }
}

/// Copies each connection's value from its output to its input.
#[inline]
pub fn feed<M>(model: &mut M, connections: &[Connection<M>]) {
    for connection in connections {
        let value = connection.from.read(model);
        connection.to.write(model, value);
    }
}

/// One variable of one part, lifted onto `M`, with what the merge rules need to know.
struct Entry<M> {
    part: &'static str,
    part_type: TypeId,
    variable: Variable<M>,
    /// The part's setter, lifted: the one a shared parameter's group writes.
    lifted_setter: LiftedSetter<M>,
    /// The start value as text, so that a shared parameter's defaults can be compared.
    default: String,
    /// Whether the part's own default model reads the value (the Real value, for connections).
    real_getter: Option<Getter<M, f64>>,
}

enum LiftedSetter<M> {
    Real(Setter<M, f64>),
    Integer(Setter<M, i32>),
    Boolean(Setter<M, bool>),
    None,
}

/// Collects the parts of a composed model, in the order their variables are listed.
pub struct Builder<M> {
    entries: Vec<Entry<M>>,
    /// `(part, input name)` of the inputs the composed model feeds itself.
    hidden: Vec<(&'static str, &'static str)>,
}

impl<M: Composed> Builder<M> {
    /// Adds part `P`. `fed_inputs` are its inputs that the composed model connects to other
    /// parts' outputs of the same name; they are not variables of the composed model.
    pub fn part<P: FmuModel>(mut self, fed_inputs: &[&'static str]) -> Self
    where
        M: PartOf<P>,
    {
        let defaults = P::new_default();
        for name in fed_inputs {
            let found = P::variables()
                .iter()
                .any(|v| v.name == *name && v.causality == Causality::Input);
            assert!(
                found,
                "{}: {name} is not an input of the part",
                P::MODEL_IDENTIFIER
            );
            self.hidden.push((P::MODEL_IDENTIFIER, name));
        }
        for (vr, variable) in P::variables().iter().enumerate() {
            self.entries
                .push(lift::<M, P>(variable, vr, &defaults, P::MODEL_IDENTIFIER));
        }
        self
    }

    /// The table; panics on a composition that breaks the rules of the module's
    /// documentation (a programming error, caught by the composed model's tests).
    pub fn build(self, enumeration_types: &[&'static [EnumerationType]]) -> Composition<M> {
        let Builder { entries, hidden } = self;
        let is_hidden = |entry: &Entry<M>| {
            hidden
                .iter()
                .any(|&(part, name)| part == entry.part && name == entry.variable.name)
        };
        let mut connections = Vec::new();
        for entry in entries.iter().filter(|e| is_hidden(e)) {
            let source = entries
                .iter()
                .find(|e| {
                    e.part != entry.part
                        && e.variable.name == entry.variable.name
                        && e.variable.causality == Causality::Output
                })
                .unwrap_or_else(|| {
                    panic!(
                        "{}: no other part has an output {} to feed it",
                        entry.part, entry.variable.name
                    )
                });
            assert_eq!(
                unit_of(&source.variable),
                unit_of(&entry.variable),
                "{} from {} to {}: the units differ",
                entry.variable.name,
                source.part,
                entry.part
            );
            let (Some(from), LiftedSetter::Real(to)) = (source.real_getter, &entry.lifted_setter)
            else {
                panic!("{}: only Real inputs can be fed", entry.variable.name);
            };
            connections.push(Connection {
                name: entry.variable.name,
                to_type: entry.part_type,
                from_part: source.part,
                to_part: entry.part,
                from,
                to: *to,
            });
        }

        let mut composition = Composition {
            variables: Box::new([]),
            enumeration_types: enumeration_types
                .iter()
                .flat_map(|types| types.iter().copied())
                .collect(),
            shared_real: Vec::new(),
            shared_integer: Vec::new(),
            shared_boolean: Vec::new(),
            shared_values: Vec::new(),
            connections: group_by_receiver(connections),
        };
        let mut variables: Vec<Variable<M>> = Vec::new();
        let mut origins: Vec<&Entry<M>> = Vec::new();
        let mut groups: Vec<Option<usize>> = Vec::new();
        for entry in entries.iter().filter(|e| !is_hidden(e)) {
            let Some(position) = variables.iter().position(|v| v.name == entry.variable.name)
            else {
                variables.push(entry.variable.clone());
                origins.push(entry);
                groups.push(None);
                continue;
            };
            let first = origins[position];
            check_shareable(first, entry);
            let name = entry.variable.name;
            match composition
                .shared_values
                .iter_mut()
                .find(|(n, _)| *n == name)
            {
                Some((_, values)) => values.push(SharedValue::of(&entry.variable.kind)),
                None => composition.shared_values.push((
                    name,
                    vec![
                        SharedValue::of(&first.variable.kind),
                        SharedValue::of(&entry.variable.kind),
                    ],
                )),
            }
            share(
                &mut composition,
                &mut variables[position],
                first,
                entry,
                &mut groups[position],
            );
        }
        composition.variables = variables.into_boxed_slice();
        composition
    }
}

fn group_by_receiver<M>(connections: Vec<Connection<M>>) -> Vec<(TypeId, Box<[Connection<M>]>)> {
    let mut groups: Vec<(TypeId, Vec<Connection<M>>)> = Vec::new();
    for connection in connections {
        match groups.iter_mut().find(|(of, _)| *of == connection.to_type) {
            Some((_, group)) => group.push(connection),
            None => groups.push((connection.to_type, vec![connection])),
        }
    }
    groups
        .into_iter()
        .map(|(part, group)| (part, group.into_boxed_slice()))
        .collect()
}

/// Panics unless `first` and `other` may be one shared parameter.
fn check_shareable<M>(first: &Entry<M>, other: &Entry<M>) {
    let name = other.variable.name;
    let (a, b) = (&first.variable, &other.variable);
    assert!(
        a.causality == Causality::Parameter && b.causality == Causality::Parameter,
        "{name} is declared by {} and {}, and is not a parameter of both",
        first.part,
        other.part
    );
    assert!(
        a.variability == b.variability && type_of(a) == type_of(b) && unit_of(a) == unit_of(b),
        "parameter {name} of {} and {} differs in variability, type or unit",
        first.part,
        other.part
    );
    assert_eq!(
        first.default, other.default,
        "parameter {name} has different defaults in {} and {}",
        first.part, other.part
    );
    assert!(
        a.variability != Variability::Tunable,
        "tunable parameter {name} cannot be shared: the parts would be told one by one"
    );
}

/// Makes `variable` (first declared by `first`) write `other`'s part too.
fn share<M: Composed>(
    composition: &mut Composition<M>,
    variable: &mut Variable<M>,
    first: &Entry<M>,
    other: &Entry<M>,
    group: &mut Option<usize>,
) {
    let name = variable.name;
    match (
        &mut variable.kind,
        &first.lifted_setter,
        &other.lifted_setter,
    ) {
        (VariableKind::Real { set, .. }, LiftedSetter::Real(a), LiftedSetter::Real(b)) => {
            add_to_group(
                &mut composition.shared_real,
                set,
                *a,
                *b,
                write_shared_real::<M>,
                group,
            )
        }
        (VariableKind::Integer { set, .. }, LiftedSetter::Integer(a), LiftedSetter::Integer(b))
        | (
            VariableKind::Enumeration { set, .. },
            LiftedSetter::Integer(a),
            LiftedSetter::Integer(b),
        ) => add_to_group(
            &mut composition.shared_integer,
            set,
            *a,
            *b,
            write_shared_integer::<M>,
            group,
        ),
        (VariableKind::Boolean { set, .. }, LiftedSetter::Boolean(a), LiftedSetter::Boolean(b)) => {
            add_to_group(
                &mut composition.shared_boolean,
                set,
                *a,
                *b,
                write_shared_boolean::<M>,
                group,
            )
        }
        _ => panic!("parameter {name} cannot be shared: it has no setter in every part"),
    }
}

/// Adds `other` to the variable's `group` of setters, creating it (with `first`) on the
/// variable's first share and making `set` write the group.
fn add_to_group<M, T>(
    groups: &mut Vec<Vec<Setter<M, T>>>,
    set: &mut Option<Setter<M, T>>,
    first: Setter<M, T>,
    other: Setter<M, T>,
    write_group: fn(&mut M, usize, T),
    group: &mut Option<usize>,
) {
    match group {
        Some(index) => groups[*index].push(other),
        None => {
            groups.push(vec![first, other]);
            *group = Some(groups.len() - 1);
            *set = Some(Setter::Indexed(write_group, groups.len() - 1));
        }
    }
}

fn write_shared_real<M: Composed>(model: &mut M, group: usize, value: f64) {
    for set in &M::composition().shared_real[group] {
        set.write(model, value);
    }
}

fn write_shared_integer<M: Composed>(model: &mut M, group: usize, value: i32) {
    for set in &M::composition().shared_integer[group] {
        set.write(model, value);
    }
}

fn write_shared_boolean<M: Composed>(model: &mut M, group: usize, value: bool) {
    for set in &M::composition().shared_boolean[group] {
        set.write(model, value);
    }
}

/// Variable `vr` of part `P`, read and written on `M` through `P`'s declaration.
fn lift<M: PartOf<P>, P: FmuModel>(
    variable: &Variable<P>,
    vr: usize,
    defaults: &P,
    part: &'static str,
) -> Entry<M> {
    let (kind, lifted_setter, default, real_getter) = match &variable.kind {
        VariableKind::Real {
            unit,
            display_unit,
            min,
            max,
            min_exclusive,
            get: _,
            set,
            slot,
        } => {
            // A value the part keeps in a slot is read and written there directly: the
            // connections feed the controller's measurements this way every sample.
            let (get, set) = match slot {
                Some(slot) => (
                    Getter::Indexed(read_slot::<M, P>, *slot),
                    set.map(|_| Setter::Indexed(write_slot::<M, P>, *slot)),
                ),
                None => (
                    Getter::Indexed(read_real::<M, P>, vr),
                    set.map(|_| Setter::Indexed(write_real::<M, P>, vr)),
                ),
            };
            let kind = VariableKind::Real {
                unit: *unit,
                display_unit: *display_unit,
                min: *min,
                max: *max,
                min_exclusive: *min_exclusive,
                get,
                set,
                slot: None,
            };
            let setter = set.map_or(LiftedSetter::None, LiftedSetter::Real);
            (
                kind,
                setter,
                get_default(variable, defaults).to_string(),
                Some(get),
            )
        }
        VariableKind::Integer {
            min,
            max,
            get: own,
            set,
        } => {
            let get = Getter::Indexed(read_integer::<M, P>, vr);
            let set = set.map(|_| Setter::Indexed(write_integer::<M, P>, vr));
            let kind = VariableKind::Integer {
                min: *min,
                max: *max,
                get,
                set,
            };
            let setter = set.map_or(LiftedSetter::None, LiftedSetter::Integer);
            (kind, setter, own.read(defaults).to_string(), None)
        }
        VariableKind::Enumeration {
            type_name,
            get: own,
            set,
        } => {
            let get = Getter::Indexed(read_integer::<M, P>, vr);
            let set = set.map(|_| Setter::Indexed(write_integer::<M, P>, vr));
            let kind = VariableKind::Enumeration {
                type_name,
                get,
                set,
            };
            let setter = set.map_or(LiftedSetter::None, LiftedSetter::Integer);
            (kind, setter, own.read(defaults).to_string(), None)
        }
        VariableKind::Boolean { get: own, set } => {
            let get = Getter::Indexed(read_boolean::<M, P>, vr);
            let set = set.map(|_| Setter::Indexed(write_boolean::<M, P>, vr));
            let setter = set.map_or(LiftedSetter::None, LiftedSetter::Boolean);
            (
                VariableKind::Boolean { get, set },
                setter,
                own.read(defaults).to_string(),
                None,
            )
        }
    };
    Entry {
        part,
        part_type: TypeId::of::<P>(),
        variable: Variable {
            name: variable.name,
            description: variable.description,
            causality: variable.causality,
            variability: variable.variability,
            initial: variable.initial,
            kind,
        },
        lifted_setter,
        default,
        real_getter,
    }
}

/// A lifted getter's value on the part's default model, with bits (so that -0.0 and 0.0,
/// or two NaNs, compare as what they are).
fn get_default<P: FmuModel>(variable: &Variable<P>, defaults: &P) -> u64 {
    match &variable.kind {
        VariableKind::Real { get, .. } => get.read(defaults).to_bits(),
        _ => 0,
    }
}

#[inline]
fn read_slot<M: PartOf<P>, P: FmuModel>(model: &M, slot: usize) -> f64 {
    model
        .part()
        .real_slots()
        .get(slot)
        .copied()
        .unwrap_or_default()
}

#[inline]
fn write_slot<M: PartOf<P>, P: FmuModel>(model: &mut M, slot: usize, value: f64) {
    if let Some(cell) = model.part_mut().real_slots_mut().get_mut(slot) {
        *cell = value;
    }
}

#[inline]
fn read_real<M: PartOf<P>, P: FmuModel>(model: &M, vr: usize) -> f64 {
    match &P::variables()[vr].kind {
        VariableKind::Real { get, .. } => get.read(model.part()),
        _ => 0.0,
    }
}

#[inline]
fn write_real<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: f64) {
    if let VariableKind::Real { set: Some(set), .. } = &P::variables()[vr].kind {
        set.write(model.part_mut(), value);
    }
}

fn read_integer<M: PartOf<P>, P: FmuModel>(model: &M, vr: usize) -> i32 {
    match &P::variables()[vr].kind {
        VariableKind::Integer { get, .. } | VariableKind::Enumeration { get, .. } => {
            get.read(model.part())
        }
        _ => 0,
    }
}

fn write_integer<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: i32) {
    match &P::variables()[vr].kind {
        VariableKind::Integer { set: Some(set), .. }
        | VariableKind::Enumeration { set: Some(set), .. } => set.write(model.part_mut(), value),
        _ => {}
    }
}

fn read_boolean<M: PartOf<P>, P: FmuModel>(model: &M, vr: usize) -> bool {
    match &P::variables()[vr].kind {
        VariableKind::Boolean { get, .. } => get.read(model.part()),
        _ => false,
    }
}

fn write_boolean<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: bool) {
    if let VariableKind::Boolean { set: Some(set), .. } = &P::variables()[vr].kind {
        set.write(model.part_mut(), value);
    }
}

fn type_of<M>(variable: &Variable<M>) -> &'static str {
    match variable.kind {
        VariableKind::Real { .. } => "Real",
        VariableKind::Integer { .. } => "Integer",
        VariableKind::Enumeration { type_name, .. } => type_name,
        VariableKind::Boolean { .. } => "Boolean",
    }
}

fn unit_of<M>(variable: &Variable<M>) -> Option<&'static str> {
    match variable.kind {
        VariableKind::Real { unit, .. } => unit,
        _ => None,
    }
}
