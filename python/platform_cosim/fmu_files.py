"""Where the package finds the FMUs (and the SSPs beside them) that a user's code needs.

A user of an installed package has no ``dist/`` directory under the working directory, so
every runner and :func:`find_fmu` look, in this order:

1. the directory passed explicitly (``fmu_dir=``, or a runner's ``--fmu-dir`` / ``--dist``):
   only there, since a wrong argument must be an error, not silently replaced by another build;
2. else ``$PLATFORM_COSIM_FMU_DIR``, also only there when it is set, for the same reason;
3. else the package's own data, ``platform_cosim/fmus/``: a wheel built with
   ``scripts/build-wheel --with-fmus`` carries the FMUs of ``dist/`` there (a checkout's
   editable install has none);
4. else ``./dist``, the build output of a checkout (the runners' default before the package
   could be installed, kept so ``platform-cosim run`` works from the repository root).

When none holds the file, :class:`~platform_cosim.errors.FmuNotFoundError` (a
:class:`~platform_cosim.errors.PlatformError`) says every place it looked.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Iterable

from .errors import FmuNotFoundError

#: The environment variable naming the directory that holds the FMUs.
FMU_DIR_ENV = "PLATFORM_COSIM_FMU_DIR"
#: The package's own FMUs (present in a wheel built with ``scripts/build-wheel --with-fmus``).
PACKAGED_FMU_DIR = Path(__file__).resolve().parent / "fmus"
#: A checkout's build output, relative to the working directory.
CHECKOUT_FMU_DIR = Path("dist")

HOW_TO_PROVIDE = (
    f"pass the directory (fmu_dir= / --fmu-dir), set ${FMU_DIR_ENV}, or install a wheel built with "
    "`scripts/build-wheel --with-fmus` (in a checkout: build them into dist/ with `scripts/run-experiments`)"
)


def _file_name(name: str) -> str:
    """``name`` with ``.fmu`` appended when it has no suffix (``"MotionSystem"`` → ``"MotionSystem.fmu"``)."""
    if not name or Path(name).name != name:
        raise FmuNotFoundError(f"not an FMU file name: {name!r} (give a name such as 'MotionSystem' or 'MotionSystem.fmu')")
    return name if Path(name).suffix else name + ".fmu"


def candidate_dirs(fmu_dir: str | os.PathLike | None = None) -> list[tuple[str, Path]]:
    """The directories searched, in order, each with the reason it is searched."""
    if fmu_dir is not None:
        return [("the directory given", Path(fmu_dir))]
    env = os.environ.get(FMU_DIR_ENV)
    if env:
        return [(f"${FMU_DIR_ENV}", Path(env))]
    return [("the package's data", PACKAGED_FMU_DIR), ("the checkout's build output ./dist", CHECKOUT_FMU_DIR)]


def _looked(candidates: list[tuple[str, Path]], names: list[str]) -> str:
    where = "; ".join(f"{why}: {path.resolve() if not path.is_absolute() else path}" for why, path in candidates)
    unset = "" if os.environ.get(FMU_DIR_ENV) else f" (${FMU_DIR_ENV} is not set)"
    return f"{', '.join(names)} not found; looked in {where}{unset}. To provide them, {HOW_TO_PROVIDE}"


def find_fmu_dir(names: Iterable[str], fmu_dir: str | os.PathLike | None = None) -> Path:
    """The first searched directory (see the module doc) that holds every file of ``names``."""
    wanted = [_file_name(n) for n in names]
    candidates = candidate_dirs(fmu_dir)
    for _, path in candidates:
        if all((path / n).is_file() for n in wanted):
            return path
    raise FmuNotFoundError(_looked(candidates, wanted))


def find_fmu(name: str, fmu_dir: str | os.PathLike | None = None) -> Path:
    """The path of the FMU (or SSP) ``name``: from ``fmu_dir`` if given, else
    ``$PLATFORM_COSIM_FMU_DIR``, else the package's data, else ``./dist``.

        plant = load_fmu(find_fmu("PneumaticPlatform"))

    ``name`` is a file name, ``.fmu`` appended when it has no suffix (``"CueingChain.ssp"``
    keeps its own). Raises :class:`~platform_cosim.errors.FmuNotFoundError` naming every
    directory it looked in.
    """
    return find_fmu_dir([name], fmu_dir) / _file_name(name)


def runner_fmu_dir(value: str | os.PathLike | None, names: Iterable[str]) -> Path:
    """A runner's ``--fmu-dir``/``--dist`` after parsing: the value given (the runner checks its
    files and names the option when one is missing), else :func:`find_fmu_dir` of the files it
    needs; when no directory holds them, a usage error: exit status 2 after one line on stderr
    naming every place looked in (what the runners did for a missing ``dist/`` file before)."""
    if value is not None:
        return Path(value)
    try:
        return find_fmu_dir(names)
    except FmuNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        raise SystemExit(2) from None


FMU_DIR_HELP = (
    f"directory with the FMUs (default: ${FMU_DIR_ENV} if set, else the package's own FMUs, else ./dist)"
)
