"""The figures of ``docs/controller-design.md``, recomputed.

    .venv/bin/platform-cosim design-figures [--fmu-dir dist] [--out docs/figures]

* ``loop_gain.png``: the digital joint loops' open-loop frequency response (plant by exact
  ZOH, controller by Tustin, 1 ms), both designs, payloads 0.5, 1, 1.5, 2: computed here with
  numpy from the transfer functions, independently of the Rust analysis
  (``platform analyze`` prints the margins of the same loops);
* ``pulse_responses.png``: the first heave pulse through the FMUs (two-FMU loop, 1 ms): the
  paper's design in joint and cascade_ff mode at payload 1, and both designs at payload 2;
* ``robustness.png``: the sweep of ``platform_cosim.experiments.robustness`` (copied from ``--sweep``
  if given, else not written).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import numpy as np

from ..fmu_files import FMU_DIR_HELP, runner_fmu_dir

T = 1e-3
ACTUATORS = {"actuator 1": (246.0, 7.73, 253.0), "actuators 2, 3": (2008.0, 7.28, 1349.0)}
# (gain, num_b1, num_b0, zero, den_a1, den_a0) of each design, per actuator type.
DESIGNS = {
    "paper": {"actuator 1": (265.0, 7.726, 253.0, 3.03, 146.7, 6267.0),
              "actuators 2, 3": (32.0, 7.726, 1349.0, 3.03, 146.7, 6267.0)},
    "robust": {"actuator 1": (850.0, 8.8, 121.0, 0.8, 220.0, 12100.0),
               "actuators 2, 3": (850.0, 13.0, 676.0, 0.6, 260.0, 67600.0)},
}
PAYLOADS = (0.5, 1.0, 1.5, 2.0)


def _expm(m: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(m, np.inf)
    squarings = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    a = m / 2.0**squarings
    result, term = np.eye(len(m)), np.eye(len(m))
    for k in range(1, 30):
        term = term @ a / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def plant_response(b0: float, c1: float, c0: float, m: float, w: np.ndarray) -> np.ndarray:
    """ZOH discretisation of (b0/m) / (s (s² + c1/m s + c0/m)) at e^{jωT}."""
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -c0 / m, -c1 / m]])
    b = np.array([[0.0], [0.0], [b0 / m]])
    aug = np.zeros((4, 4))
    aug[:3, :3], aug[:3, 3:] = a * T, b * T
    e = _expm(aug)
    ad, bd = e[:3, :3], e[:3, 3:]
    c = np.array([[1.0, 0.0, 0.0]])
    z = np.exp(1j * w * T)
    return np.array([(c @ np.linalg.solve(zz * np.eye(3) - ad, bd))[0, 0] for zz in z])


def controller_response(coeffs, w: np.ndarray) -> np.ndarray:
    """Tustin of gain (s² + b1 s + b0)(s + zero) / (s (s² + a1 s + a0)) at e^{jωT}."""
    g, b1, b0, zero, a1, a0 = coeffs
    z = np.exp(1j * w * T)
    s = (2.0 / T) * (z - 1.0) / (z + 1.0)
    return g * (s * s + b1 * s + b0) * (s + zero) / (s * (s * s + a1 * s + a0))


def loop_gain_figure(path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = np.logspace(-1, np.log10(0.999 * np.pi / T), 1500)
    fig, axes = plt.subplots(2, 4, figsize=(17, 7.5), sharex=True)
    colors = dict(zip(PAYLOADS, ("tab:green", "tab:blue", "tab:orange", "tab:red")))
    for col, (design, per_actuator) in enumerate(DESIGNS.items()):
        for k, (name, (b0, c1, c0)) in enumerate(ACTUATORS.items()):
            ax_mag, ax_ph = axes[0, 2 * col + k], axes[1, 2 * col + k]
            for m in PAYLOADS:
                loop = plant_response(b0, c1, c0, m, w) * controller_response(per_actuator[name], w)
                ax_mag.semilogx(w, 20 * np.log10(np.abs(loop)), color=colors[m], label=f"payload {m:g}")
                ax_ph.semilogx(w, np.degrees(np.unwrap(np.angle(loop))), color=colors[m])
            ax_mag.axhline(0.0, color="black", lw=0.7)
            ax_ph.axhline(-180.0, color="black", lw=0.7)
            ax_ph.axhline(-135.0, color="black", lw=0.5, ls=":")
            ax_mag.set_ylim(-60, 80)
            ax_ph.set_ylim(-450, 0)
            ax_mag.set_title(f"{design}: {name}")
            ax_mag.set_ylabel("|L| [dB]")
            ax_ph.set_ylabel("arg L [deg] (dotted: 45° margin)")
            ax_ph.set_xlabel("ω [rad/s]")
            for ax in (ax_mag, ax_ph):
                ax.grid(True, which="both", alpha=0.3)
            ax_mag.legend(fontsize=7)
    fig.suptitle("Digital joint loops L = P_zoh·C_tustin (1 ms), plant coefficients divided by the payload")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def pulse_figure(fmu_dir: Path, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..masters.fmu import load_fmu
    from ..masters.closed_loop import simulate

    plant = load_fmu(fmu_dir / "PneumaticPlatform.fmu")
    controller = load_fmu(fmu_dir / "CascadeController.fmu")
    cases = [
        ("paper, payload 1, joint", 1.0, 1, "joint", "tab:red"),
        ("paper, payload 1, cascade_ff", 1.0, 1, "cascade_ff", "tab:green"),
        ("paper, payload 2, cascade", 2.0, 1, "cascade", "tab:gray"),
        ("robust, payload 2, joint", 2.0, 2, "joint", "tab:orange"),
        ("robust, payload 2, cascade", 2.0, 2, "cascade", "tab:blue"),
        ("robust, payload 2, cascade_ff", 2.0, 2, "cascade_ff", "tab:purple"),
    ]
    fig, ax = plt.subplots(figsize=(10, 5))
    for label, payload, design, mode, color in cases:
        traj = simulate(plant, controller, "pulse", mode, duration=6.0,
                        plant_parameters={"payload": payload}, controller_parameters={"design": design})
        ax.plot(traj.time, 1e3 * traj["heave_true"], color=color, label=label, lw=1.2)
    ax.plot(traj.time, 1e3 * traj["heave_ref"], color="black", ls="--", lw=0.8, label="reference")
    ax.set_xlim(1.5, 6.0)
    ax.set_ylim(-15, 60)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("true heave [mm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title("First pulse through the FMUs (two-FMU loop, 1 ms)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="platform-cosim design-figures", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmu-dir", type=Path, default=None, help=FMU_DIR_HELP)
    parser.add_argument("--out", type=Path, default=Path("docs/figures"), help="output directory (default: docs/figures)")
    parser.add_argument("--sweep", type=Path, default=None, help="robustness.png of a sweep to copy")
    args = parser.parse_args(argv)
    args.fmu_dir = runner_fmu_dir(args.fmu_dir, ("PneumaticPlatform.fmu", "CascadeController.fmu"))
    print(loop_gain_figure(args.out / "loop_gain.png"))
    print(pulse_figure(args.fmu_dir, args.out / "pulse_responses.png"))
    if args.sweep is not None:
        target = args.out / "robustness.png"
        shutil.copyfile(args.sweep, target)
        print(target)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
