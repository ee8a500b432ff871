"""The results page (out/index.html) and the 3-D view of one run, in headless Chromium.

The page is built from real run output: the package's own runner (``python -m platform_cosim``)
runs the pulse for 5 s through the FMUs into a temporary out/, and the page writer reads it, as
``scripts/run-experiments`` does. Chromium (``scripts/setup-chromium``) loads the pages from
file:// with the network off (every request goes to the closed proxy 127.0.0.1:9) and WebGL on
SwiftShader; the viewer writes what it drew into ``#view-readout``, which ``--dump-dom`` reads:

* no console message (an uncaught error, a failed load, a console.error) but the GL driver's
  own performance notes;
* at three slider times the strokes of the drawn legs (read back from the leg meshes, through
  the page's kinematics from the run's true pose) equal the CSV's strokes ``q[i]`` (the Rust
  plant's, through the FMU) within 0.5 mm;
* screenshots of the 3-D view at those times differ where the pose differs, and are the same
  for the same time;
* ``platform view RUN.csv -o FILE`` (the Rust CLI) writes the same page for a CSV.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from conftest import REPO_ROOT, _require, PLANT_FMU
from platform_cosim.errors import PlatformError
from platform_cosim.masters.closed_loop import Trajectory
from platform_cosim.version import generation_tool
from platform_cosim.viewer import view
from platform_cosim.viewer.page import write_page

DIST = REPO_ROOT / "dist"
#: Three slider times of the 5 s pulse run: at home before the pulse, on the rising edge
#: (the platform moving at its speed limit), on the plateau.
TIMES = (1.0, 2.06, 4.5)
TOLERANCE = 0.5e-3  # m: the drawn strokes against the CSV's
WIDTH, HEIGHT = 1400, 1000
#: Console lines that are the GL driver's notes on SwiftShader, not the page's messages.
DRIVER_NOTE = re.compile(r"GL Driver Message|GPU stall due to ReadPixels")


def _chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        pytest.fail("headless Chromium is missing: run scripts/setup-chromium (apt-get install chromium)",
                    pytrace=False)
    return found


def _browse(url: str, *extra: str) -> subprocess.CompletedProcess:
    """Chromium on ``url``, offline (a closed proxy), WebGL on SwiftShader, console on stderr."""
    return subprocess.run(
        [_chromium(), "--headless=new", "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
         "--proxy-server=127.0.0.1:9", "--hide-scrollbars", "--enable-logging=stderr", "--v=0",
         f"--window-size={WIDTH},{HEIGHT}", "--virtual-time-budget=5000", *extra, url],
        capture_output=True, text=True, timeout=180,
    )


def _console(stderr: str) -> list[str]:
    lines = [line for line in stderr.splitlines() if ":CONSOLE" in line]
    return [line for line in lines if not DRIVER_NOTE.search(line)]


class _Readout(HTMLParser):
    def __init__(self):
        super().__init__()
        self.attrs = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id") == "view-readout":
            self.attrs = attrs


def _readout(path: Path, query: str) -> dict:
    """What the page drew at ``query`` (e.g. ``t=2&run=KEY``), with the console's messages."""
    result = _browse(f"{path.resolve().as_uri()}?{query}", "--dump-dom")
    parser = _Readout()
    parser.feed(result.stdout)
    assert parser.attrs is not None and "data-strokes" in parser.attrs, (
        f"{path.name}?{query}: the view drew nothing (exit {result.returncode}); console: "
        f"{_console(result.stderr)}; stderr tail: {result.stderr[-1500:]}")
    return {
        "time": float(parser.attrs["data-time"]),
        "strokes": json.loads(parser.attrs["data-strokes"]),
        "stage": [int(v) for v in parser.attrs["data-stage"].split(",")],
        "console": _console(result.stderr),
    }


def _screenshot(path: Path, query: str, png: Path, stage) -> np.ndarray:
    png.unlink(missing_ok=True)
    result = _browse(f"{path.resolve().as_uri()}?{query}", f"--screenshot={png}")
    assert png.is_file(), f"no screenshot (exit {result.returncode}): {result.stderr[-1500:]}"
    pixels = matplotlib.image.imread(png)[..., :3]
    x, y, w, h = stage
    assert y + h <= pixels.shape[0], f"the 3-D view ({stage}) is below the {pixels.shape} screenshot"
    return pixels[y:y + h, x:x + w]


@pytest.fixture(scope="module")
def out(tmp_path_factory, plant_path, controller_path):
    """A real out/: the runner's pulse run, 5 s, in two modes, through both FMU set-ups."""
    _require(DIST / "MotionSystem.fmu")
    out = tmp_path_factory.mktemp("out")
    result = subprocess.run(
        [sys.executable, "-m", "platform_cosim", "--fmu-dir", str(DIST), "--out", str(out),
         "--runs", "pulse", "--modes", "joint", "cascade", "--duration", "5"],
        capture_output=True, text=True, timeout=600,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "python"), "MPLBACKEND": "Agg"},
    )
    # 3: nothing failed, no minimum result checked (a shortened run).
    assert result.returncode == 3, f"the runner failed ({result.returncode}): {result.stderr[-2000:]}"
    assert (out / "pulse_cascade.csv").is_file() and (out / "pulse_cascade_motion_system.csv").is_file()
    return out


@pytest.fixture(scope="module")
def page(out) -> Path:
    return write_page(out, DIST)


def _run_data(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    found = re.search(r'<script type="application/json" id="run-data">(.*?)</script>', text, flags=re.S)
    assert found, f"{page.name} holds no run data"
    return json.loads(found.group(1))


def _csv_strokes(csv: Path, time: float) -> np.ndarray:
    traj = Trajectory.read_csv(csv)
    row = int(np.argmin(np.abs(traj.time - time)))
    assert abs(traj.time[row] - time) < 1e-6, f"{csv.name} has no row at t = {time}"
    return np.array([traj["q[1]"][row], traj["q[2]"][row], traj["q[3]"][row]])


def test_the_page_ties_the_runs_together_and_names_the_fmus_build(page, out):
    text = page.read_text(encoding="utf-8")
    for key in ("pulse_joint", "pulse_cascade", "pulse_cascade_motion_system"):
        assert f"id='run-{key}'" in text, f"the page holds no data of {key}"
    assert "<section id='s-pulse_cascade'" in text and "<section id='s-step_sizes'" in text
    # A study this out/ lacks is said to be missing, not left out.
    assert "Not in " in text and "robustness.md" in text
    tool = generation_tool(PLANT_FMU)
    assert tool.startswith("pneumatic-platform ") and tool in text
    # Everything is inside: no address on the network, no file but the PNGs and CSVs beside it.
    assert not re.search(r"""(src|href)\s*=\s*['"]?(https?:)?//""", text)
    for ref in re.findall(r"""src='([^']+)'""", text):
        assert (out / ref).is_file(), f"the page refers to {ref}, which out/ lacks"


def test_a_campaigns_summary_is_a_section_with_its_verdict(tmp_path):
    """A campaign run into out/campaigns/ (as scripts/run-experiments runs campaigns/demo.toml)
    gets a section: its figure, its summary table and a badge from the summary's requirements."""
    _require(DIST / "MotionSystem.fmu")
    out = tmp_path / "out"
    result = subprocess.run(
        [sys.executable, "-m", "platform_cosim.campaign", str(REPO_ROOT / "campaigns" / "demo.toml"), "--serial",
         "--limit", "2", "--no-progress", "--fmu-dir", str(DIST), "--out", str(out / "campaigns")],
        capture_output=True, text=True, timeout=600, env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode in (0, 1), f"the campaign failed ({result.returncode}): {result.stderr[-2000:]}"
    summary = json.loads((out / "campaigns" / "demo.summary.json").read_text())
    text = write_page(out, DIST).read_text(encoding="utf-8")
    section = re.search(r"<section id='s-campaign_demo'.*?</section>", text, flags=re.S)
    assert section, "the page has no section for out/campaigns/demo.summary.md"
    assert "src='campaigns/demo.png'" in section.group(0) and (out / "campaigns" / "demo.png").is_file()
    failing = sum(r["failing"] > 0 for r in summary["requirements"].values())
    badge = f"{failing} fail" if failing else f"{len(summary['requirements'])} pass"
    assert re.search(rf"href='#campaign_demo'><span>demo</span><span class='badge [a-z]+'>{badge}</span>", text), badge
    for name in summary["requirements"]:
        assert name.replace("<", "&lt;").replace(">", "&gt;") in section.group(0), name


def test_the_drawn_legs_have_the_csvs_strokes_and_the_page_logs_nothing(page, out):
    seen = []
    for time in TIMES:
        for key in ("pulse_cascade", "pulse_cascade_motion_system"):
            got = _readout(page, f"run={key}&t={time}")
            assert got["console"] == [], f"{key} at t = {time}: console messages {got['console']}"
            assert abs(got["time"] - time) < 1e-9, f"the slider went to {got['time']}, not {time}"
            want = _csv_strokes(out / f"{key}.csv", got["time"])
            error = np.abs(np.array(got["strokes"]) - want)
            assert error.max() < TOLERANCE, (
                f"{key} at t = {time}: drawn strokes {got['strokes']} vs the CSV's {want.tolist()} "
                f"({1e3 * error.max():.3f} mm apart)")
            seen.append(want)
    # The three times show different poses (the check above compared different strokes).
    assert np.ptp([s[0] for s in seen]) > 0.01


def test_screenshots_differ_where_the_pose_differs(page, out, tmp_path):
    stage = _readout(page, "run=pulse_cascade&t=1")["stage"]
    shots = {t: _screenshot(page, f"run=pulse_cascade&t={t}", tmp_path / f"{t}.png", stage) for t in TIMES}
    again = _screenshot(page, f"run=pulse_cascade&t={TIMES[0]}", tmp_path / "again.png", stage)
    assert np.array_equal(shots[TIMES[0]], again), "the same time drew two different pictures"
    # A WebGL picture, not a blank canvas: many shades.
    levels = np.round(shots[TIMES[0]] * 255).astype(np.uint8).reshape(-1, 3)
    assert len(np.unique(levels, axis=0)) > 200, "the 3-D view is (nearly) blank"
    for a, b in ((TIMES[0], TIMES[1]), (TIMES[1], TIMES[2]), (TIMES[0], TIMES[2])):
        changed = np.mean(np.any(np.abs(shots[a] - shots[b]) > 0.02, axis=2))
        assert changed > 0.002, f"t = {a} and t = {b}: the pose differs, the 3-D view hardly ({changed:.3%})"


def test_view_of_a_users_run_and_of_the_rust_cli(out, cli_path, tmp_path):
    csv = out / "pulse_cascade.csv"
    python_page = view(csv, tmp_path / "python.html", fmu_dir=DIST)
    rust_page = tmp_path / "rust.html"
    result = subprocess.run([str(cli_path), "view", str(csv), "-o", str(rust_page)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    for path in (python_page, rust_page):
        text = path.read_text(encoding="utf-8")
        assert not re.search(r"@[A-Z_]+@", text), f"{path.name}: a template marker is left"
        got = _readout(path, f"t={TIMES[1]}")
        assert got["console"] == [], f"{path.name}: console messages {got['console']}"
        want = _csv_strokes(csv, got["time"])
        assert np.abs(np.array(got["strokes"]) - want).max() < TOLERANCE, (path.name, got["strokes"], want)
    # The same data: the CSV thinned and rounded alike (the geometry: the FMU's declared values
    # in Python, the crate's plant defaults in Rust, the same numbers).
    runs = [_run_data(p) for p in (python_page, rust_page)]
    assert runs[0]["csv"] == runs[1]["csv"]
    for name, value in runs[1]["geometry"].items():
        assert np.allclose(runs[0]["geometry"][name], value, rtol=0, atol=1e-12), name
    # One page: the same template, viewer and renderer, only the run's data differs.
    strip = lambda t: re.sub(r'<script type="application/json" id="run-data">.*?</script>', "", t, flags=re.S)
    strip_meta = lambda t: re.sub(r"<title>.*?</title>", "", strip(t), flags=re.S)
    assert strip_meta(python_page.read_text()) == strip_meta(rust_page.read_text())


def test_a_malformed_csv_is_refused_with_its_row(out, cli_path, tmp_path):
    bad = tmp_path / "bad.csv"
    lines = (out / "pulse_cascade.csv").read_text().splitlines()
    cells = lines[5].split(",")
    lines[5] = ",".join(cells[:2] + ["x"] + cells[3:])
    bad.write_text("\n".join(lines[:50]) + "\n")
    result = subprocess.run([str(cli_path), "view", str(bad), "-o", str(tmp_path / "bad.html")],
                            capture_output=True, text=True)
    assert result.returncode == 2 and "line 6, column pitch_ref" in result.stderr, result.stderr
    with pytest.raises(PlatformError, match="bad.csv"):
        view(bad, tmp_path / "bad_py.html", fmu_dir=DIST)


def test_play_runs_the_slider_at_the_chosen_speed(out, tmp_path):
    """Play at x4 on a clock the test steps (performance.now and requestAnimationFrame
    replaced before the viewer loads): 5 frames 100 ms apart move the slider 2 s; paused, it
    stays; played past the end, it stops at the last row."""
    page = view(out / "pulse_cascade.csv", tmp_path / "play.html", fmu_dir=DIST)
    clock = """<head><script>
      var fakeNow = 0, frames = [];
      performance.now = function () { return fakeNow; };
      window.requestAnimationFrame = function (f) { frames.push(f); return frames.length; };
      function advance(ms) {
        fakeNow += ms; var due = frames; frames = []; due.forEach(function (f) { f(fakeNow); });
      }
    </script>"""
    script = """<script>
      var seen = [];
      var speed = document.querySelector('.pv-speed');
      speed.value = '4'; speed.dispatchEvent(new Event('change'));
      platformView.play();
      for (var k = 0; k < 5; k++) advance(100);
      seen.push(platformView.time());
      platformView.pause(); advance(100); advance(100);
      seen.push(platformView.time());
      platformView.play(); for (var k = 0; k < 100; k++) advance(100);
      seen.push(platformView.time());
      var o = document.createElement('div'); o.id = 'played'; o.textContent = JSON.stringify(seen);
      document.body.appendChild(o);
    </script></body>"""
    text = page.read_text(encoding="utf-8").replace("<head>", clock, 1).replace("</body>", script)
    page.write_text(text, encoding="utf-8")
    result = _browse(page.resolve().as_uri(), "--dump-dom")
    found = re.search(r'<div id="played">([^<]*)</div>', result.stdout)
    assert found, f"the page did not play: {_console(result.stderr)}"
    after_play, after_pause, at_end = json.loads(found.group(1))
    assert after_play == pytest.approx(2.0, abs=1e-9), after_play
    assert after_pause == after_play
    last = Trajectory.read_csv(out / "pulse_cascade.csv").time[-1]
    assert at_end == pytest.approx(last, abs=1e-9)


def test_the_geometry_is_the_plants_as_the_run_set_it():
    from platform_cosim.viewer.model_description import geometry

    declared = geometry(PLANT_FMU)
    assert declared["leg_length_offset"][0] != 0.0  # the as-built plant
    changed = geometry(PLANT_FMU, parameters={"leg_length_offset[1]": 0.0, "payload": 1.5})
    assert changed["leg_length_offset"] == [0.0] + declared["leg_length_offset"][1:]
    with pytest.raises(PlatformError, match="leg_lenght_offset"):
        geometry(PLANT_FMU, parameters={"leg_lenght_offset[1]": 0.0})


def test_the_wheel_carries_the_pages_assets():
    """Every file of platform_cosim/viewer/assets is package data of python/pyproject.toml, so an
    installed package writes the page (scripts/build-wheel lists them in the wheel)."""
    import tomllib
    from pathlib import PurePosixPath

    root = Path(__file__).resolve().parents[2] / "python"
    patterns = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["platform_cosim"]
    package = root / "platform_cosim"
    assets = [p for p in (package / "viewer" / "assets").rglob("*") if p.is_file()]
    assert len(assets) >= 8
    for path in assets:
        relative = PurePosixPath(path.relative_to(package).as_posix())
        assert any(relative.match(p) and len(relative.parts) == len(PurePosixPath(p).parts) for p in patterns), (
            f"{relative} is not package data of pyproject.toml")
