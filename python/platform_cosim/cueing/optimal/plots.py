"""The figure of a drive's bound: per axis, the perceived cue of the vehicle, of the bound
(verified through MotionSystem) and, when given, of the classical washout (the cueing chain);
no motion perceives 0 on every axis (f_z − g). Below, the bound's strokes against the stops."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import metrics as cm  # noqa: E402

DEG = 180.0 / math.pi
LABELS = {"f_x": "f_x [m/s²]", "f_y": "f_y [m/s²]", "f_z": "f_z − g [m/s²]", "omega_x": "ω_x [°/s]", "omega_y": "ω_y [°/s]"}


def build_bound_figure(rec: dict, title: str, classical: dict | None = None, classical_ratio: float | None = None,
                       stroke: float = 0.5, margin: float = 0.01):
    """``rec``: a record of :func:`.store.bound_for`; ``classical``: per axis the washout's
    perceived cue (the chain's ``platform_felt`` simulator side), same sampling."""
    fv, fb = np.asarray(rec["felt_vehicle"]), np.asarray(rec["felt_bound"])
    n = len(fv)
    t = np.arange(n) * rec.get("period", 0.01)
    fig, axes = plt.subplots(6, 1, figsize=(11.5, 13), sharex=True)
    for a, axis in enumerate(cm.AXES):
        ax = axes[a]
        k = DEG if axis.startswith("omega") else 1.0
        ax.plot(t, k * fv[:, a], color="black", lw=1.6, label="vehicle")
        if classical is not None and axis in classical:
            c = np.asarray(classical[axis])[:n]
            ax.plot(t[:len(c)], k * c, color="tab:orange", lw=1.2, ls="--", label="classical washout")
        ax.plot(t, k * fb[:, a], color="tab:blue", lw=1.3, label="bound (verified)")
        ax.axhline(0.0, color="grey", lw=0.8, ls=":", label="no motion")
        ax.set_ylabel("perceived\n" + LABELS[axis])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    ax = axes[5]
    q = np.asarray(rec["strokes"])
    for i, color in enumerate(("tab:blue", "tab:orange", "tab:green")):
        ax.plot(t, 1e3 * q[:, i], color=color, lw=1.3, label=f"q[{i + 1}] (bound)")
    ax.axhline(0.0, color="red", lw=1.2, label="end stops")
    ax.axhline(1e3 * stroke, color="red", lw=1.2)
    ax.axhline(1e3 * margin, color="red", lw=0.8, ls="--", label="10 mm margin")
    ax.axhline(1e3 * (stroke - margin), color="red", lw=0.8, ls="--")
    ax.set_ylim(-20, 1e3 * stroke + 20)
    ax.set_ylabel("stroke [mm]")
    ax.set_xlabel("time [s]")
    ax.set_xlim(0, float(t[-1]))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    versus = f", classical washout {classical_ratio:.2f}" if classical_ratio is not None else ""
    fig.suptitle(f"The bound — {title}: summed perceived error {rec['ratio']:.3f} of no motion{versus}", fontsize=12)
    s = rec["safety"]
    fig.text(0.01, 0.005, f"Bound verified through MotionSystem.fmu at 1 ms. Peak stroke {1e3 * s['peak_stroke_used']:.0f} mm "
             f"from home, peak leg speed {s['peak_leg_speed']:.2f} m/s, {s['stroke_margin_violations']} margin / "
             f"{s['speed_violations']} speed violations, {s['end_stop_contacts']} end-stop contacts.", fontsize=8.5)
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    return fig


def bound_figure(rec: dict, path: str | Path, title: str, **kwargs) -> Path:
    fig = build_bound_figure(rec, title, **kwargs)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
