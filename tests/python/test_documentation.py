"""Every FMU's ``documentation/index.html``, as shipped in ``dist/*.fmu``: it parses as
well-formed markup, has the equations, wiring and communication-step sections, names every
parameter of its modelDescription.xml with the range declared there, and renders in headless
Chromium to a screenshot that is not blank.

The screenshots are kept in ``out/documentation/<model>.png`` for a person to look at.
Chromium is the Debian package ``chromium``; ``scripts/setup-chromium`` installs it. Without
it this test fails (the suite turns skips into failures) with that instruction.
"""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from conftest import REPO_ROOT

MODELS = ["PneumaticPlatform", "CascadeController", "MotionSystem", "MotionCueing"]
WIDTH, HEIGHT = 1200, 3000
OUT = REPO_ROOT / "out" / "documentation"

# What each page must explain, beyond its sections: the equations with their parameters'
# names, as docs/specification.md has them.
MUST_CONTAIN = {
    "PneumaticPlatform": ["b0[i]/m", "c0[i]/m", "u_max", "v_max", "leg_length_offset[i]",
                          "K_M_heave", "sigma_roll", "payload", "1 ms", "3 ms"],
    "CascadeController": ["jc_gain[i]", "jc_zero[i]", "jc_den_a1[i]", "rjc_gain[i]", "Tustin",
                          "T_inner", "T_outer · K_I", "eq. 16", "cascade_ff", "3 ms"],
    "MotionSystem": ["b0[i]/m", "jc_gain[i]", "T_outer · K_I", "Any communication step"],
    "MotionCueing": ["omega_tilt", "zeta_tilt", "omega_roll", "omega_pitch", "zeta_rotation",
                     "omega_heave", "omega_heave_break", "tilt_rate_max", "tilt_acceleration_max",
                     "k_f", "k_z", "k_omega", "stroke_margin", "rate_fraction", "guard_knee",
                     "T_cueing", "ISO 8855"],
}
SECTIONS = ["Model and equations", "Wiring", "Communication step", "Connectors",
            "Parameters and valid ranges"]


def _fmu(model: str) -> Path:
    path = REPO_ROOT / "dist" / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"missing {path}: build the FMUs with "
                    "`cargo run --release -p fmu-build -- --platforms linux64`", pytrace=False)
    return path


def _read(model: str) -> tuple[str, ET.Element]:
    with zipfile.ZipFile(_fmu(model)) as archive:
        page = archive.read("documentation/index.html").decode("utf-8")
        description = ET.fromstring(archive.read("modelDescription.xml"))
    return page, description


def _text(element: ET.Element) -> str:
    return "".join(element.itertext())


def _parse(page: str) -> ET.Element:
    """The page as XML: every element closed, only the entities XML knows (plus numeric)."""
    assert page.startswith("<!DOCTYPE html>\n")
    body = page.removeprefix("<!DOCTYPE html>\n")
    try:
        return ET.fromstring(body)
    except ET.ParseError as error:  # the message says where
        pytest.fail(f"the page is not well-formed: {error}")


def _parameter_rows(root: ET.Element) -> dict[str, list[str]]:
    rows = {}
    for tr in root.iter("tr"):
        cells = [_text(td).strip() for td in tr.findall("td")]
        if len(cells) == 6:
            rows[cells[0]] = cells
    return rows


@pytest.mark.parametrize("model", MODELS)
def test_the_page_is_self_contained_and_names_every_parameter_with_its_range(model):
    page, description = _read(model)
    root = _parse(page)
    for forbidden in ("<script", "src=", "<link", "<img", "@import", "url(http"):
        assert forbidden not in page, f"{model}: {forbidden}"
    for anchor in root.iter("a"):
        assert anchor.get("href", "").startswith("#"), f"{model}: external link {anchor.get('href')}"
    headings = [_text(h).strip() for h in root.iter("h2")]
    for section in SECTIONS:
        assert section in headings, f"{model}: no section {section!r} in {headings}"
    assert root.find(".//{http://www.w3.org/2000/svg}svg") is not None or model == "MotionCueing"
    assert any(len(t.findall(".//tr")) > 1 for t in root.iter("table"))
    text = _text(root)
    for needle in MUST_CONTAIN[model]:
        assert needle in text, f"{model}: the page does not mention {needle!r}"

    rows = _parameter_rows(root)
    declared = 0
    for variable in description.iter("ScalarVariable"):
        if variable.get("causality") != "parameter":
            continue
        name = variable.get("name")
        assert name in rows, f"{model}: parameter {name} is not in the parameter table"
        real = variable.find("Real")
        if real is None:
            continue
        unit = real.get("unit")
        _, _, unit_cell, default_cell, range_cell, _ = rows[name]
        if unit:
            assert unit_cell.startswith(unit), (name, unit_cell)
        start = float(real.get("start"))
        # The default's SI value is on the page, exactly as the XML's start.
        assert real.get("start") in default_cell or repr(start) in default_cell, (name, default_cell)
        display = real.get("displayUnit")
        if display is not None and start != 0.0:
            # Shown in the display unit first (180 deg (3.14159... rad)), then in SI.
            shown, shown_unit = default_cell.split()[:2]
            assert shown_unit == display, (name, default_cell)
            assert float(shown) == pytest.approx(np.degrees(start), rel=1e-5), (name, default_cell)
        shown_bounds = _range_bounds(range_cell)
        for bound in ("min", "max"):
            value = real.get(bound)
            assert (value is None) == (shown_bounds[bound] is None), \
                f"{model}: {name} declares {bound}={value}, its range reads {range_cell!r}"
            if value is not None:
                declared += 1
                assert shown_bounds[bound] == pytest.approx(float(value), rel=1e-12, abs=0.0), \
                    f"{model}: {name} declares {bound}={value}, its range reads {range_cell!r}"
    assert declared > 10, f"{model}: only {declared} declared bounds"


def _bound_value(text: str) -> float:
    """The SI value of one bound as the page writes it: `0.5`, `0 m`, `0 deg`, or in the
    display unit with the SI value beside it, `5.72958e-5 deg/s (1e-6 rad/s)`."""
    si = re.search(r"\(([-+0-9.eE]+) ", text)
    return float(si.group(1) if si else text.split()[0])


def _range_bounds(cell: str) -> dict:
    """The lower and upper bound a "Valid range" cell states, as numbers (None: no bound).
    The cell reads `> 0 m`, `≥ 0 m`, `≤ 2`, `0.5 to 2`, `> 0 m, ≤ 2 m`, then perhaps
    `; ` and a rule between parameters, which is not a bound."""
    bounds = cell.split(";")[0].strip()
    low = high = None
    if bounds[:1] in (">", "≥"):
        low, _, rest = bounds[1:].partition(", ≤")
        high = rest or None
    elif bounds.startswith("≤"):
        high = bounds[1:]
    elif " to " in bounds:
        low, high = bounds.split(" to ", 1)
    return {"min": None if low is None else _bound_value(low),
            "max": None if high is None else _bound_value(high)}


def test_range_cells_are_read_as_numbers():
    """The range parser reads numbers, so a bound `0` does not match a cell `10 to 20`."""
    assert _range_bounds("> 0 m") == {"min": 0.0, "max": None}
    assert _range_bounds("≥ 0 m; at most stroke") == {"min": 0.0, "max": None}
    assert _range_bounds("0.5 to 2") == {"min": 0.5, "max": 2.0}
    assert _range_bounds("10 to 20") != {"min": 0.0, "max": 2.0}
    assert _range_bounds("5.72958e-5 deg/s (1e-6 rad/s) to 572.958 deg/s (10 rad/s)") == \
        {"min": 1e-6, "max": 10.0}
    assert _range_bounds("> 0 s, ≤ 2 s") == {"min": 0.0, "max": 2.0}
    assert _range_bounds("any finite value") == {"min": None, "max": None}


def _chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        pytest.fail("headless Chromium is missing: run scripts/setup-chromium "
                    "(apt-get install chromium)", pytrace=False)
    return found


def _png_size(path: Path) -> tuple[int, int]:
    header = path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", header[16:24])


@pytest.mark.parametrize("model", MODELS)
def test_the_page_renders_in_headless_chromium(model):
    page, _ = _read(model)
    OUT.mkdir(parents=True, exist_ok=True)
    html = OUT / f"{model}.html"
    png = OUT / f"{model}.png"
    html.write_text(page, encoding="utf-8")
    png.unlink(missing_ok=True)
    result = subprocess.run(
        [_chromium(), "--headless", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
         f"--screenshot={png}", f"--window-size={WIDTH},{HEIGHT}", html.resolve().as_uri()],
        capture_output=True, text=True, timeout=180,
    )
    assert png.is_file(), f"no screenshot (exit {result.returncode}): {result.stderr[-2000:]}"
    assert _png_size(png) == (WIDTH, HEIGHT)
    pixels = matplotlib.image.imread(png)[..., :3]
    levels = np.round(pixels * 255).astype(np.uint8).reshape(-1, 3)
    colours = len(np.unique(levels, axis=0))
    ink = np.mean(np.any(levels < 200, axis=1))
    # Text, tables and the figure give hundreds of shades (antialiasing); a blank or
    # failed render gives one or two.
    assert colours > 50, f"{model}: only {colours} colours in {png}"
    assert ink > 0.02, f"{model}: only {ink:.2%} of {png} is ink"
    # Ink reaches the lower half too: the page is rendered, not only its top.
    lower = levels.reshape(HEIGHT, WIDTH, 3)[HEIGHT // 2:]
    assert np.mean(np.any(lower < 200, axis=2)) > 0.01, f"{model}: the lower half of {png} is blank"
