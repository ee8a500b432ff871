"""One figure per manoeuvre of the cueing evaluation (matplotlib, Agg): perceived specific force
and angular velocity (vehicle vs simulator), the platform's pose, the strokes against their
limits. Legends sit outside the axes, right of the data; the references (``*_ref``, dotted)
are drawn above the platform's curves; a one-line caption below."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"f_x": "tab:blue", "f_y": "tab:orange", "f_z": "tab:green", "omega_x": "tab:purple", "omega_y": "tab:brown"}
DEG = 180.0 / math.pi


def _legend(ax) -> None:
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)


def build_manoeuvre_figure(run, result: dict, title: str, stroke: float = 0.5, margin: float = 0.01):
    """The figure of one manoeuvre (not saved; :func:`manoeuvre_figure` writes it)."""
    t = run.time
    felt = result["platform_felt"]
    mot = run.component("motion")
    cue = run.component("cueing")
    fig, axes = plt.subplots(4, 1, figsize=(11.5, 11), sharex=True)
    ax = axes[0]
    for axis in ("f_x", "f_y", "f_z"):
        v, s = felt[axis]
        ax.plot(t, v, color=COLORS[axis], lw=1.6, label=f"{axis}{' − g' if axis == 'f_z' else ''} vehicle")
        ax.plot(t, s, color=COLORS[axis], lw=1.2, ls="--", label=f"{axis}{' − g' if axis == 'f_z' else ''} simulator")
    ax.set_ylabel("perceived specific\nforce [m/s²]")
    ax.grid(True, alpha=0.3)
    _legend(ax)
    ax = axes[1]
    for axis in ("omega_x", "omega_y"):
        v, s = felt[axis]
        ax.plot(t, DEG * v, color=COLORS[axis], lw=1.6, label=f"{axis} vehicle")
        ax.plot(t, DEG * s, color=COLORS[axis], lw=1.2, ls="--", label=f"{axis} simulator")
    ax.set_ylabel("perceived angular\nvelocity [°/s]")
    ax.grid(True, alpha=0.3)
    _legend(ax)
    ax = axes[2]
    ax.plot(t, DEG * mot["roll_true"], color="tab:purple", lw=1.6, label="roll (platform)")
    ax.plot(t, DEG * cue["roll_ref"], color="tab:purple", lw=1.0, ls=":", zorder=3, label="roll_ref")
    ax.plot(t, DEG * mot["pitch_true"], color="tab:brown", lw=1.6, label="pitch (platform)")
    ax.plot(t, DEG * cue["pitch_ref"], color="tab:brown", lw=1.0, ls=":", zorder=3, label="pitch_ref")
    ax.set_ylabel("platform roll,\npitch [°]")
    ax.grid(True, alpha=0.3)
    twin = ax.twinx()
    twin.plot(t, 1e3 * mot["heave_true"], color="tab:green", lw=1.4, label="heave (platform)")
    twin.plot(t, 1e3 * cue["heave_ref"], color="tab:green", lw=1.0, ls=":", zorder=3, label="heave_ref")
    twin.set_ylabel("heave [mm]")
    handles = ax.get_legend_handles_labels()
    handles2 = twin.get_legend_handles_labels()
    ax.legend(handles[0] + handles2[0], handles[1] + handles2[1], loc="center left", bbox_to_anchor=(1.13, 0.5),
              fontsize=8, frameon=False)
    ax = axes[3]
    sides = {1: " (front)", 2: " (rear right)", 3: " (rear left)"}
    for i, color, ls in zip((1, 2, 3), ("tab:blue", "tab:orange", "tab:green"), ("-", "--", "-.")):
        ax.plot(t, 1e3 * mot[f"q[{i}]"], color=color, lw=1.4, ls=ls, label=f"q[{i}]{sides[i]}")
    ax.axhline(0.0, color="red", lw=1.2, label="end stops 0 / 500 mm")
    ax.axhline(1e3 * stroke, color="red", lw=1.2)
    ax.axhline(1e3 * margin, color="red", lw=0.8, ls="--", label="guard limits (10 mm margin)")
    ax.axhline(1e3 * (stroke - margin), color="red", lw=0.8, ls="--")
    ax.set_ylim(-20, 1e3 * stroke + 20)
    ax.set_ylabel("stroke [mm]")
    ax.set_xlabel("time [s]")
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.grid(True, alpha=0.3)
    _legend(ax)
    w = result["workspace"]
    fig.suptitle(f"Motion cueing — {title}", fontsize=12)
    caption = (f"Solid: vehicle (commonroad mb at the driver's head); dashed: simulator (platform's true motion). "
               f"Peak stroke {w['peak_stroke_used'] * 1e3:.0f} mm from home, guard active {w['guard_active_time']:.2f} s, "
               f"{w['end_stop_contacts']} end-stop contacts.")
    fig.text(0.01, 0.005, caption, fontsize=8.5, gid="caption")
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    return fig


def manoeuvre_figure(run, result: dict, path: str | Path, title: str, stroke: float = 0.5, margin: float = 0.01) -> Path:
    """Writes :func:`build_manoeuvre_figure` to ``path``."""
    fig = build_manoeuvre_figure(run, result, title, stroke, margin)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
