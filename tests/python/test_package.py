"""The installable package (issue 21 items 4 and 5): its version, its dependencies, where it
finds the FMUs, the ``platform-cosim`` command, and the wheel installed into a fresh venv.

The fresh-venv tests build the wheel with ``scripts/build-wheel --with-fmus`` (the FMUs of
dist/ inside), create a venv with ``python -m venv``, install the wheel there (its
dependencies at the versions of the venv running the tests, which pip has in its cache), and
run, in a working directory without ``dist/`` and without ``PYTHONPATH``: the console script,
``import platform_cosim``, ``find_fmu`` from the package data and from
``$PLATFORM_COSIM_FMU_DIR``, a short run of the paper's runner, and the README's fmpy example
(the ```python block right after the line ``<!-- fmpy-example -->``, run from the repository
root, where its ``dist/*.fmu`` paths are).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import platform_cosim
from platform_cosim import FMU_DIR_ENV, FmuNotFoundError, PlatformError, find_fmu
from platform_cosim import cli, fmu_files
from platform_cosim.experiments import paper
from platform_cosim.version import KNOWN_FMUS, generation_tool

from conftest import CHECKOUT_ROOT, REPO_ROOT

PYPROJECT = CHECKOUT_ROOT / "python" / "pyproject.toml"
FMPY_MARKER = "<!-- fmpy-example -->"
RUST_FMUS = ("PneumaticPlatform", "CascadeController", "MotionSystem", "MotionCueing")


def cargo_workspace_version() -> str:
    return tomllib.loads((CHECKOUT_ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]


def requirement_pins() -> dict[str, str]:
    """``name -> version`` of every ``name==version`` line of requirements.txt."""
    pins = {}
    for line in (CHECKOUT_ROOT / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, _, version = line.partition("==")
            assert version, f"requirements.txt: {line!r} is not pinned with =="
            pins[name.strip().lower()] = version.strip()
    return pins


# ---- version ---------------------------------------------------------------------------------


def test_the_package_version_is_the_cargo_workspace_version():
    assert platform_cosim.__version__ == cargo_workspace_version()
    assert re.fullmatch(r"\d+\.\d+\.\d+", platform_cosim.__version__)


def test_the_fmus_say_the_version_they_were_built_with():
    """The Rust FMUs' generationTool is the crate's name and the same workspace version."""
    for name in RUST_FMUS:
        path = REPO_ROOT / "dist" / f"{name}.fmu"
        if not path.is_file():
            pytest.fail(f"missing {path}: build the FMUs (cargo run --release -p fmu-build)", pytrace=False)
        assert generation_tool(path) == f"pneumatic-platform {platform_cosim.__version__}", path


def test_generation_tool_of_a_file_that_is_no_fmu_is_a_platform_error(tmp_path):
    bad = tmp_path / "x.fmu"
    bad.write_text("not a zip")
    with pytest.raises(PlatformError, match="modelDescription.xml"):
        generation_tool(bad)


# ---- dependencies ----------------------------------------------------------------------------


def test_the_dependencies_are_bounded_below_by_the_pinned_requirements():
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    pins = requirement_pins()
    groups = {"run time": project["dependencies"], **project["optional-dependencies"]}
    for group, deps in groups.items():
        for dep in deps:
            match = re.fullmatch(r"([A-Za-z0-9_.-]+)>=([0-9][0-9.]*)", dep)
            assert match, f"{group}: {dep!r} is not NAME>=VERSION"
            name, version = match.group(1).lower(), match.group(2)
            assert name in pins, f"{group}: {name} is not pinned in requirements.txt"
            assert pins[name] == version, f"{group}: {dep} but requirements.txt pins {name}=={pins[name]}"
    runtime = {d.split(">=")[0] for d in project["dependencies"]}
    assert runtime == {"fmpy", "numpy", "matplotlib"}, runtime
    assert project["scripts"]["platform-cosim"] == "platform_cosim.cli:main"


# ---- find_fmu --------------------------------------------------------------------------------


@pytest.fixture
def isolated(tmp_path, monkeypatch):
    """No $PLATFORM_COSIM_FMU_DIR, an empty package data dir, cwd an empty directory."""
    monkeypatch.delenv(FMU_DIR_ENV, raising=False)
    monkeypatch.setattr(fmu_files, "PACKAGED_FMU_DIR", tmp_path / "package_data")
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    return tmp_path


def _touch(directory: Path, *names: str) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    for name in names:
        (directory / name).write_bytes(b"")
    return directory


def test_find_fmu_takes_the_directory_given_and_only_it(isolated):
    given = _touch(isolated / "given", "MotionSystem.fmu")
    _touch(isolated / "work" / "dist", "MotionSystem.fmu", "PneumaticPlatform.fmu")
    assert find_fmu("MotionSystem", given) == given / "MotionSystem.fmu"
    assert find_fmu("MotionSystem.fmu", str(given)) == given / "MotionSystem.fmu"
    with pytest.raises(FmuNotFoundError) as err:
        find_fmu("PneumaticPlatform", given)  # in ./dist, but a directory was given
    assert str(given) in str(err.value) and "PneumaticPlatform.fmu not found" in str(err.value)
    assert isinstance(err.value, PlatformError) and isinstance(err.value, FileNotFoundError)


def test_find_fmu_takes_the_environment_variable_and_only_it(isolated, monkeypatch):
    env_dir = _touch(isolated / "env", "CascadeController.fmu")
    _touch(fmu_files.PACKAGED_FMU_DIR, "CascadeController.fmu", "MotionSystem.fmu")
    monkeypatch.setenv(FMU_DIR_ENV, str(env_dir))
    assert find_fmu("CascadeController") == env_dir / "CascadeController.fmu"
    with pytest.raises(FmuNotFoundError, match=re.escape(f"${FMU_DIR_ENV}: {env_dir}")):
        find_fmu("MotionSystem")  # in the package data, but the variable names another directory


def test_find_fmu_takes_the_package_data_before_dot_dist(isolated):
    _touch(fmu_files.PACKAGED_FMU_DIR, "MotionSystem.fmu", "CueingChain.ssp")
    _touch(isolated / "work" / "dist", "MotionSystem.fmu", "MotionCueing.fmu")
    assert find_fmu("MotionSystem") == fmu_files.PACKAGED_FMU_DIR / "MotionSystem.fmu"
    assert find_fmu("CueingChain.ssp") == fmu_files.PACKAGED_FMU_DIR / "CueingChain.ssp"
    assert find_fmu("MotionCueing") == Path("dist") / "MotionCueing.fmu"


def test_find_fmu_says_everywhere_it_looked(isolated):
    with pytest.raises(FmuNotFoundError) as err:
        find_fmu("MotionSystem")
    message = str(err.value)
    assert "MotionSystem.fmu not found" in message, message
    assert str(fmu_files.PACKAGED_FMU_DIR) in message and str(isolated / "work" / "dist") in message, message
    assert f"${FMU_DIR_ENV} is not set" in message and "build-wheel --with-fmus" in message, message


@pytest.mark.parametrize("name", ["", "../MotionSystem.fmu", "dist/MotionSystem.fmu"])
def test_find_fmu_refuses_a_path_for_a_name(isolated, name):
    with pytest.raises(FmuNotFoundError, match="not an FMU file name"):
        find_fmu(name)


def test_the_runner_finds_the_fmus_from_the_environment_variable(isolated, monkeypatch, capsys):
    """No --fmu-dir: the runner takes $PLATFORM_COSIM_FMU_DIR (exit 3: a short run checks nothing)."""
    dist = REPO_ROOT / "dist"
    monkeypatch.setenv(FMU_DIR_ENV, str(dist))
    rc = paper.main(["--runs", "pulse", "--modes", "joint", "--duration", "0.05", "--no-motion-system", "--out", "out"])
    printed = capsys.readouterr().out
    assert rc == paper.EXIT_NOTHING_CHECKED, printed
    assert (isolated / "work" / "out" / "pulse_joint.csv").is_file()
    monkeypatch.setenv(FMU_DIR_ENV, str(isolated / "empty"))
    assert paper.main(["--runs", "pulse", "--modes", "joint", "--duration", "0.05", "--no-motion-system"]) == 2
    err = capsys.readouterr().err
    assert "--fmu-dir" in err and FMU_DIR_ENV in err and "usage:" in err, err


# ---- the platform-cosim command --------------------------------------------------------------


def exit_status(argv) -> int:
    """``platform-cosim ARGV``'s exit status, in process (a command's argparse may raise SystemExit)."""
    try:
        return cli.main(argv)
    except SystemExit as e:
        return e.code


@pytest.mark.parametrize("command", sorted(cli.COMMANDS))
def test_every_command_explains_itself(command, capsys):
    assert exit_status([command, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: ") and "options:" in out, out
    assert len(out.splitlines()) >= 8, f"platform-cosim {command} --help says too little:\n{out}"


@pytest.mark.parametrize("command", sorted(cli.COMMANDS))
def test_every_command_also_runs_as_python_dash_m_its_module(command):
    """``python -m MODULE`` is the equivalent of ``platform-cosim COMMAND`` (the old
    ``python -m platform_cosim.X`` entry points moved with their modules)."""
    module = cli.COMMANDS[command][0]
    proc = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, MPLBACKEND="Agg"))
    assert proc.returncode == 0 and proc.stdout.startswith("usage: "), proc.stdout + proc.stderr


def test_the_scripts_use_the_installed_package_not_pythonpath():
    for script in sorted((CHECKOUT_ROOT / "scripts").iterdir()):
        text = script.read_text()
        assert "PYTHONPATH" not in text, f"{script} sets PYTHONPATH; call .venv/bin/platform-cosim or .venv/bin/python -m"
    setup = (CHECKOUT_ROOT / "scripts" / "setup-python").read_text()
    assert "-e ./python" in setup and "python/pyproject.toml" in setup  # installed editable, re-run on a change


def test_the_command_lists_its_commands_and_refuses_a_wrong_one(capsys):
    assert cli.main(["--help"]) == 0
    out = capsys.readouterr().out
    for command in cli.COMMANDS:
        assert f"\n  {command} " in out, command
    assert cli.main([]) == 2
    assert "a COMMAND is required" in capsys.readouterr().err
    assert cli.main(["bogus"]) == 2
    assert "invalid choice: 'bogus'" in capsys.readouterr().err


def test_a_command_keeps_its_exit_status(tmp_path, capsys):
    assert cli.main(["run", "--fmu-dir", str(tmp_path / "nowhere")]) == 2
    assert "--fmu-dir" in capsys.readouterr().err


def test_version_prints_the_package_and_the_fmus_versions(monkeypatch, capsys):
    monkeypatch.setenv(FMU_DIR_ENV, str(REPO_ROOT / "dist"))
    assert cli.main(["--version"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == f"platform-cosim {platform_cosim.__version__}"
    for name in RUST_FMUS:
        assert any(line.startswith(f"{name}.fmu: pneumatic-platform {platform_cosim.__version__} (") for line in lines), lines
    assert set(RUST_FMUS) <= set(KNOWN_FMUS)


def test_version_says_when_it_finds_no_fmus(isolated, capsys):
    assert cli.main(["--version"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == f"platform-cosim {platform_cosim.__version__}" and lines[1].startswith("FMUs: none found"), lines


# ---- the wheel in a fresh venv ---------------------------------------------------------------


def _clean_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", FMU_DIR_ENV, "VIRTUAL_ENV", "PYTHONHOME")}
    env["MPLBACKEND"] = "Agg"
    env.update(extra)
    return env


class FreshVenv:
    def __init__(self, root: Path):
        self.root = root
        self.python = root / "venv" / "bin" / "python"
        self.script = root / "venv" / "bin" / "platform-cosim"
        self.work = root / "work"  # an empty working directory: no dist/, no python/

    def run(self, *cmd, cwd=None, **env) -> subprocess.CompletedProcess:
        return subprocess.run([str(c) for c in cmd], cwd=cwd or self.work, env=_clean_env(**env),
                              capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def fresh_venv(tmp_path_factory) -> FreshVenv:
    """The wheel (with the FMUs of dist/) installed in a new venv."""
    root = tmp_path_factory.mktemp("package")
    wheels = root / "wheels"
    build = subprocess.run([str(CHECKOUT_ROOT / "scripts" / "build-wheel"), "--with-fmus", "--dist", str(REPO_ROOT / "dist"),
                            "--out", str(wheels)], env=dict(os.environ, PYTHON=sys.executable),
                           capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, f"scripts/build-wheel failed:\n{build.stdout}\n{build.stderr}"
    (wheel,) = wheels.glob("platform_cosim-*.whl")
    assert wheel.name == f"platform_cosim-{platform_cosim.__version__}-py3-none-any.whl"
    subprocess.run([sys.executable, "-m", "venv", str(root / "venv")], check=True, timeout=120)
    # The dependencies at the versions of the venv running this test (in pip's cache).
    freeze = subprocess.run([sys.executable, "-m", "pip", "freeze", "--exclude-editable"], capture_output=True,
                            text=True, check=True, timeout=120).stdout
    constraints = root / "constraints.txt"
    constraints.write_text("\n".join(line for line in freeze.splitlines() if "==" in line and not line.startswith("-e")) + "\n")
    venv = FreshVenv(root)
    venv.work.mkdir()
    install = venv.run(venv.python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-c", constraints, wheel)
    assert install.returncode == 0, f"pip install of the wheel failed:\n{install.stdout}\n{install.stderr}"
    return venv


def test_the_wheel_installs_with_its_console_script(fresh_venv):
    proc = fresh_venv.run(fresh_venv.script, "--help")
    assert proc.returncode == 0, proc.stderr
    assert all(f"\n  {c} " in proc.stdout for c in cli.COMMANDS), proc.stdout
    code = "import platform_cosim, vehicle_fmu; print(platform_cosim.__version__); print(platform_cosim.__file__)"
    proc = fresh_venv.run(fresh_venv.python, "-c", code)
    assert proc.returncode == 0, proc.stderr
    version, where = proc.stdout.split()
    assert version == cargo_workspace_version()
    assert Path(where).is_relative_to(fresh_venv.root / "venv"), f"imported {where}, not the installed wheel"
    proc = fresh_venv.run(fresh_venv.python, "-m", "platform_cosim", "--help")
    assert proc.returncode == 0 and proc.stdout.startswith("usage: python -m platform_cosim"), proc.stdout + proc.stderr


def test_the_wheel_finds_its_own_fmus_and_those_of_the_environment_variable(fresh_venv):
    code = "from platform_cosim import find_fmu; print(find_fmu('MotionSystem'))"
    proc = fresh_venv.run(fresh_venv.python, "-c", code)
    assert proc.returncode == 0, proc.stderr
    packaged = Path(proc.stdout.strip())
    assert packaged.is_relative_to(fresh_venv.root / "venv") and packaged.parent.name == "fmus", packaged
    assert packaged.read_bytes() == (REPO_ROOT / "dist" / "MotionSystem.fmu").read_bytes()
    other = fresh_venv.root / "other_fmus"
    other.mkdir()
    shutil.copy(REPO_ROOT / "dist" / "MotionSystem.fmu", other)
    proc = fresh_venv.run(fresh_venv.python, "-c", code, **{FMU_DIR_ENV: str(other)})
    assert proc.returncode == 0, proc.stderr
    assert Path(proc.stdout.strip()) == other / "MotionSystem.fmu"
    proc = fresh_venv.run(fresh_venv.script, "--version")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"platform-cosim {platform_cosim.__version__}\n"), proc.stdout
    assert f"MotionSystem.fmu: pneumatic-platform {platform_cosim.__version__} ({packaged})" in proc.stdout, proc.stdout


def test_the_installed_runner_runs_on_the_packaged_fmus(fresh_venv):
    out = fresh_venv.root / "out"
    proc = fresh_venv.run(fresh_venv.script, "run", "--runs", "pulse", "--modes", "joint", "--duration", "0.2",
                          "--out", out)
    assert proc.returncode == paper.EXIT_NOTHING_CHECKED, proc.stdout + proc.stderr
    assert (out / "pulse_joint.csv").is_file() and (out / "pulse_joint_motion_system.csv").is_file()


def readme_fmpy_example(readme_text: str) -> str:
    """The ```python block right after the line ``<!-- fmpy-example -->`` (AssertionError if none)."""
    at = readme_text.find(FMPY_MARKER)
    assert at >= 0, f"README has no {FMPY_MARKER} block (the line {FMPY_MARKER} followed by a ```python block)"
    match = re.match(r"[ \t]*\n```python\n(.*?)^```", readme_text[at + len(FMPY_MARKER):], re.S | re.M)
    assert match, f"README's {FMPY_MARKER} is not directly followed by a ```python block"
    return match.group(1)


def test_the_readme_fmpy_example_extraction():
    text = f"intro\n{FMPY_MARKER}\n```python\nimport fmpy\nprint(1)\n```\nafter\n```python\nno\n```\n"
    assert readme_fmpy_example(text) == "import fmpy\nprint(1)\n"
    with pytest.raises(AssertionError, match="has no"):
        readme_fmpy_example("```python\nprint(1)\n```\n")
    with pytest.raises(AssertionError, match="not directly followed"):
        readme_fmpy_example(f"{FMPY_MARKER}\ntext\n```python\nprint(1)\n```\n")


def test_the_readme_fmpy_example_runs_in_the_fresh_venv(fresh_venv):
    code = readme_fmpy_example((CHECKOUT_ROOT / "README.md").read_text())
    proc = fresh_venv.run(fresh_venv.python, "-c", code, cwd=REPO_ROOT)
    assert proc.returncode == 0, f"the README's fmpy example failed in a fresh venv:\n{code}\n{proc.stdout}\n{proc.stderr}"
    assert "Traceback" not in proc.stderr, proc.stderr
