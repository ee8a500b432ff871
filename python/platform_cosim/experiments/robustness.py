"""The robustness sweep (issue 14): payload × mode × joint-controller design, through the FMUs.

    .venv/bin/platform-cosim robustness [--fmu-dir dist] [--out out]

For every joint-controller ``design`` (1 ``paper``: (7), (8); 2 ``robust``: ours), every plant
``payload`` (0.5, 1, 1.5, 2: the moving-mass ratio of SPEC §11) and every ``mode``, it runs the
paper's pulse and sine runs through the two-FMU loop at 1 ms (``master.simulate``, the SPEC §6
master) and records: heave, roll, pitch and joint plateau errors, the heave overshoot of the
pulses, the sine RMS error per axis as a percentage of its amplitude, and a verdict per
(design, payload, mode): ``end stop`` (a stroke reached 0 or the stroke), ``oscillates`` (a
pulse plateau's joint error does not decay, as in ``step_sizes``), ``failed`` (the plant
discarded a step) or ``stable``.

Then it checks the issue's requirements:

* robust design, every payload: stable in every mode; pulse/cascade heave plateau error
  < 0.2 mm; pulse heave overshoot ≤ 20 % in every mode; sine/cascade_ff RMS < 2 % of the
  amplitude on every axis;
* paper design, payload 1 (the default): pulse/cascade_ff heave overshoot no larger than
  pulse/joint's, plateau errors < 0.01 mm (task axes and joints), sine/cascade_ff RMS < 1 %.

Writes ``out/robustness.json``, ``out/robustness.md`` and the plot ``out/robustness.png``;
exits 1 if a requirement fails.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir
from ..masters.fmu import load_fmu
from ..masters.closed_loop import simulate
from .metrics import AXES, SINE_AMPLITUDES, compute_metrics
from .references import MODES
from ..reports.tables import print_verdict
from .step_sizes import hit_end_stop, oscillates

PLANT_FILE = "PneumaticPlatform.fmu"
CONTROLLER_FILE = "CascadeController.fmu"
DESIGNS = {"paper": 1, "robust": 2}
PAYLOADS = (0.5, 1.0, 1.5, 2.0)
MODE_NAMES = tuple(MODES)
RUNS = ("pulse", "sine")

# The requirements (issue 14).
ROBUST_CASCADE_PLATEAU_MM = 0.2
ROBUST_OVERSHOOT_PCT = 20.0
ROBUST_SINE_RMS_PCT = 2.0
FF_PLATEAU_MM = 0.01
FF_SINE_RMS_PCT = 1.0


def run_case(plant, controller, design: str, payload: float, mode: str) -> dict:
    """Both runs of one (design, payload, mode): metrics and verdict."""
    row = {"design": design, "payload": payload, "mode": mode}
    trajs = {}
    for run in RUNS:
        try:
            trajs[run] = simulate(
                plant,
                controller,
                run,
                mode,
                plant_parameters={"payload": payload},
                controller_parameters={"design": DESIGNS[design]},
                tag=f"_{design}_{payload}_{mode}_{run}",
            )
        except Exception as e:  # a discarded step: fmpy raises
            row["verdict"] = "failed"
            row["error"] = f"{run}: {e}"
            return row
    pulse = compute_metrics(trajs["pulse"], "pulse")
    sine = compute_metrics(trajs["sine"], "sine")
    row["pulse"] = {
        "heave_plateau_mm": 1e3 * pulse["plateau_error"]["heave"],
        "roll_plateau_deg": math.degrees(pulse["plateau_error"]["roll"]),
        "pitch_plateau_deg": math.degrees(pulse["plateau_error"]["pitch"]),
        "joint_plateau_mm": [1e3 * e for e in pulse["joint_plateau_error"]],
        "heave_overshoot_pct": pulse["heave_overshoot_pct"],
    }
    row["sine"] = {
        "rms_pct": {a: 100.0 * sine["rms_error"][a] / amp for a, amp in zip(AXES, SINE_AMPLITUDES)},
    }
    if any(hit_end_stop(t) for t in trajs.values()):
        row["verdict"] = "end stop"
    elif oscillates(trajs["pulse"]):
        row["verdict"] = "oscillates"
    else:
        row["verdict"] = "stable"
    return row


def sweep(plant, controller, designs=tuple(DESIGNS), payloads=PAYLOADS, modes=MODE_NAMES, log=print) -> list[dict]:
    rows = []
    for design in designs:
        for payload in payloads:
            for mode in modes:
                started = time.perf_counter()
                row = run_case(plant, controller, design, payload, mode)
                row["wall_time_s"] = time.perf_counter() - started
                rows.append(row)
                if log:
                    log(f"{design:6s} payload {payload:<4g} {mode:10s}: {summary(row)}")
    return rows


def summary(row: dict) -> str:
    if "pulse" not in row:
        return f"{row['verdict']} ({row.get('error', '')})"
    p, s = row["pulse"], row["sine"]["rms_pct"]
    return (
        f"{row['verdict']}; pulse heave plateau {p['heave_plateau_mm']:.4g} mm, overshoot "
        f"{p['heave_overshoot_pct']:.3g} %; sine RMS {s['roll']:.3g} / {s['pitch']:.3g} / {s['heave']:.3g} %"
    )


def find(rows, design, payload, mode):
    for r in rows:
        if r["design"] == design and r["payload"] == payload and r["mode"] == mode:
            return r
    return None


def requirements(rows: list[dict]) -> list[tuple[str, bool, str]]:
    """(what, passed, measured) for every requirement whose rows are present."""
    out = []
    for payload in PAYLOADS:
        for mode in MODE_NAMES:
            r = find(rows, "robust", payload, mode)
            if r is None:
                continue
            out.append((f"robust, payload {payload:g}, {mode}: stable", r["verdict"] == "stable", r["verdict"]))
            if "pulse" not in r:
                continue
            os_pct = r["pulse"]["heave_overshoot_pct"]
            out.append((f"robust, payload {payload:g}, pulse/{mode}: heave overshoot <= {ROBUST_OVERSHOOT_PCT:g} %",
                        os_pct <= ROBUST_OVERSHOOT_PCT, f"{os_pct:.3g} %"))
            if mode == "cascade":
                e = r["pulse"]["heave_plateau_mm"]
                out.append((f"robust, payload {payload:g}, pulse/cascade: heave plateau error < {ROBUST_CASCADE_PLATEAU_MM:g} mm",
                            e < ROBUST_CASCADE_PLATEAU_MM, f"{e:.4g} mm"))
            if mode == "cascade_ff":
                worst = max(r["sine"]["rms_pct"].values())
                out.append((f"robust, payload {payload:g}, sine/cascade_ff: RMS < {ROBUST_SINE_RMS_PCT:g} % on every axis",
                            worst < ROBUST_SINE_RMS_PCT, f"worst {worst:.3g} %"))
    joint, ff = find(rows, "paper", 1.0, "joint"), find(rows, "paper", 1.0, "cascade_ff")
    if joint is not None and ff is not None and "pulse" in joint and "pulse" in ff:
        a, b = ff["pulse"]["heave_overshoot_pct"], joint["pulse"]["heave_overshoot_pct"]
        out.append(("paper, payload 1, pulse/cascade_ff: heave overshoot <= pulse/joint's", a <= b, f"{a:.4g} % vs {b:.4g} %"))
        p = ff["pulse"]
        worst = max([p["heave_plateau_mm"]] + p["joint_plateau_mm"])
        out.append((f"paper, payload 1, pulse/cascade_ff: heave and joint plateau errors < {FF_PLATEAU_MM:g} mm",
                    worst < FF_PLATEAU_MM, f"worst {worst:.3g} mm"))
        worst = max(ff["sine"]["rms_pct"].values())
        out.append((f"paper, payload 1, sine/cascade_ff: RMS < {FF_SINE_RMS_PCT:g} % on every axis",
                    worst < FF_SINE_RMS_PCT, f"worst {worst:.3g} %"))
    return out


def markdown(rows: list[dict]) -> str:
    lines = [
        "| design | payload | mode | verdict | pulse: heave plateau error | pulse: roll / pitch plateau error | "
        "pulse: joint plateau errors | pulse: heave overshoot | sine: RMS / amplitude (roll / pitch / heave) |",
        "|---|---:|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        if "pulse" not in r:
            lines.append(f"| {r['design']} | {r['payload']:g} | {r['mode']} | {r['verdict']} | | | | | |")
            continue
        p, s = r["pulse"], r["sine"]["rms_pct"]
        joints = " / ".join(f"{e:.3g}" for e in p["joint_plateau_mm"])
        lines.append(
            f"| {r['design']} | {r['payload']:g} | {r['mode']} | {r['verdict']} | {p['heave_plateau_mm']:.4g} mm | "
            f"{p['roll_plateau_deg']:.3g}° / {p['pitch_plateau_deg']:.3g}° | {joints} mm | {p['heave_overshoot_pct']:.3g} % | "
            f"{s['roll']:.3g} / {s['pitch']:.3g} / {s['heave']:.3g} % |"
        )
    return "\n".join(lines)


def plot(rows: list[dict], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(16.5, 8.5), sharex=True, layout="constrained")
    colors = {"joint": "tab:red", "cascade": "tab:blue", "cascade_ff": "tab:green"}
    for row_i, design in enumerate(DESIGNS):
        ax_os, ax_pe, ax_rms = axes[row_i]
        for mode in MODE_NAMES:
            pts = [find(rows, design, m, mode) for m in PAYLOADS]
            pts = [(r["payload"], r) for r in pts if r is not None]
            ok = [(m, r) for m, r in pts if "pulse" in r]
            if not ok:
                continue
            ms = [m for m, _ in ok]
            stable = [r["verdict"] == "stable" for _, r in ok]
            kw = dict(color=colors[mode], label=mode, marker="o")
            ax_os.plot(ms, [r["pulse"]["heave_overshoot_pct"] for _, r in ok], **kw)
            ax_pe.semilogy(ms, [max(r["pulse"]["heave_plateau_mm"], 1e-6) for _, r in ok], **kw)
            ax_rms.semilogy(ms, [max(max(r["sine"]["rms_pct"].values()), 1e-4) for _, r in ok], **kw)
            for m, (_, r), st in zip(ms, ok, stable):
                if not st:
                    for ax, v in ((ax_os, r["pulse"]["heave_overshoot_pct"]),):
                        ax.annotate(r["verdict"], (m, v), xytext=(6, 0), textcoords="offset points", va="center",
                                    fontsize=7, color=colors[mode])
                    ax_pe.plot([m], [max(r["pulse"]["heave_plateau_mm"], 1e-6)], "x", color="black", ms=10)
        ax_os.axhline(ROBUST_OVERSHOOT_PCT, color="black", lw=0.8, ls="--")
        ax_pe.axhline(ROBUST_CASCADE_PLATEAU_MM, color="black", lw=0.8, ls="--")
        ax_rms.axhline(ROBUST_SINE_RMS_PCT, color="black", lw=0.8, ls="--")
        ax_os.set_ylabel(f"{design}: pulse heave overshoot [%]")
        ax_pe.set_ylabel(f"{design}: pulse heave plateau error [mm]")
        ax_rms.set_ylabel(f"{design}: sine worst-axis RMS / amplitude [%]")
        for ax in (ax_os, ax_pe, ax_rms):
            ax.grid(True, alpha=0.3, which="both")
    for ax in axes[-1]:
        ax.set_xlabel("payload (moving-mass ratio m)")
        ax.set_xticks(PAYLOADS)
        ax.set_xlim(PAYLOADS[0] - 0.15, PAYLOADS[-1] + 0.3)  # room for the verdict annotations
    # one legend for the six axes (the same modes everywhere), outside the data, right of the plots
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right upper", fontsize=9)
    fig.suptitle("Robustness sweep through the FMUs: payload × mode × design (x: not stable; dashed: the robust design's bounds)")
    fig.get_layout_engine().set(rect=(0.0, 0.045, 1.0, 0.955))
    fig.text(0.5, 0.005, "Worst pulse heave overshoot, pulse heave plateau error and worst-axis sine RMS error per payload, "
             "mode and joint-controller design (two-FMU loop, 1 ms); dashed: the robust design's bounds.",
             ha="center", va="bottom", fontsize=9, gid="caption")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim robustness", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmu-dir", type=Path, default=None, help=FMU_DIR_HELP)
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory (default: out)")
    args = parser.parse_args(argv)
    args.fmu_dir = runner_fmu_dir(args.fmu_dir, (PLANT_FILE, CONTROLLER_FILE))
    paths = [args.fmu_dir / PLANT_FILE, args.fmu_dir / CONTROLLER_FILE]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        print("error: missing artifact(s): " + ", ".join(missing), file=sys.stderr)
        return 2
    plant, controller = (load_fmu(p) for p in paths)
    rows = sweep(plant, controller)
    checks = requirements(rows)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    (out / "robustness.json").write_text(json.dumps(
        {"rows": rows, "requirements": [{"what": w, "passed": p, "measured": m} for w, p, m in checks]}, indent=2) + "\n")
    md = ["# Robustness sweep: payload × mode × design, through the FMUs (two-FMU loop, 1 ms)", "",
          "Error = reference − true pose; plateau error and sine RMS as in docs/specification.md §6; overshoot: "
          "`metrics.pulse_overshoot` (heave, worst of the six edges, % of the step).", "",
          markdown(rows), "", "## Requirements (issue 14)", ""]
    md += [f"- {'PASS' if p else 'FAIL'}  {w}: {m}" for w, p, m in checks]
    (out / "robustness.md").write_text("\n".join(md) + "\n")
    png = plot(rows, out / "robustness.png")
    from ..view.study_runs import write_robustness_runs  # the results page's representative runs

    write_robustness_runs(plant, controller, rows, DESIGNS, out)
    return print_verdict(checks, [out / "robustness.json", out / "robustness.md", png], "robustness")


if __name__ == "__main__":
    sys.exit(main())
