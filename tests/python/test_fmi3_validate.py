"""Issue 19, item 3: ``fmpy.validate_fmu`` reports nothing on every FMI 3 FMU.

``validate_fmu`` checks the modelDescription.xml against the XSD fmpy ships
(``fmpy/schema/fmi3``) and its semantics (unique names, a complete ModelStructure, start
values, causality/variability, units). The positive control is the Reference FMU
``StateSpace`` built from source (tests/python/reference_fmu.py): the checks must pass on it,
and they must fail on deliberately broken copies of it and of ours (so a green result means the
validator ran and looked, not that it swallowed everything).

The FMI 3 FMUs are ``dist/fmi3/*.fmu`` (fmu-build, issue 19); none there is a failure, never a
skip (build them with ``cargo run --release -q -p fmu-build -- --platforms linux64``).
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import REPO_ROOT
from reference_fmu import build_reference_fmu

FMI3_DIR = REPO_ROOT / "dist" / "fmi3"
#: The four models of issue 19 in FMI 3 (dist/fmi3/<ModelIdentifier>.fmu).
FMI3_MODELS = ("PneumaticPlatform", "CascadeController", "MotionSystem", "MotionCueing", "CueingChain")


@pytest.fixture(scope="session")
def reference_fmu() -> Path:
    return build_reference_fmu()


def fmi3_fmu(name: str) -> Path:
    path = FMI3_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"missing {path}: build the FMI 3 FMUs with `cargo run --release -q -p fmu-build -- "
                    "--platforms linux64` (they go to dist/fmi3/)", pytrace=False)
    return path


def _rewrite_description(source: Path, target: Path, edit) -> Path:
    """A copy of the FMU ``source`` whose modelDescription.xml is ``edit(text)``."""
    with zipfile.ZipFile(source) as zin, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                edited = edit(data.decode("utf-8"))
                assert edited != data.decode("utf-8"), "the edit changed nothing: the broken copy would not be broken"
                data = edited.encode("utf-8")
            zout.writestr(item, data)
    return target


def _duplicate_a_variable_name(text: str) -> str:
    """Gives the second Float64 variable the first one's name: a semantic error (names must be
    unique), still valid against the XSD."""
    names = re.findall(r'<Float64\s[^>]*?name="([^"]+)"', text)
    assert len(names) >= 2, "the copy needs two Float64 variables to break"
    first, second = names[0], names[1]
    return text.replace(f'name="{second}"', f'name="{first}"', 1)


def _drop_instantiation_token(text: str) -> str:
    """Removes the required ``instantiationToken`` attribute: an XSD error."""
    return re.sub(r'\s+instantiationToken="[^"]*"', "", text, count=1)


def test_validate_reports_nothing_on_the_reference_fmu(reference_fmu):
    assert read_model_description(str(reference_fmu)).fmiVersion == "3.0"
    assert validate_fmu(str(reference_fmu)) == []


@pytest.mark.parametrize("break_it", [_duplicate_a_variable_name, _drop_instantiation_token], ids=["names", "xsd"])
def test_validate_reports_a_broken_reference_fmu(reference_fmu, tmp_path, break_it):
    broken = _rewrite_description(reference_fmu, tmp_path / "Broken.fmu", break_it)
    problems = validate_fmu(str(broken))
    assert problems, f"validate_fmu found nothing wrong with {break_it.__name__} on the Reference FMU"


@pytest.mark.parametrize("name", FMI3_MODELS)
def test_validate_reports_nothing_on_our_fmi3_fmu(name):
    path = fmi3_fmu(name)
    md = read_model_description(str(path), validate=False)
    assert md.fmiVersion == "3.0" and md.coSimulation is not None, f"{path} is not an FMI 3.0 CS FMU"
    problems = validate_fmu(str(path))
    assert problems == [], f"{path}: " + "\n".join(problems)


def test_every_fmi3_fmu_in_dist_is_checked():
    """A new FMU in dist/fmi3/ joins the list above (so none goes unvalidated)."""
    found = sorted(p.stem for p in FMI3_DIR.glob("*.fmu"))
    assert found == sorted(FMI3_MODELS), f"dist/fmi3/ holds {found}, the test checks {sorted(FMI3_MODELS)}"


@pytest.mark.parametrize("name", FMI3_MODELS)
@pytest.mark.parametrize("break_it", [_duplicate_a_variable_name, _drop_instantiation_token], ids=["names", "xsd"])
def test_validate_reports_a_broken_copy_of_ours(name, tmp_path, break_it):
    broken = _rewrite_description(fmi3_fmu(name), tmp_path / f"{name}.fmu", break_it)
    assert validate_fmu(str(broken)), f"validate_fmu found nothing wrong with {break_it.__name__} on {name}"
