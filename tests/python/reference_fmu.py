"""The positive control of the FMI 3 checks: the Reference FMU ``StateSpace`` built from source.

Why a Reference FMU: when ``fmpy.validate_fmu`` or an fmpy ``FMU3Slave`` run complains about our
FMI 3 FMUs, the first question is whether the tool or our FMU is wrong. The Modelica
Association's Reference FMUs are the standard's own examples; fmpy reports nothing on them. A
check that passes on ours and fails on the control (or the other way round) points at the right
side. ``StateSpace`` is the one with Float64 arrays (``u``, ``x``, ``y`` with ``<Dimension>``),
the FMI 3 feature our FMUs rely on.

The sources are vendored, unchanged, under ``third_party/reference-fmus/`` (no network to
GitHub on CI machines). The build is what the Reference FMUs' CMakeLists.txt does for one model
with ``-DFMI_VERSION=3`` (the same definitions and warnings, ``-Werror`` included), done with
gcc directly so that neither CMake nor a network is needed; the FMU is zipped as that
CMakeLists lays it out (modelDescription.xml, binaries/x86_64-linux/, sources/). It is cached
under ``target/reference-fmus/<hash of the sources and the command>/``, so a second build is a
file lookup.

    .venv/bin/python tests/python/reference_fmu.py            # prints the path of StateSpace.fmu
"""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCES = ROOT / "third_party" / "reference-fmus"
CACHE = ROOT / "target" / "reference-fmus"
MODEL = "StateSpace"

#: The compiler flags of the Reference FMUs' CMakeLists.txt for gcc on Linux (hidden internals,
#: FMI_VERSION and DISABLE_PREFIX, -Wall -Wextra -Wpedantic -Werror, -static-libgcc), plus
#: -shared -fPIC -O2 that CMake's shared-library Release build adds.
CFLAGS = (
    "-shared", "-fPIC", "-O2", "-fvisibility=hidden",
    "-Wall", "-Wextra", "-Wpedantic", "-Werror",
    "-DFMI_VERSION=3", "-DDISABLE_PREFIX",
)  # fmt: skip
LDFLAGS = ("-static-libgcc",)
C_FILES = (f"{MODEL}/model.c", "src/fmi3Functions.c", "src/cosimulation.c")
#: What goes into sources/ of the FMU (as the CMakeLists.txt copies it).
SOURCE_FILES = {
    f"{MODEL}/config.h": "config.h",
    f"{MODEL}/model.c": "model.c",
    "include/model.h": "model.h",
    "include/cosimulation.h": "cosimulation.h",
    "src/fmi3Functions.c": "fmi3Functions.c",
    "src/cosimulation.c": "cosimulation.c",
    f"{MODEL}/buildDescription.xml": "buildDescription.xml",
}


class ReferenceBuildError(RuntimeError):
    """The Reference FMU could not be built (no compiler, a compiler error); says what to do."""


def fmi3_platform() -> str:
    """This machine's FMI 3 platform folder name (only Linux hosts build the control here)."""
    machine = {"AMD64": "x86_64", "arm64": "aarch64"}.get(platform.machine(), platform.machine())
    if sys.platform != "linux":
        raise ReferenceBuildError(f"the Reference FMU is built with gcc on Linux only, not on {sys.platform}")
    return f"{machine}-linux"


def _fingerprint(compiler: str) -> str:
    digest = hashlib.sha256()
    for part in (compiler, *CFLAGS, *LDFLAGS, fmi3_platform()):
        digest.update(part.encode() + b"\0")
    for path in sorted(p for p in SOURCES.rglob("*") if p.is_file()):
        digest.update(str(path.relative_to(SOURCES)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def build_reference_fmu(cache: Path = CACHE, compiler: str | None = None) -> Path:
    """The path of ``StateSpace.fmu`` (FMI 3.0, CS and ME), built now or found in ``cache``."""
    compiler = compiler or os.environ.get("CC", "gcc")
    if shutil.which(compiler) is None:
        raise ReferenceBuildError(
            f"no C compiler {compiler!r} on PATH: the Reference FMU (the positive control) is built "
            "from source; install gcc (scripts/setup-python does: apt-get install gcc libc6-dev)"
        )
    folder = cache / _fingerprint(compiler)
    fmu = folder / f"{MODEL}.fmu"
    if fmu.is_file():
        return fmu
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="reference_fmu_", dir=folder) as tmp:
        library = Path(tmp) / f"{MODEL}.so"
        command = [
            compiler, *CFLAGS,
            f"-I{SOURCES / 'include'}", f"-I{SOURCES / MODEL}",
            *(str(SOURCES / c) for c in C_FILES),
            *LDFLAGS, "-o", str(library),
        ]  # fmt: skip
        proc = subprocess.run(command, capture_output=True, text=True)
        if proc.returncode != 0:
            raise ReferenceBuildError(f"building {MODEL} failed ({' '.join(command)}):\n{proc.stderr[-3000:]}")
        staged = Path(tmp) / f"{MODEL}.fmu"
        with zipfile.ZipFile(staged, "w", zipfile.ZIP_DEFLATED) as z:
            z.write(SOURCES / MODEL / "FMI3.xml", "modelDescription.xml")
            z.write(library, f"binaries/{fmi3_platform()}/{MODEL}.so")
            for source, name in SOURCE_FILES.items():
                z.write(SOURCES / source, f"sources/{name}")
            z.write(SOURCES / "LICENSE.txt", "documentation/LICENSE.txt")
        os.replace(staged, fmu)  # atomic: a concurrent build never sees half a file
    return fmu


if __name__ == "__main__":
    try:
        print(build_reference_fmu())
    except ReferenceBuildError as e:
        print(f"reference_fmu: {e}", file=sys.stderr)
        sys.exit(1)
