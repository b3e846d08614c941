"""The results table of a sweep and the journal it resumes from.

* `runs.jsonl` (the journal): one JSON line per finished run, appended (and flushed) as runs
  finish, keyed by the run's hash. A re-run of the spec with the same output folder reads it
  and skips the runs already there. JSON keeps every number exact (shortest round-trip form).
* `results.csv`: one row per run of the spec, sorted by run id, rewritten at the end of each
  sweep from the journal; numbers in Python's shortest round-trip form (`repr`), so the same
  metrics always give the same bytes. `results.parquet` too when pyarrow is importable.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence

#: columns that measure time (they differ from run to run; every other column is exact)
TIMING_COLUMNS = ("wall_s", "sim_s")


class Journal:
    """Append-only record of finished runs: key -> record (the last one of a key wins)."""

    def __init__(self, path: Path):
        self.path = path
        self.records: Dict[str, Dict] = {}
        if path.is_file():
            for n, line in enumerate(path.read_text().splitlines(), 1):
                if not line.strip():
                    continue
                try:
                    rec = json.loads(line)
                    self.records[rec["key"]] = rec
                except (json.JSONDecodeError, KeyError, TypeError):
                    # A line cut short by an interruption: that run is simply redone.
                    continue
        self._f = None

    def append(self, rec: Dict):
        if self._f is None:
            cut = self.path.is_file() and not self.path.read_bytes().endswith(b"\n") \
                and self.path.stat().st_size > 0
            self._f = open(self.path, "a")
            if cut:  # end the line an interruption cut short, so the next record stands alone
                self._f.write("\n")
        self._f.write(json.dumps(rec, allow_nan=True) + "\n")
        self._f.flush()
        self.records[rec["key"]] = rec

    def close(self):
        if self._f is not None:
            self._f.close()
            self._f = None


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)
    return str(v)


def write_csv(path: Path, columns: Sequence[str], rows: Iterable[Dict]):
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])
    tmp.replace(path)


def write_parquet(path: Path, columns: Sequence[str], rows: List[Dict]) -> Optional[Path]:
    """Writes the table as Parquet if pyarrow is importable; returns the path or None."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    data = {}
    for c in columns:
        vals = [r.get(c) for r in rows]
        kinds = {type(v) for v in vals if v is not None}
        if kinds <= {int, float} and kinds - {int}:
            vals = [None if v is None else float(v) for v in vals]
        elif len(kinds) > 1:
            vals = [None if v is None else _cell(v) for v in vals]
        data[c] = pa.array(vals)
    pq.write_table(pa.table(data), path)
    return path


def read_csv(path: Path) -> List[Dict[str, str]]:
    """The rows of a results.csv as strings (for comparisons and tests)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
