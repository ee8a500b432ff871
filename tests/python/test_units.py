"""Fast tests of the pure-Python parts: references, metrics, CSV, report, plots.

No FMU needed; every expected value comes from an independent computation (integer sample
arithmetic, plain-Python sums) rather than from the function under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from _helpers import synthetic

from platform_cosim.experiments import paper as cli_main
from platform_cosim.reports import plots
from platform_cosim.masters.closed_loop import COLUMNS, CSV_HEADER, Trajectory
from platform_cosim.experiments.metrics import (
    PLATEAU_ENDS,
    compute_metrics,
    minimum_results,
    plateau_error,
    rms_and_max,
)
from platform_cosim.experiments.references import MODES, RUNS, SINE_AMPLITUDES, pulse_reference, sine_reference
from platform_cosim.reports.tables import markdown_table, text_table
from platform_cosim.masters.rust_cli import parse_json_output

H = 1e-3


def grid(n: int, h: float = H) -> np.ndarray:
    return np.array([k * h for k in range(n)])


# ---- references ------------------------------------------------------------------------------


def test_pulse_reference_matches_integer_sample_arithmetic():
    """On the 1 ms grid, 'high' must be exactly the samples 2000 ≤ k < 26000 with
    (k − 2000) mod 8000 < 4000: the float formula puts every edge on the intended sample."""
    for k in range(0, 27001):
        roll, pitch, heave = pulse_reference(k * H)
        high = 2000 <= k < 26000 and (k - 2000) % 8000 < 4000
        assert (roll, pitch) == (0.0, 0.0)
        assert heave == (0.03 if high else 0.0), k


@pytest.mark.parametrize(
    "t, expected",
    [(0.0, 0.0), (1.999, 0.0), (2.0, 0.03), (5.999, 0.03), (6.0, 0.0), (9.999, 0.0), (10.0, 0.03),
     (18.0, 0.03), (21.999, 0.03), (22.0, 0.0), (25.999, 0.0), (26.0, 0.0), (-1.0, 0.0), (100.0, 0.0)],
)  # fmt: skip
def test_pulse_reference_edges(t, expected):
    assert pulse_reference(t)[2] == expected


def test_sine_reference_values():
    t = grid(40000)
    a = math.radians(4.0)
    rows = np.array([sine_reference(x) for x in t])
    s = np.sin(0.82 * t)
    np.testing.assert_allclose(rows[:, 0], a * s, rtol=0, atol=1e-15)
    np.testing.assert_allclose(rows[:, 2], 0.04 * s, rtol=0, atol=1e-15)
    assert np.array_equal(rows[:, 0], rows[:, 1])  # roll and pitch share one expression
    assert rows[0].tolist() == [0.0, 0.0, 0.0]
    assert np.max(np.abs(rows[:, 0])) == pytest.approx(a, rel=1e-6)
    assert np.max(np.abs(rows[:, 2])) == pytest.approx(0.04, rel=1e-6)
    assert SINE_AMPLITUDES == (a, a, 0.04)


def test_runs_and_modes_follow_the_spec():
    assert RUNS["pulse"].steps() == 26000 and RUNS["sine"].steps() == 40000
    assert RUNS["pulse"].steps(5e-4) == 52000
    assert MODES == {"joint": 1, "cascade": 2, "cascade_ff": 3}


def test_time_grid_is_multiplied_not_accumulated():
    """The reason for ``k * h``: accumulation drifts off the grid the Rust side uses."""
    acc = 0.0
    for _ in range(26000):
        acc += H
    assert acc != 26000 * H  # accumulated time is not on the grid...
    assert 26000 * H == 26.0  # ...the multiplied one is


# ---- synthetic trajectories ------------------------------------------------------------------




def test_plateau_error_uses_the_last_half_second_of_each_plateau():
    n = 26000
    t = grid(n)
    k = np.arange(n)
    err = np.full(n, 1.0)  # large everywhere outside the windows
    expected = []
    for j, end in enumerate(PLATEAU_ENDS):
        kend = int(round(end * 1000))
        window = (k >= kend - 500) & (k < kend)
        value = 1e-4 * (j + 1) * (1 + 0.5 * np.sin(k[window]))
        err[window] = value * np.where(k[window] % 2 == 0, 1, -1)  # sign must not matter
        expected.append(sum(abs(float(v)) for v in value) / 500)
    # the samples just outside each window must be excluded (end itself, end − 0.5 − h)
    assert err[5499] == 1.0 and err[6000] == 1.0
    assert plateau_error(t, err) == pytest.approx(max(expected), rel=1e-12)


def test_plateau_error_is_nan_when_a_plateau_is_missing():
    t = grid(20000)
    assert math.isnan(plateau_error(t, np.zeros_like(t)))


def test_rms_and_max_over_t_from_10s():
    n = 40000
    t = grid(n)
    e = np.where(t >= 10.0, 0.01 * np.sin(3.0 * t) + 0.002, 5.0)
    tail = [float(x) for x, tt in zip(e, t) if tt >= 10.0]
    rms = math.sqrt(sum(x * x for x in tail) / len(tail))
    mx = max(abs(x) for x in tail)
    got_rms, got_max = rms_and_max(t, e)
    assert got_rms == pytest.approx(rms, rel=1e-12)
    assert got_max == mx


def test_compute_metrics_pulse_uses_true_pose_not_measured():
    n = 26000
    t = grid(n)
    href = np.array([pulse_reference(x)[2] for x in t])
    traj = synthetic(
        n,
        heave_ref=href,
        heave_true=href - 0.004,  # 4 mm short everywhere
        heave=href,  # measured heave says "no error"; it must be ignored
        roll_true=np.full(n, math.radians(0.07)),
        pitch_true=np.full(n, -math.radians(0.16)),
        **{"q_ref[1]": 0.3, "q[1]": 0.3 - 2e-5, "q_ref[2]": 0.3, "q[2]": 0.3 + 3e-5, "q_ref[3]": 0.25, "q[3]": 0.25},
    )
    m = compute_metrics(traj, "pulse")
    assert m["plateau_error"]["heave"] == pytest.approx(0.004, rel=1e-9)
    assert m["plateau_error"]["roll"] == pytest.approx(math.radians(0.07), rel=1e-12)
    assert m["plateau_error"]["pitch"] == pytest.approx(math.radians(0.16), rel=1e-12)
    assert m["joint_plateau_error"] == pytest.approx([2e-5, 3e-5, 0.0], rel=1e-6, abs=1e-15)
    # RMS and max always (issue 13, item 2): over every row, reference − true pose
    assert m["rms_error"]["heave"] == pytest.approx(0.004, rel=1e-12)
    assert m["max_error"]["heave"] == pytest.approx(0.004, rel=1e-12)
    assert m["rms_error"]["roll"] == pytest.approx(math.radians(0.07), rel=1e-12)
    assert m["max_error"]["pitch"] == pytest.approx(math.radians(0.16), rel=1e-12)


def test_compute_metrics_sine():
    n = 40000
    t = grid(n)
    refs = np.array([sine_reference(x) for x in t])
    lag = np.array([sine_reference(x - 0.01) for x in t])  # 10 ms late
    cols = {}
    for i, a in enumerate(("roll", "pitch", "heave")):
        cols[f"{a}_ref"] = refs[:, i]
        cols[f"{a}_true"] = lag[:, i]
    m = compute_metrics(synthetic(n, **cols), "sine")
    # independent: a pure delay τ of A·sin(ωt) leaves the error 2A·sin(ωτ/2)·cos(ω(t − τ/2)),
    # whose mean square over [10, 40) is the closed-form integral below
    w, tau, t0, t1 = 0.82, 0.01, 10.0, 40.0
    mean_cos2 = 0.5 + (math.sin(2 * w * (t1 - tau / 2)) - math.sin(2 * w * (t0 - tau / 2))) / (4 * w * (t1 - t0))
    for a, amp in zip(("roll", "pitch", "heave"), SINE_AMPLITUDES):
        e_amp = 2 * amp * math.sin(w * tau / 2)
        assert m["max_error"][a] == pytest.approx(e_amp, rel=1e-4)
        assert m["rms_error"][a] == pytest.approx(e_amp * math.sqrt(mean_cos2), rel=1e-4)
    assert m["plateau_error"] is None


def test_compute_metrics_of_a_run_it_does_not_know_is_the_custom_layout():
    """Issue 13: any other run name is a custom run (RMS and max from t = 0, plateaus found in
    the reference), no longer an error; the detailed checks are in test_api.py."""
    n = 3000
    err = np.where(grid(n) < 1.0, 0.002, -0.001)
    m = compute_metrics(synthetic(n, heave_ref=np.zeros(n), heave_true=-err), "step")
    assert m["run"] == "step" and m["settle"] == 0.0
    assert m["rms_error"]["heave"] == pytest.approx(math.sqrt((1000 * 0.002**2 + 2000 * 0.001**2) / n), rel=1e-12)
    assert m["max_error"]["heave"] == 0.002
    assert m["plateau_error"]["heave"] == pytest.approx(0.001, rel=1e-12)  # one plateau 0–3 s: last 0.5 s


def _pulse_metrics(heave, roll, pitch, joints):
    return {"plateau_error": {"roll": roll, "pitch": pitch, "heave": heave}, "joint_plateau_error": joints}


def test_minimum_results_pass_and_fail_at_the_thresholds():
    good = {
        ("pulse", "joint"): _pulse_metrics(0.004, 0.0, 0.0, [5e-5, 5e-5, 9.9e-5]),
        ("pulse", "cascade"): _pulse_metrics(1.9e-4, math.radians(0.019), math.radians(0.0199), [0, 0, 0]),
        ("sine", "cascade_ff"): {"rms_error": {"roll": 0.049 * SINE_AMPLITUDES[0], "pitch": 0.0, "heave": 0.0019}},
    }
    crit = minimum_results(good)
    assert len(crit) == 4 + 3 + 3
    assert all(c.passed for c in crit), [c.describe() for c in crit if not c.passed]

    bad = {
        ("pulse", "joint"): _pulse_metrics(0.0019, 0.0, 0.0, [1.01e-4, 0.0, math.nan]),
        ("pulse", "cascade"): _pulse_metrics(2.1e-4, math.radians(0.021), 0.0, [0, 0, 0]),
        ("sine", "cascade_ff"): {"rms_error": {"roll": 0.051 * SINE_AMPLITUDES[0], "pitch": 0.0, "heave": 0.0021}},
    }
    failed = {(c.run, c.mode, c.quantity) for c in minimum_results(bad) if not c.passed}
    assert failed == {
        ("pulse", "joint", "joint 1 plateau error"),
        ("pulse", "joint", "joint 3 plateau error"),  # NaN never passes
        ("pulse", "joint", "heave plateau error"),
        ("pulse", "cascade", "heave plateau error"),
        ("pulse", "cascade", "roll plateau error"),
        ("sine", "cascade_ff", "roll RMS error / amplitude"),
        ("sine", "cascade_ff", "heave RMS error / amplitude"),
    }


def test_minimum_results_only_for_present_pairs():
    assert minimum_results({}) == []
    assert minimum_results({("sine", "joint"): {"rms_error": {}}}) == []


# ---- CSV, JSON, report -----------------------------------------------------------------------


def test_csv_round_trip_is_bit_exact(tmp_path):
    rng = np.random.default_rng(1)
    data = rng.normal(size=(50, len(COLUMNS))) * 10.0 ** rng.integers(-300, 300, size=(50, len(COLUMNS)))
    data[0, :] = [0.1 + 0.2, -0.0, 5e-324, 1.7976931348623157e308, 1 / 3] + [0.0] * (len(COLUMNS) - 5)
    path = Trajectory(data).write_csv(tmp_path / "x.csv")
    assert path.read_text().splitlines()[0] == CSV_HEADER
    back = Trajectory.read_csv(path)
    assert back.data.tobytes() == data.tobytes()


def test_csv_header_is_checked(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text(CSV_HEADER.replace("q[1]", "q1") + "\n" + ",".join(["0"] * len(COLUMNS)) + "\n")
    with pytest.raises(ValueError, match="header"):
        Trajectory.read_csv(p)


def test_csv_header_is_the_contract():
    assert CSV_HEADER == (
        "time,roll_ref,pitch_ref,heave_ref,roll,pitch,heave,roll_true,pitch_true,heave_true,"
        "q[1],q[2],q[3],q_ref[1],q_ref[2],q_ref[3],u[1],u[2],u[3]"
    )


def test_max_abs_diff_per_column_and_nan():
    a = Trajectory(np.zeros((3, len(COLUMNS))))
    b = Trajectory(np.zeros((3, len(COLUMNS))))
    b["u[2]"][1] = -2e-9
    b["roll"][2] = math.nan
    d = a.max_abs_diff(b)
    assert d["u[2]"] == 2e-9 and d["roll"] == math.inf and d["time"] == 0.0


def test_structured_array_has_the_columns():
    s = synthetic(5, **{"q[2]": 7.0}).to_structured()
    assert s.dtype.names == COLUMNS and s["q[2]"].tolist() == [7.0] * 5


def test_parse_cli_json_tolerates_surrounding_lines():
    text = 'note: running\n{"run": "pulse", "mode": "joint", "plateau_error": {"heave": 0.004}}\n'
    assert parse_json_output(text)["plateau_error"]["heave"] == 0.004


def test_tables_put_modes_side_by_side():
    metrics = {
        ("pulse", "joint"): _pulse_metrics(0.004, 0.0012, 0.0028, [1e-6, 2e-6, 3e-6]),
        ("pulse", "cascade"): _pulse_metrics(1e-5, 1e-6, 1e-6, [1e-6, 2e-6, 3e-6]),
    }
    txt = text_table(metrics)
    md = markdown_table(metrics)
    assert "joint" in txt.splitlines()[0] and "cascade_ff" in txt.splitlines()[0]
    heave = next(line for line in md.splitlines() if "heave plateau" in line)
    cells = [c.strip() for c in heave.strip("|").split("|")]
    assert cells == ["pulse: heave plateau error", "mm", "4", "0.01", "—"]


def test_main_reports_missing_artifacts(tmp_path, capsys):
    assert cli_main.main(["--fmu-dir", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    assert "PneumaticPlatform.fmu" in capsys.readouterr().err


# ---- plots -----------------------------------------------------------------------------------


def _fake_runs():
    n = 26000
    t = grid(n)
    href = np.array([pulse_reference(x)[2] for x in t])
    lagged = np.concatenate([np.zeros(300), href[:-300]])  # a crude 0.3 s lag
    pulse = {}
    for mode, offset in (("joint", 0.004), ("cascade", 0.0), ("cascade_ff", 0.0)):
        cols = {"heave_ref": href, "heave_true": lagged - offset, "roll_true": 0.001 * (mode == "joint"),
                "pitch_true": -0.0027 * (mode == "joint")}  # fmt: skip
        for i in (1, 2, 3):
            cols[f"q_ref[{i}]"] = 0.25 + href * (1 + 0.1 * i)
            cols[f"q[{i}]"] = 0.25 + lagged * (1 + 0.1 * i)
        pulse[mode] = synthetic(n, **cols)
    ns = 40000
    ts = grid(ns)
    refs = np.array([sine_reference(x) for x in ts])
    lag = np.array([sine_reference(x - 0.02) for x in ts])
    sine = {}
    for mode in ("cascade", "cascade_ff"):
        cols = {}
        for i, a in enumerate(("roll", "pitch", "heave")):
            cols[f"{a}_ref"] = refs[:, i]
            cols[f"{a}_true"] = lag[:, i] * (0.97 if mode == "cascade" else 1.0)
        sine[mode] = synthetic(ns, **cols)
    return pulse, sine


def test_plots_are_written(tmp_path):
    pulse, sine = _fake_runs()
    paths = [
        plots.fig10_joint_displacements(pulse["joint"], tmp_path / "fig10.png"),
        plots.fig11_heave_error(pulse, tmp_path / "fig11.png"),
        plots.fig12_sine_tracking(sine, tmp_path / "fig12.png"),
    ]
    for p in paths:
        head = p.read_bytes()[:8]
        assert head == b"\x89PNG\r\n\x1a\n", p
        assert p.stat().st_size > 20_000, p  # a real figure, not an empty canvas
