"""Result files and their comparison.

A result is a `time` column and one column per recorded signal `comp.var`, as CSV (header
`time,comp.var,...`) or Parquet (the same column names; DOUBLE, INT32 and BOOLEAN columns).
In CSV, Real values and time are written in the shortest form that reads back to the same
float ([`format_f64`], the layout of the Rust master's `zmij`); Integer and Boolean values as
integers (`1`/`0`).

Two runs agree to ε (the project's interface contract, "Comparing results") when, for every
recorded signal s, max|a − b| ≤ ε · max(max|a|, max|b|, 1e-300)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional

import numpy as np

TINY = 1e-300


@dataclass
class Result:
    path: str
    columns: List[str]  # including "time"
    data: np.ndarray  # rows x columns

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[:, self.columns.index(name)]

    @property
    def time(self) -> np.ndarray:
        return self["time"]

    @property
    def signals(self) -> List[str]:
        return [c for c in self.columns if c != "time"]


def format_f64(x: float) -> str:
    """The shortest text that reads back to the same float, laid out as the Rust master writes
    it (zmij): positional for 1e-5 ≤ |x| < 1e16 (`0.001`, `0.000015`, `123.0`, `-0.0`), else
    scientific with a signed exponent without leading zeros (`1.5e-7`, `1e+16`); `NaN`, `inf`,
    `-inf`. Python's repr gives the same shortest digits and differs only in that layout."""
    if x != x:
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    r = repr(x)
    i = r.find("e")
    if i < 0:
        return r
    mant, ex = r[:i], int(r[i + 1:])
    if ex == -5:  # repr goes scientific below 1e-4, zmij below 1e-5
        sign = "-" if mant.startswith("-") else ""
        return sign + "0.0000" + mant.lstrip("-").replace(".", "")
    return f"{mant}e{ex:+d}"


def read_results(path) -> Result:
    """A result file: Parquet for a `.parquet` file, else CSV."""
    if Path(str(path)).suffix.lower() == ".parquet":
        return read_parquet(path)
    return read_csv(path)


def read_parquet(path) -> Result:
    """A Parquet result file (needs pyarrow); Integer and Boolean columns become floats, as
    they read from CSV."""
    import pyarrow.parquet as pq

    path = str(path)
    t = pq.read_table(path)
    cols = list(t.column_names)
    if not cols or cols[0] != "time":
        raise ValueError(f"{path}: the first column must be 'time', not {cols[:1]}")
    data = np.zeros((t.num_rows, len(cols)))
    for j, c in enumerate(t.columns):
        data[:, j] = c.to_numpy().astype(float)
    return Result(path, cols, data)


def read_csv(path) -> Result:
    path = str(path)
    with open(path) as f:
        header = f.readline().rstrip("\r\n")
    cols = [c.strip() for c in header.split(",")]
    if not cols or cols[0] != "time":
        raise ValueError(f"{path}: the first column must be 'time', not {cols[:1]}")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=float)
    if data.size == 0:
        data = np.zeros((0, len(cols)))
    if data.shape[1] != len(cols):
        raise ValueError(f"{path}: {data.shape[1]} values per row, the header has {len(cols)}")
    return Result(path, cols, data)


@dataclass
class SignalDiff:
    name: str
    max_abs_diff: float
    scale: float
    eps: float

    @property
    def ratio(self) -> float:
        """max|a − b| / max(max|a|, max|b|, tiny): agreement needs ratio ≤ ε."""
        return self.max_abs_diff / self.scale

    @property
    def ok(self) -> bool:
        return self.max_abs_diff <= self.eps * self.scale


@dataclass
class Comparison:
    a: str
    b: str
    eps: float
    diffs: List[SignalDiff] = field(default_factory=list)
    problems: List[str] = field(default_factory=list)
    #: Every compared value has the same bits in both (NaN payloads and the sign of zero too).
    bit_identical: bool = False

    @property
    def ok(self) -> bool:
        return not self.problems and all(d.ok for d in self.diffs)

    @property
    def worst(self) -> Optional[SignalDiff]:
        if not self.diffs:
            return None
        cands = [d for d in self.diffs if d.name != "time"] or self.diffs
        return max(cands, key=lambda d: (not np.isfinite(d.ratio), d.ratio))

    def summary(self) -> str:
        w = self.worst
        head = "agree" if self.ok else "DISAGREE"
        n = sum(1 for d in self.diffs if d.name != "time")
        s = f"{head} to {self.eps:g}: {n} signals" + (" and time" if len(self.diffs) > n else "")
        if w is not None:
            s += (f"; worst {w.name}: max|a-b| = {w.max_abs_diff:.3e}, scale {w.scale:.3e}, "
                  f"relative {w.ratio:.3e}")
            if self.bit_identical:
                s += " (bit-identical)"
        for p in self.problems:
            s += f"\n  {p}"
        bad = [d for d in self.diffs if not d.ok]
        for d in bad[:10]:
            s += f"\n  {d.name}: relative {d.ratio:.3e} > {self.eps:g}"
        if len(bad) > 10:
            s += f"\n  ... and {len(bad) - 10} more"
        return s


def _diff(name: str, x: np.ndarray, y: np.ndarray, eps: float) -> SignalDiff:
    nx, ny = np.isnan(x), np.isnan(y)
    if np.any(nx != ny):
        return SignalDiff(name, float("inf"), 1.0, eps)
    x, y = x[~nx], y[~nx]
    if x.size == 0:
        return SignalDiff(name, 0.0, TINY, eps)
    with np.errstate(invalid="ignore"):
        d = np.abs(x - y)
    # equal infinities are equal
    d = np.where(x == y, 0.0, d)
    fin = np.isfinite(x) & np.isfinite(y)
    scale = max(float(np.max(np.abs(x[fin]))) if fin.any() else 0.0,
                float(np.max(np.abs(y[fin]))) if fin.any() else 0.0, TINY)
    md = float(np.max(d)) if d.size else 0.0
    if np.isnan(md):
        md = float("inf")
    return SignalDiff(name, md, scale, eps)


def compare(a: Result, b: Result, eps: float = 1e-12, include_time: bool = True) -> Comparison:
    c = Comparison(a.path, b.path, eps)
    sa, sb = set(a.columns), set(b.columns)
    for m in [x for x in a.columns if x not in sb]:
        c.problems.append(f"signal {m} only in {a.path}")
    for m in [x for x in b.columns if x not in sa]:
        c.problems.append(f"signal {m} only in {b.path}")
    if a.columns != b.columns and sa == sb:
        c.problems.append("the columns are in a different order")
    if a.data.shape[0] != b.data.shape[0]:
        c.problems.append(f"{a.data.shape[0]} rows in {a.path}, {b.data.shape[0]} in {b.path}")
        return c
    same = not c.problems
    for name in a.columns:
        if name not in sb or (name == "time" and not include_time):
            continue
        x, y = a[name], b[name]
        c.diffs.append(_diff(name, x, y, eps))
        same = same and np.array_equal(x.view(np.int64), y.view(np.int64))
    c.bit_identical = same
    return c


def compare_files(pa, pb, eps: float = 1e-12) -> Comparison:
    """Compares two result files (CSV or Parquet, by extension)."""
    return compare(read_results(pa), read_results(pb), eps)
