"""A campaign's results: one row per sample, written as each sample finishes, resumable.

``OUT/NAME.rows.jsonl`` is the journal: one JSON line per finished sample, appended and
flushed at once, so an interrupted campaign (Ctrl-C, a killed client, a crash) loses at most
the samples still running; floats go through ``repr``, so a value read back is the value
computed, bit for bit. A rerun reads the journal and skips every sample whose key is in it
with status ``ok`` or ``failed`` (a failure of the FMU is a result; ``lost`` samples, whose
workers kept dying, are run again). A torn last line (the process died mid-write) is ignored.

At the end the journal becomes the tables a user opens: ``OUT/NAME.parquet`` (pandas +
pyarrow, typed columns) and ``OUT/NAME.csv``, the rows in sample order.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

#: Statuses a rerun does not run again.
FINAL = ("ok", "failed")


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else value
    return value


class ResultStore:
    """The journal and tables of campaign ``name`` in ``out_dir``."""

    def __init__(self, out_dir: str | Path, name: str):
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.name = name
        self.rows_path = self.out_dir / f"{name}.rows.jsonl"
        self.parquet_path = self.out_dir / f"{name}.parquet"
        self.csv_path = self.out_dir / f"{name}.csv"
        self._rows: dict[str, dict] = {}
        if self.rows_path.is_file():
            with self.rows_path.open(encoding="utf-8") as f:
                for line in f:
                    try:
                        row = json.loads(line)
                    except json.JSONDecodeError:  # a torn last line: that sample runs again
                        continue
                    if isinstance(row, dict) and "key" in row:
                        self._rows[row["key"]] = row
            with self.rows_path.open("rb+") as f:  # end a torn last line, so the next row starts clean
                if f.seek(0, 2) and (f.seek(-1, 2), f.read(1))[1] != b"\n":
                    f.write(b"\n")

    def done(self, key: str) -> bool:
        row = self._rows.get(key)
        return row is not None and row.get("status") in FINAL

    def append(self, row: dict) -> None:
        row = {k: _jsonable(v) for k, v in row.items()}
        with self.rows_path.open("a", encoding="utf-8") as f:
            f.write(json.dumps(row, allow_nan=False) + "\n")
            f.flush()
        self._rows[row["key"]] = row

    def rows_for(self, keys) -> list[dict]:
        """The stored row of each key (in the given order; keys without one are left out)."""
        return [self._rows[k] for k in keys if k in self._rows]

    def write_tables(self, rows: list[dict]) -> list[Path]:
        """``NAME.parquet`` and ``NAME.csv`` of ``rows``; returns their paths."""
        frame = to_frame(rows)
        frame.to_parquet(self.parquet_path, engine="pyarrow", index=False)
        frame.to_csv(self.csv_path, index=False)
        return [self.parquet_path, self.csv_path]


def to_frame(rows: list[dict]):
    """The rows as a pandas DataFrame, columns in first-seen order (identity, parameters,
    metrics, checks, status last)."""
    import pandas as pd

    columns: list[str] = []
    seen = set()
    for row in rows:
        for k in row:
            if k not in seen:
                seen.add(k)
                columns.append(k)
    tail = [c for c in ("status", "message", "wall_time_s") if c in seen]
    columns = [c for c in columns if c not in tail] + tail
    frame = pd.DataFrame.from_records(rows, columns=columns)
    for c in frame.columns:
        values = [v for v in frame[c].tolist() if v is not None]
        if c.startswith("check:") or c.endswith(".end_stop") or c.endswith(".oscillates"):
            frame[c] = frame[c].astype("boolean")  # True/False/None: boolean with nulls
        elif frame[c].dtype == object and c != "message" and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            frame[c] = frame[c].astype("float64")  # a metric undefined (None) in some or all rows: NaN
    return frame


def read_rows(path: str | Path) -> list[dict]:
    """Rows back from a ``.parquet``, ``.csv`` or ``.rows.jsonl`` of :class:`ResultStore`."""
    path = Path(path)
    if path.name.endswith(".jsonl"):  # completion order, maybe a torn line: the store's view, by index
        store = ResultStore(path.parent, path.name[: -len(".rows.jsonl")])
        return sorted(store.rows_for(list(store._rows)), key=lambda r: r["index"])
    import pandas as pd

    frame = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    frame = frame.astype(object).where(frame.notna(), None)
    return frame.to_dict(orient="records")
