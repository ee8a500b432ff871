"""Issue 22's comparison table (``platform_cosim.cueing.comparison``): its figures are the
CLI's own (``platform cueing --json``), the bound comes from the cache or is left out, and the
markdown shows every algorithm and axis. The bump (the shortest manoeuvre) keeps it fast."""

from __future__ import annotations

import json
import subprocess

from conftest import REPO_ROOT

from platform_cosim.cueing.comparison import compare, markdown
from platform_cosim.cueing.metrics import AXES

CUES = REPO_ROOT / "tests" / "data" / "vehicle_cues"


def test_the_table_is_the_clis_figures_and_leaves_out_an_uncached_bound(cli_path, tmp_path):
    dist = tmp_path / "dist"
    dist.mkdir()
    results = compare(cli_path, CUES, dist, manoeuvres=("bump",), log=lambda s: None, cache_dir=tmp_path)
    row = results["bump"]
    assert row["bound"] is None  # no MotionSystem.fmu, no cache: shown as —, never solved
    out = subprocess.run([str(cli_path), "cueing", "--json", "--set", "gravity=9.81", "--set", "algorithm=2",
                          "--preview", "--vehicle", str(CUES / "bump.csv")], capture_output=True, text=True,
                         check=True).stdout
    m = json.loads(out)["manoeuvres"][0]
    assert row["predictive, preview"]["ratio"] == m["summed_perceived_error"] / m["summed_no_motion"]
    assert row["predictive, preview"]["axes"]["f_z"]["correlation"] == m["cueing"][2]["correlation"]
    # The preview helps the planner; the planner beats the washout (the shipped defaults).
    ratios = [row[k]["ratio"] for k in ("classical", "predictive", "predictive, preview")]
    assert ratios[0] > ratios[1] > ratios[2] > 0
    md = markdown(results)
    assert f"| bump | {ratios[0]:.3f} | {ratios[1]:.3f} | {ratios[2]:.3f} | — |" in md
    for axis in AXES:
        assert f"| bump | {axis} |" in md
    assert md.count("| bump |") == 1 + len(AXES)
