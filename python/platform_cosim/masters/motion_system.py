"""``MotionSystem.fmu`` (SPEC §8) through fmpy, and the two-FMU loop it must reproduce.

MotionSystem holds plant and controller inside one FMU: its only inputs are the references,
and it closes the joint loops itself at every controller sample (T_inner = 1 ms), whatever the
master's communication step. A master therefore steps it alone:

    at each communication point t_j (j = 0 .. n-1):
        y = MotionSystem outputs at t_j; record row j
        roll_ref, pitch_ref, heave_ref <- ref(t_j)        (held over the step, SPEC §8)
        doStep(t_j, t_{j+1} - t_j)

A row of :func:`simulate_motion_system` holds what the FMU shows at t_j: the plant's outputs
at t_j, and the controller's outputs of its last sample *before* t_j (the command the plant was
driven with up to t_j), with the reference applied from t_j on. The columns are the
``master.COLUMNS`` (so ``metrics`` and ``plots`` take the trajectory as it is); the task-space
command ``roll_c, pitch_c, heave_c`` is in ``meta["extra"]``.

Row alignment with the two-FMU Gauss-Seidel loop at h = 1 ms (``master.ClosedLoop``), whose
row k holds the plant's outputs at t_k and the controller's outputs computed at t_k: at a
point t_j = k ms, MotionSystem's plant columns are row k's, its controller columns row
(k - 1)'s. :func:`simulate_two_fmu_held` runs the two-FMU loop at 1 ms and records it in
MotionSystem's view directly (controller outputs as they stand before the controller's step
at t_k), with the reference held over the MotionSystem communication steps, so that the two
compare row for row (``==``) at every point that is a multiple of 1 ms.
"""

from __future__ import annotations

import bisect
import ctypes
import math
import time as _time
from typing import Mapping, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2ValueReference
from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3ValueReference

from ..errors import ArgumentError
from .fmu import FmuArchive, open_pair
from .closed_loop import (
    COLUMNS,
    CONTROLLER_INPUTS,
    PLANT_INPUTS,
    PLANT_OUTPUTS,
    Trajectory,
    controller_parameters_for,
    mode_name,
    resolve_run,
    resolve_stop_time,
)
from ..experiments.references import Reference, ReferenceLike
from .timing import MAX_RECORDS, positive_seconds, record_count

MOTION_SYSTEM_FILE = "MotionSystem.fmu"
REFERENCE_INPUTS = ("roll_ref", "pitch_ref", "heave_ref")
TASK_COMMANDS = ("roll_c", "pitch_c", "heave_c")
#: MotionSystem's outputs in the order of ``COLUMNS[4:]``, then the task command.
OUTPUTS = COLUMNS[4:] + TASK_COMMANDS
#: The controller's outputs (two-FMU loop), same order as in ``OUTPUTS``.
CONTROLLER_OUTPUTS_ALL = ("q_ref[1]", "q_ref[2]", "q_ref[3]", "u[1]", "u[2]", "u[3]") + TASK_COMMANDS
#: The columns that are plant outputs and controller outputs (for the row alignment).
PLANT_COLUMNS = COLUMNS[4:13]
CONTROLLER_COLUMNS = COLUMNS[13:19]
T_INNER = 1e-3
#: Communication points closer than this to each other are one instant (cf. the FMUs'
#: boundary tolerance, far below any step a master uses).
_INSTANT = 1e-9


def communication_points(
    duration: float | None = None,
    h: float | None = None,
    steps: Sequence[float] | None = None,
    points: Sequence[float] | None = None,
) -> np.ndarray:
    """The communication points t_0 = 0 < t_1 < … < t_n of a run.

    Exactly one of: ``h`` (a fixed step, t_j = j·h, never accumulated; n steps with the Rust
    CLI's rule :func:`~platform_cosim.masters.timing.steps_to`: duration / h when whole, else rounded
    up, so t_n ≥ duration), ``steps`` (explicit step sizes, accumulated with ``math.fsum``),
    or ``points`` (given as they are; pass ``m_j * 1e-3`` with integers m_j for points
    bit-identical to the 1 ms grid). At most :data:`~platform_cosim.masters.timing.MAX_RECORDS`
    steps (:class:`ArgumentError` beyond, before anything is allocated).
    """
    given = [x is not None for x in (h, steps, points)]
    if sum(given) != 1:
        raise ArgumentError("give exactly one of h, steps, points")
    if h is not None:
        h = positive_seconds(h, "step size h")
        if duration is None:
            raise ArgumentError("a fixed step needs a duration")
        duration = positive_seconds(duration, "duration")
        n = record_count(duration, h, "MotionSystem communication points")
        pts = np.array([j * h for j in range(n + 1)])
    elif steps is not None:
        if len(steps) > MAX_RECORDS:
            raise ArgumentError(f"{len(steps)} communication steps; a run records at most {MAX_RECORDS}")
        steps = [positive_seconds(s, f"communication step {j + 1}") for j, s in enumerate(steps)]
        pts = np.array([0.0] + [math.fsum(steps[: j + 1]) for j in range(len(steps))])
    else:
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim == 1 and len(pts) - 1 > MAX_RECORDS:
            raise ArgumentError(f"{len(pts) - 1} communication steps; a run records at most {MAX_RECORDS}")
    if (
        pts.ndim != 1
        or len(pts) < 2
        or pts[0] != 0.0
        or not np.all(np.isfinite(pts))
        or not np.all(np.diff(pts) > 0.0)
    ):
        raise ArgumentError("communication points must be finite, start at 0 and increase (at least one step)")
    return pts


def held_reference(reference: Reference, points: Sequence[float]) -> Reference:
    """``reference`` evaluated at the start of each communication step and held over it.

    ``held(t) = reference(t_j)`` for t_j ≤ t < t_{j+1} (t within 1e-9 s of t_{j+1} counts as
    t_{j+1}: a controller sample on a communication point belongs to the step it starts).
    """
    pts = [float(p) for p in points]
    values = [reference(p) for p in pts]

    def held(t: float) -> tuple[float, float, float]:
        j = bisect.bisect_right(pts, t + _INSTANT) - 1
        return values[max(j, 0)]

    return held


def taken_reference(reference: Reference, points: Sequence[float], mode: str, h: float = T_INNER) -> Reference:
    """What the controller takes at its sample instants k·h when ``reference`` is held over
    each communication step of ``points``: the held reference itself, except in
    ``cascade_ff``, which interpolates it across each step's samples (the controller's fine
    interpolation, ``src/control/fine_interpolator.rs``, docs/specification.md §8): at the
    i-th of a step's N samples (i = 1 … N) the last step's value moved i/N of the way to this
    step's, this step's own at i = N. Same arithmetic as the controller, so the two-FMU loop
    fed it at 1 ms equals MotionSystem bit for bit.
    """
    held = held_reference(reference, points)
    if mode != "cascade_ff":
        return held
    pts = [float(p) for p in points]

    def step_of(k: int) -> int:
        return bisect.bisect_right(pts, k * h + _INSTANT) - 1

    def taken(t: float) -> tuple[float, float, float]:
        k = int(round(t / h))
        j = step_of(k)
        # The step's samples: the instants whose step is j (they are consecutive).
        first = k
        while first > 0 and step_of(first - 1) == j:
            first -= 1
        last = k
        while step_of(last + 1) == j:
            last += 1
        n, i = last - first + 1, k - first + 1
        value = held(k * h)
        if i >= n:
            return value
        # From: the value of the step that ran the previous sample (the first step's own).
        start = held(first * h - h) if first > 0 else value
        fraction = i / n
        return tuple(a + (b - a) * fraction for a, b in zip(start, value))

    return taken


def motion_system_parameters(mode: str | int, overrides: Mapping[str, object] | None = None) -> dict:
    """MotionSystem's parameters: ``mode`` (name or Integer value 1, 2, 3) plus ``overrides``
    (any plant or controller parameter, by name; the geometry and ``u_max`` are set once)."""
    return controller_parameters_for(mode, overrides)


def simulate_motion_system(
    motion_system: FmuArchive,
    run: ReferenceLike | None = None,
    mode: str | int | None = None,
    h: float | None = 10e-3,
    duration: float | None = None,
    steps: Sequence[float] | None = None,
    points: Sequence[float] | None = None,
    parameters: Mapping[str, object] | None = None,
    tag: str = "",
    logging_on: bool = False,
    *,
    reference: ReferenceLike | None = None,
    stop_time: float | None = None,
) -> Trajectory:
    """One MotionSystem run from t = 0 with a fresh instance (freed afterwards).

    The reference, as ``run`` or ``reference``: a run name or :class:`Run`, a callable
    ``t -> (roll, pitch, heave)`` (rad, rad, m) or a CSV path, exactly as
    :func:`platform_cosim.masters.closed_loop.simulate` takes it. The communication points: a fixed step
    ``h`` (default 10 ms) up to ``stop_time`` (or ``duration``; default: the run's or the
    CSV's last time), or explicit ``steps`` or ``points`` (then ``h`` is ignored). Rows
    j = 0 … n-1 at the points t_0 … t_{n-1} (see the module doc for what a row holds); the
    outputs at the last point t_n are ``meta["end"]`` (a dict by name). ``meta["extra"]`` has
    the task command columns, ``meta["log"]`` the FMU's messages. Failures raise
    :class:`~platform_cosim.errors.PlatformError` (with the FMU's messages when it refuses).
    """
    run = resolve_run(run, reference)
    if steps is not None or points is not None:
        pts = communication_points(steps=steps, points=points)
    else:
        pts = communication_points(resolve_stop_time(run, duration, stop_time), h=h)
    n = len(pts) - 1
    reference = run.reference
    params = motion_system_parameters(mode, parameters)
    mode = mode_name(params, motion_system)
    inst = motion_system.instantiate(f"motion_system{tag or f'_{run.name}_{mode}'}", logging_on=logging_on)
    ncol = len(COLUMNS) + len(TASK_COMMANDS)
    # The rows live in one ctypes buffer, so that fmi2GetReal writes the outputs straight into
    # row j and fmi2SetReal reads the references from it (no copies, no per-step objects: this
    # loop is the benchmark of issue 10, item 5).
    buffer = (ctypes.c_double * (n * ncol))()
    data = np.frombuffer(buffer, dtype=np.float64).reshape(n, ncol)
    with inst:
        inst.initialize(params)
        n_out = len(OUTPUTS)
        out_row = ctypes.c_double * n_out
        ref_row = ctypes.c_double * 3
        times = pts.tolist()
        log_before = inst.log.count()
        started = _time.perf_counter()
        if inst.fmi_major == 2:
            warnings, end_values = _run_fmi2(inst, reference, times, buffer, ncol, out_row, ref_row, log_before)
        else:
            warnings, end_values = _run_fmi3(inst, reference, times, buffer, ncol, out_row, ref_row, log_before)
        wall = _time.perf_counter() - started
        end = dict(zip(OUTPUTS, list(end_values)))
        log = [str(r) for r in inst.log.records[:20]]
    data = data.copy()  # detach from the ctypes buffer
    traj = Trajectory(data[:, : len(COLUMNS)], COLUMNS)
    traj.meta.update(
        run=run.name,
        paper_run=run.is_paper_run,
        mode=mode,
        system="MotionSystem",
        h=h if steps is None and points is None else None,
        points=pts,
        wall_time=wall,
        warnings=warnings,
        log=log,
        end=end,
        extra={c: data[:, len(COLUMNS) + i].copy() for i, c in enumerate(TASK_COMMANDS)},
    )
    return traj


def _run_fmi2(inst, reference, times, buffer, ncol, out_row, ref_row, log_before):
    """The stepping loop of :func:`simulate_motion_system` through fmi2GetReal, fmi2SetReal,
    fmi2DoStep on the row buffer; (warnings, outputs at the last point)."""
    archive = inst.archive
    slave = inst.slave
    component = slave.component
    get_real, set_real, do_step = slave.fmi2GetReal, slave.fmi2SetReal, slave.fmi2DoStep
    n_out = len(OUTPUTS)
    out_vrs = (fmi2ValueReference * n_out)(*archive.vrs(OUTPUTS))
    ref_vrs = (fmi2ValueReference * 3)(*archive.vrs(REFERENCE_INPUTS))
    warnings = 0
    try:
        for j in range(len(times) - 1):
            t = times[j]
            base = j * ncol
            buffer[base] = t
            buffer[base + 1], buffer[base + 2], buffer[base + 3] = reference(t)
            get_real(component, out_vrs, n_out, out_row.from_buffer(buffer, 8 * (base + 4)))
            set_real(component, ref_vrs, 3, ref_row.from_buffer(buffer, 8 * (base + 1)))
            if do_step(component, t, times[j + 1] - t, 1) == 1:  # fmi2Warning
                warnings += 1
        end_values = (ctypes.c_double * n_out)()
        get_real(component, out_vrs, n_out, end_values)
    except FMICallException as e:
        raise inst.call_error(e, log_before) from None
    return warnings, end_values


def _run_fmi3(inst, reference, times, buffer, ncol, out_row, ref_row, log_before):
    """The same loop through fmi3GetFloat64, fmi3SetFloat64, fmi3DoStep: the outputs'
    arrays (``q``, ``q_ref``, ``u``) are read whole, which lays their values out in
    ``OUTPUTS``' order (checked), so they land in the row exactly as FMI 2's scalars do."""
    archive = inst.archive
    slave = inst.slave
    component = slave.component
    get, set_, do_step = slave.fmi3GetFloat64, slave.fmi3SetFloat64, slave.fmi3DoStep
    out_layout = archive.float64_layout(OUTPUTS)
    ref_layout = archive.float64_layout(REFERENCE_INPUTS)
    if not (out_layout.identity and ref_layout.identity):
        raise ArgumentError(f"{archive.model_identifier}: its FMI 3 arrays do not lay out {OUTPUTS} in this order")
    out_vrs = (fmi3ValueReference * len(out_layout.vrs))(*out_layout.vrs)
    ref_vrs = (fmi3ValueReference * len(ref_layout.vrs))(*ref_layout.vrs)
    n_out_vrs, n_out = len(out_layout.vrs), out_layout.n_values
    outs = (fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64())
    refs = tuple(ctypes.byref(x) for x in outs)
    warnings = 0
    try:
        for j in range(len(times) - 1):
            t = times[j]
            base = j * ncol
            buffer[base] = t
            buffer[base + 1], buffer[base + 2], buffer[base + 3] = reference(t)
            get(component, out_vrs, n_out_vrs, out_row.from_buffer(buffer, 8 * (base + 4)), n_out)
            set_(component, ref_vrs, 3, ref_row.from_buffer(buffer, 8 * (base + 1)), 3)
            if do_step(component, t, times[j + 1] - t, True, *refs) == 1:  # fmi3Warning
                warnings += 1
        end_values = (ctypes.c_double * n_out)()
        get(component, out_vrs, n_out_vrs, end_values, n_out)
    except FMICallException as e:
        raise inst.call_error(e, log_before) from None
    return warnings, end_values


def simulate_two_fmu_held(
    plant: FmuArchive,
    controller: FmuArchive,
    run: ReferenceLike,
    mode: str | int,
    points: Sequence[float],
    plant_parameters: Mapping[str, object] | None = None,
    controller_parameters: Mapping[str, object] | None = None,
    h: float = T_INNER,
    tag: str = "",
) -> Trajectory:
    """The two-FMU Gauss-Seidel loop (the SPEC §6 master) at ``h`` (1 ms), fed the reference
    held over MotionSystem's communication ``points`` as the controller takes it
    (``taken_reference``: in ``cascade_ff`` interpolated across each step), recorded in
    MotionSystem's view (the held reference in the reference columns).

    Row k (t_k = k·h, k = 0 … N-1, N = ``steps_to(points[-1], h)``): the held reference, the
    plant's outputs at t_k and the controller's outputs as they stand at t_k *before* its
    step there (those of its sample at t_{k-1}; its initial outputs at k = 0), exactly what
    :func:`simulate_motion_system` records at a point t_j = t_k. Row N is ``meta["end"]``.
    ``meta["master_view"]`` is the same run in ``master.ClosedLoop``'s layout (controller
    outputs computed at t_k), ``meta["extra"]`` the task command (MotionSystem's view).
    """
    run = resolve_run(run, None)
    n = record_count(float(points[-1]), h, "two-FMU run")
    reference = held_reference(run.reference, points)
    cparams = controller_parameters_for(mode, controller_parameters)
    mode = mode_name(cparams, controller)
    taken = taken_reference(run.reference, points, mode, h)
    p, c = open_pair(plant, controller, plant_parameters, cparams, tag=tag or f"_held_{run.name}_{mode}")
    ncol = len(COLUMNS) + len(TASK_COMMANDS)
    view = np.empty((n + 1, ncol))
    with p, c:
        read_plant = p.real_reader(PLANT_OUTPUTS)  # q, measured pose, true pose
        read_controller = c.real_reader(CONTROLLER_OUTPUTS_ALL)  # q_ref, u, task command
        write_controller = c.real_writer(CONTROLLER_INPUTS)
        write_plant = p.real_writer(PLANT_INPUTS)
        cin = np.empty(len(CONTROLLER_INPUTS))
        for k in range(n + 1):
            t = k * h
            row = view[k]
            y = read_plant()
            ref = reference(t)
            row[0] = t
            row[1:4] = ref
            row[4:7] = y[3:6]
            row[7:10] = y[6:9]
            row[10:13] = y[0:3]
            row[13:] = read_controller()  # before the controller's step at t_k
            if k == n:
                break
            cin[0:3] = taken(t)
            cin[3:9] = y[0:6]
            write_controller(cin)
            c.do_step(t, h)
            u = read_controller()[3:6]
            write_plant(u)
            p.do_step(t, h)
        log = [str(r) for r in c.log.records[:20]]
    traj = Trajectory(view[:n, : len(COLUMNS)].copy(), COLUMNS)
    master = view[:n, : len(COLUMNS)].copy()
    master[:, 13:19] = view[1 : n + 1, 13:19]  # the controller's outputs computed at t_k
    traj.meta.update(
        run=run.name,
        paper_run=run.is_paper_run,
        mode=mode,
        system="two FMUs (held reference)",
        h=h,
        end=dict(zip(COLUMNS[4:] + TASK_COMMANDS, view[n, 4:].tolist())),
        extra={cname: view[:n, len(COLUMNS) + i].copy() for i, cname in enumerate(TASK_COMMANDS)},
        master_view=Trajectory(master, COLUMNS, {"h": h}),
        controller_log=log,
    )
    return traj


def rows_at_points(two_fmu: Trajectory, points: Sequence[float], h: float = T_INNER) -> np.ndarray:
    """Indices into a 1 ms trajectory of the ``points`` that are multiples of ``h`` (within
    1e-9 s), and a mask of which points are; ``(indices, mask)``."""
    pts = np.asarray(points, dtype=np.float64)
    k = np.rint(pts / h)
    mask = np.abs(k * h - pts) <= _INSTANT
    return k[mask].astype(np.int64), mask


def compare_with_two_fmu(ms: Trajectory, two: Trajectory, h: float = T_INNER) -> dict:
    """MotionSystem rows against the two-FMU rows (both in MotionSystem's view) at every
    MotionSystem point that is a multiple of ``h``; returns the compared arrays (output
    columns and the task command) and the points' times:
    ``{"times", "ms", "two", "columns"}``."""
    pts = ms.meta["points"][:-1]
    idx, mask = rows_at_points(two, pts, h)
    if len(idx) and idx.max() >= len(two):
        raise ArgumentError(f"the two-FMU run is too short: needs row {idx.max()}, has {len(two)}")
    cols = COLUMNS[1:] + TASK_COMMANDS
    a = np.column_stack([ms.data[mask, 1:]] + [ms.meta["extra"][c][mask] for c in TASK_COMMANDS])
    b = np.column_stack([two.data[idx, 1:]] + [two.meta["extra"][c][idx] for c in TASK_COMMANDS])
    return {"times": ms.time[mask], "ms": a, "two": b, "columns": cols}
