"""The FMI 2 view of an FMI 3 model description: every array element a named scalar.

Why: the masters, experiments and campaigns address variables by their FMI 2 names (``q[1]``,
``u[3]``, ``roll``) and read them with the FMI 2 types (Real, Integer, Boolean, Enumeration).
Our FMI 3 FMUs declare the per-leg quantities as arrays (one Float64 ``q`` with
``<Dimension start="3"/>`` for FMI 2's ``q[1]``…``q[3]``, issue 19; src/fmi/shapes.rs), and FMI 3
gets and sets whole arrays: ``fmi3GetFloat64(vrs, nvr, values, nValues)`` fills ``nValues``
values, each array contributing all its elements in row-major order. So a caller's name
``q[1]`` is element 0 of the array whose value reference is ``q``'s, and a list of names is
read as the list of their arrays (each once) and picked out of the concatenated values.

:func:`element_variables` makes that view (one :class:`Element` per FMI 2 name, in the model
description's order; ``time``, FMI 3's independent variable, has no FMI 2 counterpart and is
left out), :func:`layout` the value references, ``nValues`` and positions of a list of names.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Sequence

from ..errors import FmuNotFoundError

#: FMI 3 type → the FMI 2 type the callers dispatch on (an FMI 2 name keeps its FMI 2 type).
FMI2_TYPE = {
    "Float64": "Real", "Float32": "Real",
    "Int32": "Integer", "Int8": "Integer", "UInt8": "Integer", "Int16": "Integer", "UInt16": "Integer",
    "UInt32": "Integer", "Int64": "Integer", "UInt64": "Integer",
    "Boolean": "Boolean", "String": "String", "Enumeration": "Enumeration", "Binary": "Binary",
    "Clock": "Clock",
}  # fmt: skip


@dataclass(frozen=True)
class Element:
    """One scalar of an FMI 3 model: a scalar variable, or one element of an array.

    ``valueReference`` is the FMI 3 variable's (the array's, shared by its elements), ``index``
    the element's row-major position in it, ``length`` the array's number of elements (1 for a
    scalar). ``type`` is the FMI 2 spelling (``Real`` for Float64, ``Integer`` for Int32 …),
    ``fmi3_type`` the declared one; ``start`` is the element's start value as the XML writes
    it (a string, as fmpy gives FMI 2 start values), ``None`` without one."""

    name: str
    valueReference: int
    index: int
    length: int
    type: str
    fmi3_type: str
    causality: str | None
    variability: str | None
    initial: str | None
    start: str | None
    min: str | None
    max: str | None
    nominal: str | None
    unit: str | None
    displayUnit: str | None
    description: str | None
    declaredType: object
    variable: object  # the fmpy ModelVariable of the FMI 3 variable

    @property
    def is_array(self) -> bool:
        return bool(self.variable.dimensions)


def shape(variable) -> tuple[int, ...]:
    """The dimensions of an FMI 3 variable: each ``<Dimension>``'s ``start``, or the start
    value of the structural parameter its ``valueReference`` names; ``()`` for a scalar."""
    dims = []
    for d in variable.dimensions:
        if d.start is not None:
            dims.append(int(d.start))
        elif d.variable is not None and d.variable.start is not None:
            dims.append(int(d.variable.start))
        else:
            raise FmuNotFoundError(f"the dimension of {variable.name!r} has neither a start nor a structural parameter")
    return tuple(dims)


def _element_names(name: str, dims: tuple[int, ...]) -> list[str]:
    """FMI 2 names of the elements, row-major: ``q[1]``…; ``A[1,1]``, ``A[1,2]``… for 2-D."""
    if not dims:
        return [name]
    return [f"{name}[{','.join(str(i + 1) for i in idx)}]" for idx in itertools.product(*(range(n) for n in dims))]


def element_variables(model_description) -> dict[str, Element]:
    """The FMI 2 view of an FMI 3 model description: name → :class:`Element`, in its order."""
    out: dict[str, Element] = {}
    for v in model_description.modelVariables:
        if v.causality == "independent":
            continue  # FMI 3's time: the FMI 2 view has none (time is the master's)
        dims = shape(v)
        names = _element_names(v.name, dims)
        starts = str(v.start).split() if v.start is not None else None
        if starts is not None and dims and len(starts) == 1 and len(names) > 1:
            starts = starts * len(names)  # one start for every element
        if starts is not None and len(starts) != len(names):
            raise FmuNotFoundError(f"{v.name!r} has {len(names)} elements but {len(starts)} start values")
        for i, name in enumerate(names):
            if name in out:
                raise FmuNotFoundError(f"two FMI 3 variables map to the FMI 2 name {name!r}")
            out[name] = Element(
                name=name, valueReference=v.valueReference, index=i, length=len(names),
                type=FMI2_TYPE.get(v.type, v.type), fmi3_type=v.type,
                causality=v.causality, variability=v.variability, initial=v.initial,
                start=None if starts is None else (starts[i] if dims else str(v.start)),
                min=v.min, max=v.max, nominal=v.nominal, unit=v.unit, displayUnit=v.displayUnit,
                description=v.description, declaredType=v.declaredType, variable=v,
            )  # fmt: skip
    return out


@dataclass(frozen=True)
class Layout:
    """How a list of names is read or written in FMI 3: the distinct value references in order
    of first appearance (``vrs``), their total number of values (``n_values``), where each name's
    value sits among them (``positions``), and whether some array is only partly named
    (``partial``: writing then needs the array's other elements first)."""

    vrs: tuple[int, ...]
    n_values: int
    positions: tuple[int, ...]
    partial: bool

    @property
    def identity(self) -> bool:
        """The names are exactly the values in order: read and write need no permutation."""
        return self.n_values == len(self.positions) and self.positions == tuple(range(len(self.positions)))


def layout(elements: Sequence[Element]) -> Layout:
    """The :class:`Layout` of ``elements`` (all of one FMI 3 type)."""
    offsets: dict[int, int] = {}
    lengths: dict[int, int] = {}
    covered: dict[int, set[int]] = {}
    total = 0
    positions = []
    for e in elements:
        if e.valueReference not in offsets:
            offsets[e.valueReference] = total
            lengths[e.valueReference] = e.length
            covered[e.valueReference] = set()
            total += e.length
        positions.append(offsets[e.valueReference] + e.index)
        covered[e.valueReference].add(e.index)
    partial = any(len(covered[vr]) != lengths[vr] for vr in offsets)
    return Layout(tuple(offsets), total, tuple(positions), partial)
