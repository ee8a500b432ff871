//! FMI 3.0's view of the variables at run time: its value references (one per scalar or
//! array, [`crate::fmi::shapes`]), its types (Float64, Int32, Int64 for Enumerations, Boolean)
//! and `nValues`, translated into the scalar table the version-neutral instance reads and
//! writes. The lookup is built once per instance and freed with it; a get or set then costs a
//! table load per value reference and the copy of the element list into a buffer the instance
//! keeps (reserved for every element of the table, so no call without repeated value
//! references allocates).

use std::ffi::c_int;
use std::mem;

use super::functions::Fmi3;
use super::types::Fmi3Boolean;
use crate::fmi::call_error::{CallError, ScalarValue};
use crate::fmi::instance::{CallResult, Instance};
use crate::fmi::shapes::{fmi3_variables, time_value_reference};
use crate::fmi::standard::Standard;
use crate::fmi::status::Status;
use crate::fmi::variable_access::{ScalarType, ValueRefusal, WriteRefusal};
use crate::fmi::{Causality, FmuModel, Variable, VariableKind};

/// The FMI 3.0 types the variables have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Type {
    Float64,
    Int32,
    /// The values of Enumerations (FMI 3.0 §2.4.7.5: an Enumeration is got and set as Int64).
    Int64,
    Boolean,
}

impl Fmi3Type {
    pub fn name(self) -> &'static str {
        match self {
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::Int64 => "Enumeration (Int64)",
            Fmi3Type::Boolean => "Boolean",
        }
    }

    /// The C function names' type part (fmi3GetInt64 for an Enumeration).
    #[cfg(test)]
    fn function_type(self) -> &'static str {
        match self {
            Fmi3Type::Int64 => "Int64",
            other => other.name(),
        }
    }

    fn of<M>(kind: &VariableKind<M>) -> Fmi3Type {
        match kind {
            VariableKind::Real { .. } => Fmi3Type::Float64,
            VariableKind::Integer { .. } => Fmi3Type::Int32,
            VariableKind::Enumeration { .. } => Fmi3Type::Int64,
            VariableKind::Boolean { .. } => Fmi3Type::Boolean,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// A scalar, or an array addressed by its value reference (its first element's).
    Variable,
    /// An array's element after its first: not an FMI 3.0 value reference.
    Element,
    /// The independent variable, which the scalar table does not hold.
    Time,
}

/// What one FMI 3.0 value reference (an index into the scalar table, or `time`'s) stands for.
#[derive(Clone, Copy, Debug)]
struct Entry {
    /// The FMI 3.0 name (an array's for its elements).
    name: &'static str,
    ty: Fmi3Type,
    role: Role,
    /// The value reference of the variable (for an element: of its array).
    first: u32,
    /// Its number of values (for an element: its array's).
    len: u32,
}

/// What an FMI 3.0 instance keeps beside the neutral instance.
pub struct Fmi3Data {
    /// Indexed by FMI 3.0 value reference: every table index, then `time`.
    entries: Box<[Entry]>,
    /// fmi3InstantiateCoSimulation's `eventModeUsed`: initialization ends in Event Mode.
    pub(crate) event_mode_used: bool,
    /// The table indices of the last get or set, expanded from its value references.
    elements: Vec<u32>,
    /// The Int32, Int64 and Boolean values of the last get or set in the neutral C form.
    ints: Vec<c_int>,
    /// 0, 1, …, table length − 1: the table indices of a run of consecutive variables are a
    /// slice of it, so the usual get and set (an array and the scalars after it) hands the
    /// neutral accessors its indices without building a list (see [`Fmi3Data::float64_run`]).
    identity: Box<[u32]>,
    /// Indexed by FMI 3.0 value reference: the number of values of a Float64 variable (its
    /// length; the value reference of a variable is its first element's table index), 0 for
    /// anything else (an array's inner element, another type, `time`). What
    /// [`Fmi3Data::float64_run`] reads: four bytes a variable, one load and one compare each.
    float64_lengths: Box<[u32]>,
}

impl Fmi3Data {
    /// The lookup of `M`'s variables. Allocates: called once per instance. The error says why
    /// the table has no FMI 3.0 view (an array name declared twice).
    pub fn new<M: FmuModel>(event_mode_used: bool) -> Result<Fmi3Data, String> {
        let table = M::variables();
        let index = |i: usize| u32::try_from(i).map_err(|_| "too many variables".to_owned());
        let mut entries = Vec::with_capacity(table.len() + 1);
        for variable in fmi3_variables(table)? {
            let ty = Fmi3Type::of(&table[variable.first].kind);
            let first = index(variable.first)?;
            let len = index(variable.len)?;
            for k in 0..variable.len {
                entries.push(Entry {
                    name: variable.name,
                    ty,
                    role: if k == 0 {
                        Role::Variable
                    } else {
                        Role::Element
                    },
                    first,
                    len,
                });
            }
        }
        entries.push(Entry {
            name: "time",
            ty: Fmi3Type::Float64,
            role: Role::Time,
            first: index(time_value_reference(table))?,
            len: 1,
        });
        let float64_lengths = entries
            .iter()
            .map(|e| {
                let plain_float64 = e.role == Role::Variable && e.ty == Fmi3Type::Float64;
                if plain_float64 {
                    e.len
                } else {
                    0
                }
            })
            .collect();
        Ok(Fmi3Data {
            float64_lengths,
            entries: entries.into_boxed_slice(),
            event_mode_used,
            elements: Vec::with_capacity(table.len()),
            ints: Vec::with_capacity(table.len()),
            identity: (0..index(table.len())?).collect(),
        })
    }

    /// The table indices of `vrs` as one range when the list is the usual one: Float64
    /// variables (no `time`, no element of an array) that follow each other in the table
    /// without gap and hold `n_values` values. `None` otherwise, and then
    /// [`Fmi3Data::check_list`] says what is wrong, or the list is read or written in pieces.
    /// One pass, so the usual get and set cost what FMI 2.0's do.
    #[inline]
    fn float64_run(&self, vrs: &[u32], n_values: usize) -> Option<std::ops::Range<usize>> {
        let start = *vrs.first()?;
        let mut end = start;
        for &vr in vrs {
            // Consecutive: each variable starts where the one before ends (a variable's value
            // reference is its first element's table index).
            if vr != end {
                return None;
            }
            match *self.float64_lengths.get(vr as usize)? {
                0 => return None,
                len => end += len,
            }
        }
        (end as usize - start as usize == n_values).then_some(start as usize..end as usize)
    }

    fn entry(&self, vr: u32) -> Result<Entry, CallError> {
        usize::try_from(vr)
            .ok()
            .and_then(|index| self.entries.get(index))
            .copied()
            .ok_or(CallError::UnknownValueReference(vr))
    }

    /// Checks that every value reference is a variable of type `ty` (settable, if `writing`:
    /// `time` is not) and that they hold `n_values` values.
    fn check_list(
        &self,
        ty: Fmi3Type,
        vrs: &[u32],
        n_values: usize,
        writing: Option<&'static str>,
    ) -> Result<(), CallError> {
        let mut count = 0usize;
        for &vr in vrs {
            let entry = self.variable(vr)?;
            if entry.ty != ty {
                return Err(CallError::WrongType {
                    vr,
                    name: entry.name,
                    actual: entry.ty.name(),
                    expected: ty.name(),
                });
            }
            if let (Some(state), Role::Time) = (writing, entry.role) {
                return Err(CallError::NotWritable {
                    vr,
                    name: entry.name,
                    state,
                    why: WriteRefusal::Computed(Causality::Independent),
                    enter_initialization: Fmi3::NAMES.enter_initialization_mode,
                });
            }
            count += entry.len as usize;
        }
        if count != n_values {
            return Err(CallError::ValueCount {
                given: n_values,
                expected: count,
            });
        }
        Ok(())
    }

    /// The entry of an FMI 3.0 variable's value reference; an element's is refused.
    fn variable(&self, vr: u32) -> Result<Entry, CallError> {
        let entry = self.entry(vr)?;
        if entry.role == Role::Element {
            return Err(CallError::InsideArray {
                vr,
                array: entry.name,
                array_vr: entry.first,
                len: entry.len,
            });
        }
        Ok(entry)
    }

    /// Why a get or set of `type_name` (a type no variable has) is refused for `vr`.
    fn no_variable_of(&self, type_name: &'static str, vr: u32) -> CallError {
        match self.variable(vr) {
            Ok(entry) => CallError::WrongType {
                vr,
                name: entry.name,
                actual: entry.ty.name(),
                expected: type_name,
            },
            Err(error) => error,
        }
    }
}

/// Appends the table indices of the variables `vrs` (already checked, `time` skipped).
fn expand(entries: &[Entry], vrs: &[u32], elements: &mut Vec<u32>) {
    for &vr in vrs {
        if let Some(entry) = entries.get(vr as usize) {
            if entry.role == Role::Variable {
                elements.extend(entry.first..entry.first + entry.len);
            }
        }
    }
}

impl<M: FmuModel> Instance<M, Fmi3> {
    /// fmi3GetFloat64: `time` reads the instance's time; arrays give their elements in order.
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        if let Some(run) = self.data.float64_run(vrs, values.len()) {
            // The usual case, at FMI 2.0's cost: one neutral get of consecutive indices.
            let identity = mem::take(&mut self.data.identity);
            let result = self.get_values::<f64>("fmi3GetFloat64", &identity[run], values);
            self.data.identity = identity;
            return result;
        }
        self.data
            .check_list(Fmi3Type::Float64, vrs, values.len(), None)?;
        let mut elements = mem::take(&mut self.data.elements);
        let result = self.read_float64(vrs, values, &mut elements);
        self.data.elements = elements;
        result
    }

    /// Reads the runs of table variables between `time`s through the neutral getter.
    fn read_float64(
        &mut self,
        vrs: &[u32],
        values: &mut [f64],
        elements: &mut Vec<u32>,
    ) -> CallResult {
        const NAME: &str = "fmi3GetFloat64";
        elements.clear();
        let (mut run_start, mut offset) = (0, 0);
        for &vr in vrs {
            let entry = self.data.entries[vr as usize];
            if entry.role == Role::Time {
                if !elements.is_empty() {
                    self.get_values::<f64>(NAME, elements, &mut values[run_start..offset])?;
                    elements.clear();
                }
                values[offset] = self.run.time;
                offset += 1;
                run_start = offset;
            } else {
                elements.extend(entry.first..entry.first + entry.len);
                offset += entry.len as usize;
            }
        }
        if !elements.is_empty() {
            self.get_values::<f64>(NAME, elements, &mut values[run_start..offset])?;
        }
        Ok(Status::Ok)
    }

    /// fmi3SetFloat64: all values checked before any is written, as every set.
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        if let Some(run) = self.data.float64_run(vrs, values.len()) {
            // As in fmi3GetFloat64: one neutral set of consecutive indices, all checked
            // before any is written (`time` is never in such a run).
            let identity = mem::take(&mut self.data.identity);
            let result = self.set_values::<f64>("fmi3SetFloat64", &identity[run], values);
            self.data.identity = identity;
            return result;
        }
        let state = Fmi3::state_name(self.state());
        self.data
            .check_list(Fmi3Type::Float64, vrs, values.len(), Some(state))?;
        let mut elements = mem::take(&mut self.data.elements);
        elements.clear();
        expand(&self.data.entries, vrs, &mut elements);
        let result = self.set_values::<f64>("fmi3SetFloat64", &elements, values);
        self.data.elements = elements;
        result
    }

    /// fmi3GetInt32, fmi3GetInt64, fmi3GetBoolean: read in the neutral C form (`int`), then
    /// converted into `values` by `convert`.
    pub fn get_integers<T: ScalarType<C = c_int>, V>(
        &mut self,
        ty: Fmi3Type,
        vrs: &[u32],
        values: &mut [V],
        convert: impl Fn(c_int) -> V,
    ) -> CallResult {
        self.data.check_list(ty, vrs, values.len(), None)?;
        let mut elements = mem::take(&mut self.data.elements);
        let mut ints = mem::take(&mut self.data.ints);
        elements.clear();
        expand(&self.data.entries, vrs, &mut elements);
        ints.clear();
        ints.resize(values.len(), 0);
        let result = self.get_values::<T>(get_name(ty), &elements, &mut ints);
        if result.is_ok() {
            for (value, &int) in values.iter_mut().zip(&ints) {
                *value = convert(int);
            }
        }
        self.data.elements = elements;
        self.data.ints = ints;
        result
    }

    /// fmi3SetInt32, fmi3SetInt64, fmi3SetBoolean: converted into the neutral C form by
    /// `convert` (which refuses an Int64 no Enumeration item can have), then set.
    pub fn set_integers<T: ScalarType<C = c_int>, V: Copy>(
        &mut self,
        ty: Fmi3Type,
        vrs: &[u32],
        values: &[V],
        convert: impl Fn(V) -> Option<c_int>,
        shown: impl Fn(V) -> ScalarValue,
    ) -> CallResult {
        let state = Fmi3::state_name(self.state());
        self.data.check_list(ty, vrs, values.len(), Some(state))?;
        let mut elements = mem::take(&mut self.data.elements);
        let mut ints = mem::take(&mut self.data.ints);
        elements.clear();
        expand(&self.data.entries, vrs, &mut elements);
        ints.clear();
        let mut result = Ok(Status::Ok);
        for (&element, &value) in elements.iter().zip(values) {
            match convert(value) {
                Some(int) => ints.push(int),
                None => {
                    result = Err(unrepresentable::<M>(element, shown(value)));
                    break;
                }
            }
        }
        if result.is_ok() {
            result = self.set_values::<T>(set_name(ty), &elements, &ints);
        }
        self.data.elements = elements;
        self.data.ints = ints;
        result
    }

    /// The get and set functions of the types no variable has (Float32, Int8 … UInt64,
    /// String, Binary): nothing to do for no value references, else the first is refused
    /// with what it is.
    pub fn no_values(
        &self,
        function: &'static str,
        type_name: &'static str,
        vrs: &[u32],
    ) -> CallResult {
        self.log_call(format_args!("{function}(nValueReferences = {})", vrs.len()));
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(&vr) => Err(self.data.no_variable_of(type_name, vr)),
        }
    }
}

/// Why the Int64 `value` for table index `element` cannot be set: it is no item of the
/// Enumeration (no item lies outside the 32-bit range the table holds).
#[cold]
fn unrepresentable<M: FmuModel>(element: u32, value: ScalarValue) -> CallError {
    let variable: Option<&Variable<M>> = M::variables().get(element as usize);
    match variable {
        Some(variable) => CallError::BadValue {
            vr: element,
            name: variable.name,
            value,
            why: match variable.kind {
                VariableKind::Enumeration { type_name, .. } => ValueRefusal::NotAnItem(type_name),
                _ => ValueRefusal::NotFinite,
            },
        },
        None => CallError::UnknownValueReference(element),
    }
}

fn get_name(ty: Fmi3Type) -> &'static str {
    match ty {
        Fmi3Type::Float64 => "fmi3GetFloat64",
        Fmi3Type::Int32 => "fmi3GetInt32",
        Fmi3Type::Int64 => "fmi3GetInt64",
        Fmi3Type::Boolean => "fmi3GetBoolean",
    }
}

fn set_name(ty: Fmi3Type) -> &'static str {
    match ty {
        Fmi3Type::Float64 => "fmi3SetFloat64",
        Fmi3Type::Int32 => "fmi3SetInt32",
        Fmi3Type::Int64 => "fmi3SetInt64",
        Fmi3Type::Boolean => "fmi3SetBoolean",
    }
}

/// An `fmi3Boolean` byte as C truth.
pub fn boolean(value: Fmi3Boolean) -> bool {
    value != 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn function_type_names_match_the_c_functions() {
        for ty in [
            Fmi3Type::Float64,
            Fmi3Type::Int32,
            Fmi3Type::Int64,
            Fmi3Type::Boolean,
        ] {
            assert_eq!(get_name(ty), format!("fmi3Get{}", ty.function_type()));
            assert_eq!(set_name(ty), format!("fmi3Set{}", ty.function_type()));
        }
    }
}
