"""Packs a scripted or recorded drive into a copy of ``MotionCueing.fmu`` as its preview (issue 22).

Predictive cueing (``algorithm`` = 2) with ``preview`` = true plans against the drive in the
FMU's ``resources/preview.csv`` (the FMU's documentation page, section "Preview (predictive
cueing)"): a vehicle-cue CSV, the format of ``platform cueing --vehicle`` and of
``platform-cosim vehicle-cues``. This command checks the CSV as the FMU will read it, then writes
a copy of the FMU (FMI 2.0 or 3.0, whichever it is given) with the file added:

    platform-cosim cueing preview-fmu --drive out/vehicle/braking.csv --out MotionCueing-braking.fmu
    platform-cosim cueing preview-fmu --drive drive.csv --out MC.fmu --fmu dist/fmi3/MotionCueing.fmu

Then run it with ``algorithm`` = 2, ``preview`` = true and ``preview_start`` = the simulation time
of the drive's time 0, its inputs fed with the same drive. Exit status 0, 1 for a bad CSV (the
message names the line), 2 for a usage error or a missing or foreign FMU.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from ..errors import PlatformError
from ..fmu_files import find_fmu

#: The drive's place inside the FMU (fixed: the FMI layer has no String parameters).
PREVIEW_ENTRY = "resources/preview.csv"
#: The columns, in this order (the crate's ``VEHICLE_CSV_HEADER``).
HEADER = "time,f_x,f_y,f_z,omega_x,omega_y,omega_z"


class DriveError(PlatformError):
    """A drive the FMU would refuse; the message names the file and the line."""


def check_drive(text: str, name: str = "drive") -> int:
    """The number of samples of the drive ``text``, checked as the FMU's reader
    (``Manoeuvre::from_csv``, then the preview's own rule that time starts at 0 or later)
    checks it, so that a drive this accepts is one the FMU accepts. Raises :class:`DriveError`
    naming the line."""
    lines = text.splitlines()
    header = lines[0].strip() if lines else ""
    if header != HEADER:
        raise DriveError(f"{name}, line 1: the header is {header!r}, not {HEADER!r}")
    samples, last = 0, None
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = [c.strip() for c in line.split(",")]
        try:
            if any("_" in c for c in cells):  # Python's float takes "1_0", the FMU's reader does not
                raise ValueError(f"invalid float literal in {line.strip()!r}")
            values = [float(c) for c in cells]
        except ValueError as e:
            raise DriveError(f"{name}, line {number}: {e}") from None
        if len(values) != 7:
            raise DriveError(f"{name}, line {number}: {len(values)} values, not 7")
        if not all(math.isfinite(v) for v in values):
            raise DriveError(f"{name}, line {number}: a value is not finite")
        t = values[0]
        if last is None and t < 0:
            raise DriveError(f"{name}, line {number}: the drive starts at time {t} s, before its time 0 (preview_start)")
        if last is not None and t <= last:
            raise DriveError(f"{name}, line {number}: time {t} does not increase")
        last = t
        samples += 1
    if samples < 2:
        raise DriveError(f"{name}: fewer than two samples")
    return samples


def _model_identifier(fmu: zipfile.ZipFile) -> str:
    import xml.etree.ElementTree as ET

    root = ET.fromstring(fmu.read("modelDescription.xml"))
    cs = root.find("CoSimulation")
    return (cs.get("modelIdentifier") if cs is not None else None) or root.get("modelName", "")


def write_preview_fmu(fmu: str | Path, drive: str | Path, out: str | Path) -> Path:
    """A copy of ``fmu`` (a MotionCueing FMU) at ``out`` with ``drive`` (checked first) as its
    ``resources/preview.csv``; a preview the FMU held already is replaced. The copy is written
    beside ``out`` and moved into place, so a failure never leaves half an FMU."""
    fmu, drive, out = Path(fmu), Path(drive), Path(out)
    text = drive.read_text()
    check_drive(text, str(drive))
    if fmu.resolve() == out.resolve():
        raise PlatformError(f"--out {out} is the FMU itself: write the copy elsewhere")
    with zipfile.ZipFile(fmu) as source:
        identifier = _model_identifier(source)
        if identifier != "MotionCueing":
            raise PlatformError(f"{fmu} is the FMU {identifier!r}, not MotionCueing: only MotionCueing reads a preview")
        out.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out.parent, suffix=".fmu.part", delete=False) as part:
            part_path = Path(part.name)
        try:
            with zipfile.ZipFile(part_path, "w", zipfile.ZIP_DEFLATED) as copy:
                for item in source.infolist():
                    if item.filename != PREVIEW_ENTRY:
                        copy.writestr(item, source.read(item.filename))
                copy.writestr(PREVIEW_ENTRY, text)
            shutil.move(part_path, out)
        finally:
            part_path.unlink(missing_ok=True)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="platform-cosim cueing preview-fmu", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--drive", required=True, help="the drive: a vehicle-cue CSV (" + HEADER + ")")
    ap.add_argument("--out", required=True, help="the FMU to write (a copy of --fmu with the drive)")
    ap.add_argument("--fmu", default=None, help="the MotionCueing FMU to copy (default: MotionCueing.fmu where the "
                    "package finds its FMUs: $PLATFORM_COSIM_FMU_DIR, the package's own, ./dist)")
    args = ap.parse_args(argv)
    try:
        fmu = Path(args.fmu) if args.fmu else find_fmu("MotionCueing")
        if not fmu.is_file():
            raise PlatformError(f"--fmu {fmu} is not a file")
        if not Path(args.drive).is_file():
            raise PlatformError(f"--drive {args.drive} is not a file")
        written = write_preview_fmu(fmu, args.drive, args.out)
    except DriveError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except (PlatformError, zipfile.BadZipFile, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {written} ({fmu.name} with {args.drive} as {PREVIEW_ENTRY}; run it with algorithm = 2, "
          "preview = true, preview_start = the drive's time 0)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
