//! Composed models: an FMU made of other models (its parts), whose variables are the parts'
//! own declarations, so nothing a part declares is declared again.
//!
//! A composed model `M` holds each part `P` as a field and says how to reach it
//! ([`PartOf`]). Its variable table is computed from the parts' tables:
//! - every variable of every part appears once, under its own name, with its own
//!   description, unit and limits, read and written through the part's own getter and setter;
//! - a part's input that the composed model feeds itself is hidden; [`Builder::part`]
//!   connects it by name to the output of another part with the same name, type and unit (the
//!   SPEC's "same name, same unit, same meaning on both sides");
//! - a parameter declared by several parts with the same type, unit, variability and default
//!   (the nominal geometry both plant and controller use) appears once and writes every part;
//! - any other clash of names is a bug in the composition.
//!
//! The parts' tables are constants ([`FmuModel::VARIABLES`]), so the composed table is one
//! too: [`Builder`] is a `const fn` pipeline that the composed model evaluates into a `static`
//! at compile time. Nothing is built at run time, so nothing outlives the library when a
//! master unloads it (a table built lazily into a static was never freed: ~20 KB per
//! load/unload cycle), and a composition that breaks the rules above does not compile (the
//! compiler's message names the rule). The one rule a constant cannot check, equal defaults
//! of a shared parameter (they come from the parts' `new_default`), is
//! [`Composition::check_shared`] on the default model, which the composed model's tests run.
//!
//! The layer's hooks besides the step ([`FmuModel::set_resource_directory`],
//! [`FmuModel::keep_instance_constants`], [`FmuModel::tunable_parameters_changed`],
//! [`FmuModel::check_deserialized`], [`FmuModel::check_step_size`]) reach every part by
//! default: [`Builder::part`] lifts each part's hooks onto the composed model ([`PartHooks`]),
//! the composed model names its composition in [`FmuModel::parts`], and the trait's default
//! of each hook then forwards it to every part, in the order of the builder, through the
//! [`Composition`] method of the same name (whose documentation says how the parts' answers
//! combine). A composed model overrides a hook only to add what is its own. A new hook gets
//! a field in [`PartHooks`], a method here and a default in [`FmuModel`] that calls it: no
//! composed model has to be told.

use std::any::TypeId;

use super::model::EnumerationType;
use super::{Causality, FmuModel, Getter, Setter, Variability, Variable, VariableKind};

/// The most parts a composition has, and so the most parts that share one parameter.
pub const MAX_PARTS: usize = 4;
/// The most enumeration types all parts of a composition declare together.
pub const MAX_ENUMERATION_TYPES: usize = 8;

/// How a composed model reaches its part `P`. Each part type appears once in a model.
/// [`part_of!`](crate::part_of) writes it.
pub trait PartOf<P: FmuModel> {
    fn part(&self) -> &P;
    fn part_mut(&mut self) -> &mut P;
}

/// `part_of!(Model, field: Part, ...)`: `Model` reaches each `Part` as its `field`
/// ([`PartOf`]).
#[macro_export]
macro_rules! part_of {
    ($model:ty, $($field:ident: $part:ty),+ $(,)?) => {
        $(
            impl $crate::fmi::compose::PartOf<$part> for $model {
                #[inline]
                fn part(&self) -> &$part {
                    &self.$field
                }
                #[inline]
                fn part_mut(&mut self) -> &mut $part {
                    &mut self.$field
                }
            }
        )+
    };
}

/// A composed model: its table, a constant (see the module's documentation).
pub trait Composed: FmuModel {
    fn composition() -> &'static Composition<Self>;
}

/// The variable table of a composed model `M`, and the connections between its parts: views
/// of the [`Tables`] a [`Builder`] computed at compile time.
pub struct Composition<M: 'static> {
    variables: &'static [Variable<M>],
    enumeration_types: &'static [EnumerationType],
    /// Each shared parameter: its name and every part's getter and setter of it.
    shared: &'static [Shared<M>],
    /// The connections, grouped by the part they feed, in the order of its inputs.
    connections: &'static [Connection<M>],
    /// For each part, the range of `connections` that feeds it.
    receivers: &'static [Receiver],
    /// Each part's hooks, in the order of the builder.
    parts: &'static [PartHooks<M>],
}

/// The [`FmuModel`] hooks of one part, lifted onto the composed model `M` (see the module's
/// documentation): what [`Composition`] forwards to every part.
pub struct PartHooks<M> {
    /// The part's model identifier, which prefixes its messages where the hook's own do not
    /// name a variable of the composed model.
    part: &'static str,
    set_resource_directory: fn(&mut M, &str),
    keep_instance_constants: fn(&mut M, &M) -> Result<(), String>,
    tunable_parameters_changed: fn(&mut M) -> Result<(), String>,
    check_deserialized: fn(&M) -> Result<(), String>,
    check_step_size: fn(&M, f64) -> Result<(), String>,
}

impl<M> PartHooks<M> {
    /// Part `P`'s hooks, reached through `M`'s [`PartOf`].
    const fn of<P: FmuModel>() -> Self
    where
        M: PartOf<P>,
    {
        PartHooks {
            part: P::MODEL_IDENTIFIER,
            set_resource_directory: set_resource_directory_of::<M, P>,
            keep_instance_constants: keep_instance_constants_of::<M, P>,
            tunable_parameters_changed: tunable_parameters_changed_of::<M, P>,
            check_deserialized: check_deserialized_of::<M, P>,
            check_step_size: check_step_size_of::<M, P>,
        }
    }

    const EMPTY: Self = PartHooks {
        part: "",
        set_resource_directory: |_, _| {},
        keep_instance_constants: |_, _| Ok(()),
        tunable_parameters_changed: |_| Ok(()),
        check_deserialized: |_| Ok(()),
        check_step_size: |_, _| Ok(()),
    };
}

fn set_resource_directory_of<M: PartOf<P>, P: FmuModel>(model: &mut M, directory: &str) {
    model.part_mut().set_resource_directory(directory);
}

fn keep_instance_constants_of<M: PartOf<P>, P: FmuModel>(
    model: &mut M,
    replaced: &M,
) -> Result<(), String> {
    model.part_mut().keep_instance_constants(replaced.part())
}

fn tunable_parameters_changed_of<M: PartOf<P>, P: FmuModel>(model: &mut M) -> Result<(), String> {
    model.part_mut().tunable_parameters_changed()
}

fn check_deserialized_of<M: PartOf<P>, P: FmuModel>(model: &M) -> Result<(), String> {
    model.part().check_deserialized()
}

#[inline]
fn check_step_size_of<M: PartOf<P>, P: FmuModel>(model: &M, h: f64) -> Result<(), String> {
    model.part().check_step_size(h)
}

/// The connections into one part: `connections[start..end]`.
#[derive(Clone, Copy)]
pub struct Receiver {
    part_type: TypeId,
    start: usize,
    end: usize,
}

/// One shared parameter: the parts that declare it, each with its getter and setter.
pub struct Shared<M> {
    name: &'static str,
    members: [Member<M>; MAX_PARTS],
    count: usize,
}

/// A shared parameter in one part.
struct Member<M> {
    value: SharedValue<M>,
    set: LiftedSetter<M>,
}

/// A shared parameter's value in one part, read as bits so that any type compares.
enum SharedValue<M> {
    Real(Getter<M, f64>),
    Integer(Getter<M, i32>),
    Boolean(Getter<M, bool>),
}

impl<M> SharedValue<M> {
    const fn of(kind: &VariableKind<M>) -> Self {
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
    pub from_part: &'static str,
    pub to_part: &'static str,
    pub from: Getter<M, f64>,
    pub to: Setter<M, f64>,
}

impl<M> Composition<M> {
    pub const fn variables(&self) -> &'static [Variable<M>] {
        self.variables
    }

    pub const fn enumeration_types(&self) -> &'static [EnumerationType] {
        self.enumeration_types
    }

    /// Checks that every shared parameter holds one value in all its parts, as its setter
    /// leaves it: a model decoded from serialized bytes may not, and the parts' defaults
    /// must (the composed model's tests check its default model).
    pub fn check_shared(&self, model: &M) -> Result<(), String> {
        for shared in self.shared {
            let values = &shared.members[..shared.count];
            let first = values[0].value.bits(model);
            if values
                .iter()
                .any(|member| member.value.bits(model) != first)
            {
                return Err(format!(
                    "the shared parameter {} differs between the parts",
                    shared.name
                ));
            }
        }
        Ok(())
    }

    /// The connections into part `P`, in the order of its inputs.
    #[inline]
    pub fn connections_into<P: FmuModel>(&self) -> &'static [Connection<M>] {
        let part = TypeId::of::<P>();
        self.receivers
            .iter()
            .find(|receiver| receiver.part_type == part)
            .map_or(&[], |receiver| {
                &self.connections[receiver.start..receiver.end]
            })
    }

    /// Every connection, for tests and documentation.
    pub fn connections(&self) -> impl Iterator<Item = &Connection<M>> {
        self.connections.iter()
    }

    /// The parts' model identifiers, in the order of the builder.
    pub fn part_names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.parts.iter().map(|part| part.part)
    }

    /// [`FmuModel::set_resource_directory`]: every part gets the directory, and reads its
    /// own resources there as in its own FMU.
    pub fn set_resource_directory(&self, model: &mut M, directory: &str) {
        for part in self.parts {
            (part.set_resource_directory)(model, directory);
        }
    }

    /// [`FmuModel::keep_instance_constants`]: every part takes over its constants from the
    /// same part of `replaced`, in order; the first error wins, prefixed with its part's
    /// name (the layer then refuses the call and keeps the instance it had, so what the
    /// parts before took over is dropped with the new model).
    pub fn keep_instance_constants(&self, model: &mut M, replaced: &M) -> Result<(), String> {
        for part in self.parts {
            (part.keep_instance_constants)(model, replaced)
                .map_err(|e| format!("{}: {e}", part.part))?;
        }
        Ok(())
    }

    /// [`FmuModel::tunable_parameters_changed`]: every part checks and takes its tunable
    /// parameters, in order; the first error wins, unprefixed (it names the variable, which
    /// is the composed model's under the same name), and the layer then restores the
    /// previous values of all the parts.
    pub fn tunable_parameters_changed(&self, model: &mut M) -> Result<(), String> {
        for part in self.parts {
            (part.tunable_parameters_changed)(model)?;
        }
        Ok(())
    }

    /// [`FmuModel::check_deserialized`]: every part checks its own state, in order (the
    /// first error wins, prefixed with its part's name), then the shared parameters must
    /// hold one value in all parts ([`Composition::check_shared`]).
    pub fn check_deserialized(&self, model: &M) -> Result<(), String> {
        for part in self.parts {
            (part.check_deserialized)(model).map_err(|e| format!("{}: {e}", part.part))?;
        }
        self.check_shared(model)
    }

    /// [`FmuModel::check_step_size`]: a step is allowed only if every part allows it; the
    /// first refusal wins, unprefixed (it states the limit and the parameter that sets it).
    #[inline]
    pub fn check_step_size(&self, model: &M, h: f64) -> Result<(), String> {
        for part in self.parts {
            (part.check_step_size)(model, h)?;
        }
        Ok(())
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
    /// The part's position in the builder.
    part_index: usize,
    /// Whether the composed model feeds this input itself (it is then no variable of `M`).
    hidden: bool,
    variable: Variable<M>,
    /// The part's setter, lifted: the one a shared parameter's group writes.
    lifted_setter: LiftedSetter<M>,
    /// The lifted Real getter, for connections.
    real_getter: Option<Getter<M, f64>>,
}

enum LiftedSetter<M> {
    Real(Setter<M, f64>),
    Integer(Setter<M, i32>),
    Boolean(Setter<M, bool>),
    None,
}

/// Collects the parts of a composed model, in the order their variables are listed, at
/// compile time; `CAP` is at least the number of the parts' variables together.
pub struct Builder<M: 'static, const CAP: usize> {
    entries: [Entry<M>; CAP],
    len: usize,
    parts: [(&'static str, TypeId); MAX_PARTS],
    hooks: [PartHooks<M>; MAX_PARTS],
    n_parts: usize,
    enumeration_types: [EnumerationType; MAX_ENUMERATION_TYPES],
    n_enumeration_types: usize,
}

/// What a [`Builder`] computed, for a `static`; [`Tables::composition`] views it.
pub struct Tables<M: 'static, const CAP: usize> {
    variables: [Variable<M>; CAP],
    n_variables: usize,
    enumeration_types: [EnumerationType; MAX_ENUMERATION_TYPES],
    n_enumeration_types: usize,
    shared: [Shared<M>; CAP],
    n_shared: usize,
    connections: [Connection<M>; CAP],
    n_connections: usize,
    receivers: [Receiver; MAX_PARTS],
    n_receivers: usize,
    hooks: [PartHooks<M>; MAX_PARTS],
    n_parts: usize,
}

impl<M: Composed, const CAP: usize> Default for Builder<M, CAP> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: Composed, const CAP: usize> Builder<M, CAP> {
    pub const fn new() -> Self {
        Builder {
            entries: [const { Entry::EMPTY }; CAP],
            len: 0,
            parts: [("", TypeId::of::<()>()); MAX_PARTS],
            hooks: [const { PartHooks::EMPTY }; MAX_PARTS],
            n_parts: 0,
            enumeration_types: [NO_ENUMERATION_TYPE; MAX_ENUMERATION_TYPES],
            n_enumeration_types: 0,
        }
    }

    /// Adds part `P`. `fed_inputs` are its inputs that the composed model connects to other
    /// parts' outputs of the same name; they are not variables of the composed model.
    pub const fn part<P: FmuModel>(mut self, fed_inputs: &[&'static str]) -> Self
    where
        M: PartOf<P>,
    {
        assert!(
            self.n_parts < MAX_PARTS,
            "composition: more than MAX_PARTS parts"
        );
        let part_index = self.n_parts;
        self.parts[part_index] = (P::MODEL_IDENTIFIER, TypeId::of::<P>());
        self.hooks[part_index] = PartHooks::of::<P>();
        self.n_parts += 1;
        let variables = P::VARIABLES;
        let mut f = 0;
        while f < fed_inputs.len() {
            let mut found = false;
            let mut vr = 0;
            while vr < variables.len() {
                found |= str_eq(variables[vr].name, fed_inputs[f])
                    && matches!(variables[vr].causality, Causality::Input);
                vr += 1;
            }
            assert!(
                found,
                "composition: a fed input is not an input of its part"
            );
            f += 1;
        }
        assert!(
            self.len + variables.len() <= CAP,
            "composition: CAP is less than the parts' variables"
        );
        let mut vr = 0;
        while vr < variables.len() {
            let variable = &variables[vr];
            let mut hidden = false;
            let mut f = 0;
            while f < fed_inputs.len() {
                hidden |= str_eq(variable.name, fed_inputs[f]);
                f += 1;
            }
            self.entries[self.len] =
                lift::<M, P>(variable, vr, P::MODEL_IDENTIFIER, part_index, hidden);
            self.len += 1;
            vr += 1;
        }
        let types = P::ENUMERATION_TYPES;
        assert!(
            self.n_enumeration_types + types.len() <= MAX_ENUMERATION_TYPES,
            "composition: more than MAX_ENUMERATION_TYPES enumeration types"
        );
        let mut t = 0;
        while t < types.len() {
            self.enumeration_types[self.n_enumeration_types] = types[t];
            self.n_enumeration_types += 1;
            t += 1;
        }
        self
    }

    /// The tables; a composition that breaks the rules of the module's documentation does
    /// not compile (a programming error, with the rule as the compiler's message).
    pub const fn build(self) -> Tables<M, CAP> {
        let mut tables = Tables {
            variables: [const { Variable::EMPTY }; CAP],
            n_variables: 0,
            enumeration_types: self.enumeration_types,
            n_enumeration_types: self.n_enumeration_types,
            shared: [const { Shared::EMPTY }; CAP],
            n_shared: 0,
            connections: [const { Connection::EMPTY }; CAP],
            n_connections: 0,
            receivers: [Receiver::EMPTY; MAX_PARTS],
            n_receivers: 0,
            hooks: self.hooks,
            n_parts: self.n_parts,
        };
        self.connect(&mut tables);
        self.merge(&mut tables);
        tables
    }

    /// Each hidden input's connection from the other part's output of the same name,
    /// grouped by the part fed, in the order of its inputs.
    const fn connect(&self, tables: &mut Tables<M, CAP>) {
        let entries = self.entries.split_at(self.len).0;
        let mut part = 0;
        while part < self.n_parts {
            let start = tables.n_connections;
            let mut e = 0;
            while e < entries.len() {
                let entry = &entries[e];
                if entry.part_index == part && entry.hidden {
                    let source = source_of(entries, entry);
                    assert!(
                        opt_str_eq(unit_of(&source.variable), unit_of(&entry.variable)),
                        "composition: a fed input and its output differ in unit"
                    );
                    let (Some(from), LiftedSetter::Real(to)) =
                        (source.real_getter, entry.lifted_setter)
                    else {
                        panic!("composition: only Real inputs can be fed");
                    };
                    tables.connections[tables.n_connections] = Connection {
                        name: entry.variable.name,
                        from_part: source.part,
                        to_part: entry.part,
                        from,
                        to,
                    };
                    tables.n_connections += 1;
                }
                e += 1;
            }
            if tables.n_connections > start {
                tables.receivers[tables.n_receivers] = Receiver {
                    part_type: self.parts[part].1,
                    start,
                    end: tables.n_connections,
                };
                tables.n_receivers += 1;
            }
            part += 1;
        }
    }

    /// The visible entries, each name once; a name declared again makes the first
    /// declaration a shared parameter that writes every part declaring it.
    const fn merge(&self, tables: &mut Tables<M, CAP>) {
        let entries = self.entries.split_at(self.len).0;
        // For each variable of the table, the entry that declared it first and its group.
        let mut origin = [0usize; CAP];
        let mut group = [usize::MAX; CAP];
        let mut e = 0;
        while e < entries.len() {
            let entry = &entries[e];
            e += 1;
            if entry.hidden {
                continue;
            }
            let mut position = 0;
            while position < tables.n_variables
                && !str_eq(tables.variables[position].name, entry.variable.name)
            {
                position += 1;
            }
            if position == tables.n_variables {
                tables.variables[position] = entry.variable;
                origin[position] = e - 1;
                tables.n_variables += 1;
                continue;
            }
            let first = &entries[origin[position]];
            check_shareable(first, entry);
            let member = Member {
                value: SharedValue::of(&entry.variable.kind),
                set: entry.lifted_setter,
            };
            if group[position] == usize::MAX {
                let g = tables.n_shared;
                group[position] = g;
                let mut members = [const { Member::EMPTY }; MAX_PARTS];
                members[0] = Member {
                    value: SharedValue::of(&first.variable.kind),
                    set: first.lifted_setter,
                };
                members[1] = member;
                tables.shared[g] = Shared {
                    name: entry.variable.name,
                    members,
                    count: 2,
                };
                tables.n_shared += 1;
                write_group(&mut tables.variables[position].kind, g);
            } else {
                let shared = &mut tables.shared[group[position]];
                shared.members[shared.count] = member;
                shared.count += 1;
            }
        }
    }
}

impl<M, const CAP: usize> Tables<M, CAP> {
    /// The composition, a view of these tables (for a `static` of its own).
    pub const fn composition(&'static self) -> Composition<M> {
        Composition {
            variables: self.variables.split_at(self.n_variables).0,
            enumeration_types: self.enumeration_types.split_at(self.n_enumeration_types).0,
            shared: self.shared.split_at(self.n_shared).0,
            connections: self.connections.split_at(self.n_connections).0,
            receivers: self.receivers.split_at(self.n_receivers).0,
            parts: self.hooks.split_at(self.n_parts).0,
        }
    }
}

/// The output of another part of the same name that feeds `input`.
const fn source_of<'a, M>(entries: &'a [Entry<M>], input: &Entry<M>) -> &'a Entry<M> {
    let mut s = 0;
    while s < entries.len() {
        let source = &entries[s];
        if source.part_index != input.part_index
            && str_eq(source.variable.name, input.variable.name)
            && matches!(source.variable.causality, Causality::Output)
        {
            return source;
        }
        s += 1;
    }
    panic!("composition: a fed input has no output of the same name in another part")
}

/// Makes the variable's setter write shared parameter group `g` (every part declaring it).
const fn write_group<M: Composed>(kind: &mut VariableKind<M>, g: usize) {
    match kind {
        VariableKind::Real { set, .. } => {
            *set = Some(Setter::Indexed(write_shared_real::<M>, g));
        }
        VariableKind::Integer { set, .. } | VariableKind::Enumeration { set, .. } => {
            *set = Some(Setter::Indexed(write_shared_integer::<M>, g));
        }
        VariableKind::Boolean { set, .. } => {
            *set = Some(Setter::Indexed(write_shared_boolean::<M>, g));
        }
    }
}

/// Panics unless `first` and `other` may be one shared parameter.
const fn check_shareable<M>(first: &Entry<M>, other: &Entry<M>) {
    let (a, b) = (&first.variable, &other.variable);
    assert!(
        matches!(a.causality, Causality::Parameter) && matches!(b.causality, Causality::Parameter),
        "composition: a name is declared by two parts and is not a parameter of both"
    );
    assert!(
        a.variability as u8 == b.variability as u8
            && str_eq(type_of(a), type_of(b))
            && opt_str_eq(unit_of(a), unit_of(b)),
        "composition: a parameter shared by two parts differs in variability, type or unit"
    );
    assert!(
        !matches!(a.variability, Variability::Tunable),
        "composition: a tunable parameter cannot be shared (the parts would be told one by one)"
    );
    assert!(
        matches!(
            (&first.lifted_setter, &other.lifted_setter),
            (LiftedSetter::Real(_), LiftedSetter::Real(_))
                | (LiftedSetter::Integer(_), LiftedSetter::Integer(_))
                | (LiftedSetter::Boolean(_), LiftedSetter::Boolean(_))
        ),
        "composition: a shared parameter has no setter in every part"
    );
}

fn write_shared_real<M: Composed>(model: &mut M, group: usize, value: f64) {
    let shared = &M::composition().shared[group];
    for member in &shared.members[..shared.count] {
        if let LiftedSetter::Real(set) = member.set {
            set.write(model, value);
        }
    }
}

fn write_shared_integer<M: Composed>(model: &mut M, group: usize, value: i32) {
    let shared = &M::composition().shared[group];
    for member in &shared.members[..shared.count] {
        if let LiftedSetter::Integer(set) = member.set {
            set.write(model, value);
        }
    }
}

fn write_shared_boolean<M: Composed>(model: &mut M, group: usize, value: bool) {
    let shared = &M::composition().shared[group];
    for member in &shared.members[..shared.count] {
        if let LiftedSetter::Boolean(set) = member.set {
            set.write(model, value);
        }
    }
}

/// Variable `vr` of part `P`, read and written on `M` through `P`'s declaration.
const fn lift<M: PartOf<P>, P: FmuModel>(
    variable: &Variable<P>,
    vr: usize,
    part: &'static str,
    part_index: usize,
    hidden: bool,
) -> Entry<M> {
    let (kind, lifted_setter, real_getter) = match variable.kind {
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
                    Getter::Indexed(read_slot::<M, P>, slot),
                    match set {
                        Some(_) => Some(Setter::Indexed(write_slot::<M, P>, slot)),
                        None => None,
                    },
                ),
                None => (
                    Getter::Indexed(read_real::<M, P>, vr),
                    match set {
                        Some(_) => Some(Setter::Indexed(write_real::<M, P>, vr)),
                        None => None,
                    },
                ),
            };
            let kind = VariableKind::Real {
                unit,
                display_unit,
                min,
                max,
                min_exclusive,
                get,
                set,
                slot: None,
            };
            let setter = match set {
                Some(set) => LiftedSetter::Real(set),
                None => LiftedSetter::None,
            };
            (kind, setter, Some(get))
        }
        VariableKind::Integer { min, max, set, .. } => {
            let get = Getter::Indexed(read_integer::<M, P>, vr);
            let set = match set {
                Some(_) => Some(Setter::Indexed(write_integer::<M, P>, vr)),
                None => None,
            };
            let setter = match set {
                Some(set) => LiftedSetter::Integer(set),
                None => LiftedSetter::None,
            };
            (VariableKind::Integer { min, max, get, set }, setter, None)
        }
        VariableKind::Enumeration { type_name, set, .. } => {
            let get = Getter::Indexed(read_integer::<M, P>, vr);
            let set = match set {
                Some(_) => Some(Setter::Indexed(write_integer::<M, P>, vr)),
                None => None,
            };
            let setter = match set {
                Some(set) => LiftedSetter::Integer(set),
                None => LiftedSetter::None,
            };
            (
                VariableKind::Enumeration {
                    type_name,
                    get,
                    set,
                },
                setter,
                None,
            )
        }
        VariableKind::Boolean { set, .. } => {
            let get = Getter::Indexed(read_boolean::<M, P>, vr);
            let set = match set {
                Some(_) => Some(Setter::Indexed(write_boolean::<M, P>, vr)),
                None => None,
            };
            let setter = match set {
                Some(set) => LiftedSetter::Boolean(set),
                None => LiftedSetter::None,
            };
            (VariableKind::Boolean { get, set }, setter, None)
        }
    };
    Entry {
        part,
        part_index,
        hidden,
        variable: Variable {
            name: variable.name,
            description: variable.description,
            causality: variable.causality,
            variability: variable.variability,
            initial: variable.initial,
            kind,
        },
        lifted_setter,
        real_getter,
    }
}

const fn type_of<M>(variable: &Variable<M>) -> &'static str {
    match variable.kind {
        VariableKind::Real { .. } => "Real",
        VariableKind::Integer { .. } => "Integer",
        VariableKind::Enumeration { type_name, .. } => type_name,
        VariableKind::Boolean { .. } => "Boolean",
    }
}

const fn unit_of<M>(variable: &Variable<M>) -> Option<&'static str> {
    match variable.kind {
        VariableKind::Real { unit, .. } => unit,
        _ => None,
    }
}

/// `a == b`, for a `const fn`.
const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

const fn opt_str_eq(a: Option<&str>, b: Option<&str>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => str_eq(a, b),
        (None, None) => true,
        _ => false,
    }
}

// The placeholders that fill the fixed-size arrays beyond their lengths (never read).
fn no_real<M>(_: &M) -> f64 {
    0.0
}

fn no_write<M>(_: &mut M, _: f64) {}

const NO_ENUMERATION_TYPE: EnumerationType = EnumerationType {
    name: "",
    description: "",
    items: &[],
};

impl<M> Variable<M> {
    const EMPTY: Self = Variable {
        name: "",
        description: "",
        causality: Causality::Local,
        variability: Variability::Constant,
        initial: None,
        kind: VariableKind::Boolean {
            get: Getter::Fn(no_boolean::<M>),
            set: None,
        },
    };
}

fn no_boolean<M>(_: &M) -> bool {
    false
}

impl<M> Entry<M> {
    const EMPTY: Self = Entry {
        part: "",
        part_index: usize::MAX,
        hidden: false,
        variable: Variable::EMPTY,
        lifted_setter: LiftedSetter::None,
        real_getter: None,
    };
}

impl<M> Member<M> {
    const EMPTY: Self = Member {
        value: SharedValue::Boolean(Getter::Fn(no_boolean::<M>)),
        set: LiftedSetter::None,
    };
}

impl<M> Shared<M> {
    const EMPTY: Self = Shared {
        name: "",
        members: [const { Member::EMPTY }; MAX_PARTS],
        count: 0,
    };
}

impl<M> Connection<M> {
    const EMPTY: Self = Connection {
        name: "",
        from_part: "",
        to_part: "",
        from: Getter::Fn(no_real::<M>),
        to: Setter::Fn(no_write::<M>),
    };
}

impl Receiver {
    const EMPTY: Self = Receiver {
        part_type: TypeId::of::<()>(),
        start: 0,
        end: 0,
    };
}

// Copy by hand: a derive would require `M: Copy`, yet only accessors of `M` are copied.
impl<M> Clone for Entry<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Entry<M> {}
impl<M> Clone for LiftedSetter<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for LiftedSetter<M> {}
impl<M> Clone for SharedValue<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for SharedValue<M> {}
impl<M> Clone for Member<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Member<M> {}
impl<M> Clone for PartHooks<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for PartHooks<M> {}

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
    match &P::VARIABLES[vr].kind {
        VariableKind::Real { get, .. } => get.read(model.part()),
        _ => 0.0,
    }
}

#[inline]
fn write_real<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: f64) {
    if let VariableKind::Real { set: Some(set), .. } = &P::VARIABLES[vr].kind {
        set.write(model.part_mut(), value);
    }
}

fn read_integer<M: PartOf<P>, P: FmuModel>(model: &M, vr: usize) -> i32 {
    match &P::VARIABLES[vr].kind {
        VariableKind::Integer { get, .. } | VariableKind::Enumeration { get, .. } => {
            get.read(model.part())
        }
        _ => 0,
    }
}

fn write_integer<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: i32) {
    match &P::VARIABLES[vr].kind {
        VariableKind::Integer { set: Some(set), .. }
        | VariableKind::Enumeration { set: Some(set), .. } => set.write(model.part_mut(), value),
        _ => {}
    }
}

fn read_boolean<M: PartOf<P>, P: FmuModel>(model: &M, vr: usize) -> bool {
    match &P::VARIABLES[vr].kind {
        VariableKind::Boolean { get, .. } => get.read(model.part()),
        _ => false,
    }
}

fn write_boolean<M: PartOf<P>, P: FmuModel>(model: &mut M, vr: usize, value: bool) {
    if let VariableKind::Boolean { set: Some(set), .. } = &P::VARIABLES[vr].kind {
        set.write(model.part_mut(), value);
    }
}
