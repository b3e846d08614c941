"""The sweep specification (TOML) and its expansion into runs.

A spec names the system and its experiment, the swept parameters (axes) and the metrics; the
format is documented in tools/python/README.md ("Sweeps"). Expansion is deterministic: the same
spec gives the same runs, in the same order, with the same random draws, on any machine (the
draws use only `random.Random(seed).random()`, whose sequence Python guarantees, and fixed
transforms of it).
"""

from __future__ import annotations

import math
import random
try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

from ..fmu import CosimError

Value = Union[float, int, bool, str]

ALGORITHMS = ("gauss-seidel", "jacobi")
COMBINE = ("product", "zip")
METRIC_KINDS = ("amplitude", "rms", "peak_stroke", "peak_force", "iss_ratio")
#: name -> (required keys, optional keys) of each distribution
DISTRIBUTIONS: Dict[str, Tuple[Tuple[str, ...], Tuple[str, ...]]] = {
    "uniform": (("low", "high"), ()),
    "loguniform": (("low", "high"), ()),
    "normal": (("mean", "std"), ()),
    "lognormal": (("mu", "sigma"), ()),
    "integers": (("low", "high"), ()),
    "choice": (("values",), ()),
}


@dataclass(frozen=True)
class Axis:
    """One swept parameter: `comp.var` and its values in run order."""
    name: str
    values: Tuple[Value, ...]
    #: "grid" (a list), "linear", "log" (ranges) or "random" (draws)
    kind: str


@dataclass(frozen=True)
class MetricSpec:
    """One metric; `args` holds the kind's keys (`signal`, `omega`, `component`, `from`,
    `to`)."""
    name: str
    kind: str
    args: Tuple[Tuple[str, Value], ...]

    def cli(self) -> str:
        """The `--metric` argument of maglev-metrics."""
        parts = [f"name={self.name}", f"kind={self.kind}"]
        parts += [f"{k}={_fmt(v)}" for k, v in self.args]
        return ",".join(parts)

    def columns(self) -> List[str]:
        """Result columns of this metric (the ISS ratio also gives its band and axis)."""
        if self.kind == "iss_ratio":
            return [self.name, f"{self.name}_band_hz", f"{self.name}_axis"]
        return [self.name]

    def arg(self, key: str, default=None):
        return dict(self.args).get(key, default)


@dataclass(frozen=True)
class Spec:
    file: Path
    title: str
    #: the system as written in the spec (example name or path)
    system: str
    #: the resolved .ssp / .ssd
    system_path: Path
    stop_time: float
    step: float
    algorithm: str
    start_time: Optional[float]
    output_interval: Optional[float]
    #: extra folders where the master looks up sources by file name (`--resources`)
    resources: Tuple[Path, ...]
    #: parameter overrides of every run, in spec order
    fixed: Tuple[Tuple[str, Value], ...]
    axes: Tuple[Axis, ...]
    combine: str
    metrics: Tuple[MetricSpec, ...]
    #: seconds before a run is stopped and recorded as failed
    timeout: float
    #: Dask retries of a task whose worker raised (infrastructure errors)
    retries: int

    def expand(self) -> List[Dict[str, Value]]:
        """The runs' parameter values, in run order (product: the last axis varies fastest;
        zip: position by position)."""
        if not self.axes:
            return [{}]
        if self.combine == "zip":
            n = len(self.axes[0].values)
            return [{a.name: a.values[i] for a in self.axes} for i in range(n)]
        runs: List[Dict[str, Value]] = [{}]
        for a in self.axes:
            runs = [dict(r, **{a.name: v}) for r in runs for v in a.values]
        return runs

    def grid_shape(self) -> Optional[Tuple[Axis, Axis]]:
        """The two axes of a 2-D grid (product of two non-random axes), else None."""
        if (self.combine == "product" and len(self.axes) == 2
                and all(a.kind != "random" for a in self.axes)):
            return self.axes[0], self.axes[1]
        return None

    def is_monte_carlo(self) -> bool:
        return any(a.kind == "random" for a in self.axes)

    def metric_columns(self) -> List[str]:
        return [c for m in self.metrics for c in m.columns()]


def _fmt(v: Value) -> str:
    """A value as the command lines take it: floats in shortest round-trip form."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


class _Reader:
    """Typed access to one TOML table, with errors naming the spec file and the key."""

    def __init__(self, file: Path, where: str, table):
        if not isinstance(table, dict):
            raise CosimError(str(file), where, "must be a table")
        self.file, self.where, self.t = file, where, dict(table)

    def err(self, key: str, problem: str) -> CosimError:
        return CosimError(str(self.file), f"{self.where}.{key}" if key else self.where, problem)

    def pop(self, key: str, types, default=None, required: bool = False):
        if key not in self.t:
            if required:
                raise self.err(key, "missing")
            return default
        v = self.t.pop(key)
        if isinstance(v, bool) and bool not in _tuple(types):
            raise self.err(key, f"must be {_names(types)}, not {v!r}")
        if not isinstance(v, types):
            raise self.err(key, f"must be {_names(types)}, not {v!r}")
        return v

    def number(self, key: str, default=None, required: bool = False, positive: bool = False):
        v = self.pop(key, (int, float), default, required)
        if v is None:
            return None
        v = float(v)
        if not math.isfinite(v) or (positive and v <= 0):
            raise self.err(key, f"must be a {'positive ' if positive else ''}finite number, not {v}")
        return v

    def done(self):
        if self.t:
            raise self.err(sorted(self.t)[0], "unknown key")


def _tuple(t):
    return t if isinstance(t, tuple) else (t,)


def _names(types) -> str:
    n = {int: "an integer", float: "a number", str: "a string", bool: "a boolean",
         list: "a list", dict: "a table"}
    return " or ".join(n.get(t, t.__name__) for t in _tuple(types))


def resolve_system(system: str, fmi: int, base: Path) -> Path:
    """An example name -> target/ssp/fmi<fmi>/<name>.ssp; else a path (relative to the spec's
    folder, then to the current directory)."""
    from .. import paths
    p = Path(system)
    if p.suffix.lower() in (".ssp", ".ssd"):
        for c in ([p] if p.is_absolute() else [base / p, Path.cwd() / p]):
            if c.is_file():
                return c.resolve()
        raise FileNotFoundError(f"system {system}: no such file (looked beside the spec and in "
                                f"the current directory)")
    q = paths.ssp_dir(f"fmi{fmi}") / f"{system}.ssp"
    if not q.is_file():
        known = ", ".join(paths.example_names()) or "none packed yet"
        raise FileNotFoundError(f"system {system}: {q} does not exist (examples: {known}; "
                                f"tools/setup.sh packs them)")
    return q.resolve()


def load(path: Union[str, Path]) -> Spec:
    """Reads and checks a spec; errors name the file and the key."""
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except OSError as e:
        raise CosimError(str(path), "", f"cannot read: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise CosimError(str(path), "", f"not valid TOML: {e}") from e
    top = _Reader(path, "spec", doc)
    title = top.pop("title", str, path.stem)
    sysr = _Reader(path, "system", top.pop("system", dict, required=True))
    system = sysr.pop("name", str) or sysr.pop("path", str)
    if not system:
        raise sysr.err("name", "give the system: name = \"<example>\" or path = \"x.ssp\"")
    fmi = sysr.pop("fmi", int, 3)
    if fmi not in (2, 3):
        raise sysr.err("fmi", f"must be 2 or 3, not {fmi}")
    stop_time = sysr.number("stop_time", required=True)
    step = sysr.number("step", required=True, positive=True)
    start_time = sysr.number("start_time")
    algorithm = sysr.pop("algorithm", str, "gauss-seidel")
    if algorithm not in ALGORITHMS:
        raise sysr.err("algorithm", f"must be one of {', '.join(ALGORITHMS)}")
    output_interval = sysr.number("output_interval", positive=True)
    fixed = _fixed(path, sysr.pop("params", dict, {}))
    timeout = sysr.number("timeout", 600.0, positive=True)
    res = sysr.pop("resources", list, [])
    if not all(isinstance(r, str) for r in res):
        raise sysr.err("resources", "must be a list of folder names")
    resources = tuple(_folder(path, r, sysr) for r in res)
    sysr.done()
    pr = _Reader(path, "parameters", top.pop("parameters", dict, {}))
    combine = pr.pop("combine", str, "product")
    if combine not in COMBINE:
        raise pr.err("combine", f"must be one of {', '.join(COMBINE)}")
    default_seed = pr.pop("seed", int, 0)
    sweeps = pr.pop("sweep", list, [])
    pr.done()
    axes = tuple(_axis(path, i, s, default_seed) for i, s in enumerate(sweeps))
    names = [a.name for a in axes]
    for n in names:
        if names.count(n) > 1:
            raise CosimError(str(path), "parameters.sweep", f"'{n}' is swept twice")
        if n in dict(fixed):
            raise CosimError(str(path), "parameters.sweep", f"'{n}' is also in system.params")
    if combine == "zip" and len({len(a.values) for a in axes}) > 1:
        sizes = ", ".join(f"{a.name}: {len(a.values)}" for a in axes)
        raise CosimError(str(path), "parameters.combine", f"zip needs axes of one length ({sizes})")
    metrics = tuple(_metric(path, i, m) for i, m in enumerate(top.pop("metrics", list, [])))
    if not metrics:
        raise CosimError(str(path), "metrics", "give at least one [[metrics]] table")
    cols = [c for m in metrics for c in m.columns()]
    clash = {c for c in cols if cols.count(c) > 1} | (set(cols) & set(names))
    if clash:
        raise CosimError(str(path), "metrics", f"column name(s) used twice: {', '.join(sorted(clash))}")
    retries = top.pop("retries", int, 2)
    top.done()
    return Spec(file=path.resolve(), title=title, system=system,
                system_path=resolve_system(system, fmi, path.resolve().parent),
                stop_time=stop_time, step=step, algorithm=algorithm, start_time=start_time,
                output_interval=output_interval, resources=resources, fixed=fixed, axes=axes, combine=combine,
                metrics=metrics, timeout=timeout, retries=retries)


def _folder(spec_file: Path, name: str, r: "_Reader") -> Path:
    """A folder named in the spec: relative to the spec's folder, else to the current one."""
    p = Path(name)
    for c in ([p] if p.is_absolute() else [spec_file.resolve().parent / p, Path.cwd() / p]):
        if c.is_dir():
            return c.resolve()
    raise r.err("resources", f"'{name}' is not a folder (beside the spec or here)")


def _check_name(file: Path, where: str, name) -> str:
    if not isinstance(name, str) or "." not in name or name.startswith(".") or name.endswith("."):
        raise CosimError(str(file), where, f"'{name}' is not a parameter name component.variable")
    return name


def _fixed(file: Path, table: dict) -> Tuple[Tuple[str, Value], ...]:
    out = []
    for k, v in table.items():
        _check_name(file, "system.params", k)
        if not isinstance(v, (bool, int, float, str)):
            raise CosimError(str(file), f"system.params.{k}", "must be a number, boolean or string")
        out.append((k, v))
    return tuple(out)


def _axis(file: Path, i: int, table, default_seed: int) -> Axis:
    r = _Reader(file, f"parameters.sweep[{i}]", table)
    name = _check_name(file, r.where + ".name", r.pop("name", str, required=True))
    r.where = f"parameters.sweep[{i}] ({name})"
    given = [k for k in ("values", "linear", "log", "random") if k in r.t]
    if len(given) != 1:
        raise r.err("", "give exactly one of values = [...], linear = [lo, hi, n], "
                        "log = [lo, hi, n], random = {distribution = ..., ...}")
    kind = given[0]
    if kind == "values":
        vals = r.pop("values", list)
        if not vals or not all(isinstance(v, (bool, int, float, str)) for v in vals):
            raise r.err("values", "must be a non-empty list of numbers, booleans or strings")
        axis = Axis(name, tuple(vals), "grid")
    elif kind in ("linear", "log"):
        axis = Axis(name, _range(r, kind), kind)
    else:
        axis = Axis(name, _draws(r, default_seed, name), "random")
    r.done()
    return axis


def _range(r: _Reader, kind: str) -> Tuple[float, ...]:
    spec = r.pop(kind, list)
    ok = (len(spec) == 3 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                 for x in spec) and isinstance(spec[2], int) and spec[2] >= 1)
    if not ok:
        raise r.err(kind, f"must be [low, high, n] with n a positive integer, not {spec}")
    lo, hi, n = float(spec[0]), float(spec[1]), spec[2]
    if kind == "log" and (lo <= 0 or hi <= 0):
        raise r.err(kind, "log ranges need positive ends")
    if n == 1:
        return (lo,)
    if kind == "linear":
        return tuple(lo + (hi - lo) * k / (n - 1) for k in range(n - 1)) + (hi,)
    a, b = math.log(lo), math.log(hi)
    return (lo,) + tuple(math.exp(a + (b - a) * k / (n - 1)) for k in range(1, n - 1)) + (hi,)


def _draws(r: _Reader, default_seed: int, name: str) -> Tuple[Value, ...]:
    d = _Reader(r.file, r.where + ".random", r.pop("random", dict))
    dist = d.pop("distribution", str, required=True)
    if dist not in DISTRIBUTIONS:
        raise d.err("distribution", f"unknown '{dist}' ({', '.join(DISTRIBUTIONS)})")
    count = d.pop("count", int, required=True)
    if count < 1:
        raise d.err("count", "must be at least 1")
    # Default seed: the spec's seed and the parameter name, so axes draw independently.
    seed = d.pop("seed", int, default_seed * 1_000_003 + _stable_hash(name))
    required, _ = DISTRIBUTIONS[dist]
    if dist == "choice":
        vals = d.pop("values", list, required=True)
        if not vals:
            raise d.err("values", "must not be empty")
        args = {"values": vals}
    else:
        args = {k: d.number(k, required=True) for k in required}
    d.done()
    return draw(dist, args, count, seed, d)


def _stable_hash(s: str) -> int:
    h = 0
    for b in s.encode():
        h = (h * 131 + b) % 2_147_483_647
    return h


def draw(dist: str, a: dict, count: int, seed: int, where: Optional[_Reader] = None):
    """`count` draws of a distribution from `random.Random(seed).random()`."""
    def bad(msg):
        return where.err("", msg) if where else ValueError(msg)

    rng = random.Random(seed)
    u = rng.random
    if dist == "uniform":
        if not a["low"] < a["high"]:
            raise bad("uniform needs low < high")
        return tuple(a["low"] + (a["high"] - a["low"]) * u() for _ in range(count))
    if dist == "loguniform":
        if not 0 < a["low"] < a["high"]:
            raise bad("loguniform needs 0 < low < high")
        lo, hi = math.log(a["low"]), math.log(a["high"])
        return tuple(math.exp(lo + (hi - lo) * u()) for _ in range(count))
    if dist in ("normal", "lognormal"):
        m, s = (a["mean"], a["std"]) if dist == "normal" else (a["mu"], a["sigma"])
        if s < 0:
            raise bad("the standard deviation must not be negative")
        z = [_gauss(u) for _ in range(count)]
        return tuple(m + s * x if dist == "normal" else math.exp(m + s * x) for x in z)
    if dist == "integers":
        lo, hi = a["low"], a["high"]
        if lo != int(lo) or hi != int(hi) or lo > hi:
            raise bad("integers needs integer low <= high (both included)")
        lo, n = int(lo), int(hi) - int(lo) + 1
        return tuple(lo + min(int(u() * n), n - 1) for _ in range(count))
    vals = a["values"]
    return tuple(vals[min(int(u() * len(vals)), len(vals) - 1)] for _ in range(count))


def _gauss(u) -> float:
    """One standard normal draw (Box–Muller, cosine branch; two uniforms per draw)."""
    u1 = 1.0 - u()  # (0, 1]
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u())


def _metric(file: Path, i: int, table) -> MetricSpec:
    r = _Reader(file, f"metrics[{i}]", table)
    name = r.pop("name", str, required=True)
    if not name.replace("_", "").isalnum() or not name[0].isalpha():
        raise r.err("name", f"'{name}' must be letters, digits and _ (a column name)")
    r.where = f"metrics[{i}] ({name})"
    kind = r.pop("kind", str, required=True)
    if kind not in METRIC_KINDS:
        raise r.err("kind", f"unknown '{kind}' ({', '.join(METRIC_KINDS)})")
    args: List[Tuple[str, Value]] = []
    if kind in ("amplitude", "rms"):
        sig = r.pop("signal", str, required=True)
        _check_name(file, r.where + ".signal", sig)
        args.append(("signal", sig))
    if kind == "amplitude":
        args.append(("omega", r.number("omega", required=True, positive=True)))
    if kind in ("peak_stroke", "peak_force", "iss_ratio"):
        default = "controller" if kind == "peak_force" else "plant"
        args.append(("component", r.pop("component", str, default)))
    if kind == "iss_ratio":
        args.append(("acceleration", r.pop("acceleration", str, "payload_a")))
    window = r.pop("window", list)
    if window is not None:
        if (len(window) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                        for x in window) or window[0] > window[1]):
            raise r.err("window", f"must be [from, to] in s with from <= to, not {window}")
        args += [("from", float(window[0])), ("to", float(window[1]))]
    r.done()
    return MetricSpec(name, kind, tuple(args))


def plant_geometry_names() -> Sequence[str]:
    """The plant parameters that set the nominal leg lengths (for peak_stroke)."""
    return ("base_joint_radius", "top_joint_radius", "base_pair_half_angle",
            "top_pair_half_angle", "height", "com_height")
