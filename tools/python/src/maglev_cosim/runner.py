"""The fmpy co-simulation runner: the same algorithm, checks and CSV as the Rust master
(tools/cosim/src/master/), on fmpy's FMU2Slave / FMU3Slave.

Exact semantics (those of the Rust master, mirrored step by step):

Time is t_n = t_start + n·h with n an integer (never accumulated). N = (t_stop − t_start)/h
must be a whole number (within 1e-9 relative).

Initialization: every component is instantiated (in SSD order), its parameter values are set
(SSV bindings in file order — the system's, then each component's — then ``--param``, which
therefore wins), then all enter initialization mode (start time t_start, stop time t_stop, no
tolerance), the exchange below runs once at t_start with every component, and all exit
initialization mode.

At each communication point t_n (n = 0 … N):

1. exchange: CSV inputs of the components are set to their values at t_n; then the schedule
   runs. Gauss–Seidel: the ports in topological order of the direct-feedthrough graph
   (:mod:`maglev_cosim.graph`, a port of graph.rs): each batch either reads some outputs of
   one component into the runner's buffers or writes some inputs of one component from
   them. Jacobi: all connected outputs are read first, then all inputs written.
2. the recorded variables are read and, at output points (n a multiple of output interval / h,
   and n = N), a row is written;
3. every component doStep(t_n, h) (if n < N), in SSD order, noSetFMUStatePriorToCurrentPoint
   true.

A component with its own step H_c = m·h takes part only at its own points n = 0, m, 2m, …
(and N: its last step is shortened to end at t_stop); between them its outputs are held.

Error control (``--error-control TOL``) is step doubling with FMU-state rollback, as in the
Rust master (steps h/2^k, k ≤ 10, integer ticks of h/2^11).

CSV: header ``time,comp.var,...``; Real values and time in the shortest form that reads back
to the same float, laid out as the Rust master writes it (``results.format_f64``: ``0.001``,
``1.5e-7``); Integer and Boolean columns as integers. Default
recording set: every non-String output of every component, components in SSD order, variables
in model-description order.
"""

from __future__ import annotations

import ctypes
import math
import sys
import time as _time
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

from . import ssp as sspmod
from .fmu import BOOLEAN, INTEGER, REAL, STRING, CosimError, Slave, unit_of, value_kind
from .graph import GET, AlgebraicLoop, PortGraph
from .results import format_f64

KMAX = 10
#: error control counts time in ticks of h/2^(KMAX+1), so that the smallest step h/2^KMAX still
#: has two whole half steps (as cosim's master/error_control.rs)
TICK_BITS = KMAX + 1
GAUSS_SEIDEL, JACOBI = "gauss-seidel", "jacobi"


# ---------------------------------------------------------------- numbers as Rust does them

def is_discard(e: CosimError) -> bool:
    """Whether an error is an FMU's fmiDiscard: a step it could not take in one piece, which
    error control retries shorter."""
    return e.problem.startswith("returned Discard")


def rust_round(v: float) -> float:
    """f64::round: half away from zero, exact."""
    a = abs(v)
    f = math.floor(a)
    r = f + 1.0 if a - f >= 0.5 else f
    return math.copysign(r, v)


def parse_f64(s: str) -> Optional[float]:
    """model_description::parse_f64 (xs:double plus Rust's f64 syntax): the SSV reading of
    `ssp.parse_double`, but without Python's digit separators (`1_000`) and the empty string."""
    t = s.strip()
    if "_" in t or t == "":
        return None
    return sspmod.parse_double(t)


def multiple_of(x: float, h: float) -> Optional[int]:
    m = rust_round(x / h)
    if m >= 1.0 and abs(m * h - x) <= 1e-9 * max(abs(x), h):
        return int(m)
    return None


# ---------------------------------------------------------------- options

@dataclass
class Options:
    start_time: Optional[float] = None
    stop_time: Optional[float] = None
    step: float = 1e-3
    algorithm: str = GAUSS_SEIDEL
    params: List[Tuple[str, str]] = field(default_factory=list)
    record: List[str] = field(default_factory=list)
    output_interval: Optional[float] = None
    input: Optional[str] = None
    input_hold: bool = False
    error_control: Optional[float] = None
    component_steps: List[Tuple[str, float]] = field(default_factory=list)
    #: "quiet", "warnings" or "all"
    log: str = "warnings"


@dataclass
class Summary:
    steps: int = 0
    rows: int = 0
    rejected: int = 0
    terminated_at: Optional[float] = None
    wall: float = 0.0


# ---------------------------------------------------------------- checks of the system

def _settable(v) -> Optional[str]:
    """None if the runner may set v before initialization, else why not (as cosim's master/parameters.rs)."""
    c, var = v.causality, v.variability
    if c == "parameter" and var == "constant":
        return "is a constant"
    if c in ("parameter", "input"):
        return None
    if c == "structuralParameter":
        return "is a structural parameter (configuration mode is not supported)"
    if c == "independent":
        return "is the independent variable"
    if var != "constant" and v.initial in ("exact", "approx") and v.start is not None:
        return None
    return f"cannot be set (causality {c}, variability {var})"


def _literal_for(kind: str, lit_kind: str, value):
    if kind == REAL and lit_kind == REAL:
        return float(value)
    if kind == REAL and lit_kind == INTEGER:
        return float(value)
    if kind == lit_kind == INTEGER and not _INT32[0] <= value <= _INT32[1]:
        raise ValueError(f"{value} is outside the Int32 range of the variable")
    if kind == lit_kind and kind in (INTEGER, BOOLEAN, STRING):
        return value
    raise ValueError(f"type mismatch: a {lit_kind} value for a {kind} variable")


#: The range of an FMI 2.0 Integer / FMI 3.0 Int32 (as cosim: a wider value is refused).
_INT32 = (-2**31, 2**31 - 1)


def _parse_value(kind: str, s: str):
    if kind == REAL:
        v = parse_f64(s)
        if v is None:
            raise ValueError(f"'{s}' is not a number")
        return v
    if kind == INTEGER:
        t = s.strip()
        if not t or "_" in t:
            raise ValueError(f"'{s}' is not an integer")
        try:
            i = int(t)
        except ValueError:
            raise ValueError(f"'{s}' is not an integer (Int32)") from None
        if not _INT32[0] <= i <= _INT32[1]:
            raise ValueError(f"'{s}' is not an integer (Int32)")
        return i
    if kind == BOOLEAN:
        b = sspmod.parse_bool(s)
        if b is None:
            raise ValueError(f"'{s}' is not a boolean (true/false/1/0)")
        return b
    return s


@dataclass
class Setting:
    comp: int
    var: object
    kind: str
    value: object
    origin: str


class FmuInfo:
    """What the runner needs of an FMU before instantiating it (fmpy's model description)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.file = str(path)
        try:
            self.md = read_model_description(self.file)
        except Exception as e:  # noqa: BLE001
            raise CosimError(self.file, "modelDescription.xml", str(e)) from e
        self.version = self.md.fmiVersion
        self.vars = {v.name: v for v in self.md.modelVariables}
        self._deps = {}
        for u in self.md.outputs:
            self._deps[u.variable.valueReference] = (
                None if u.dependencies is None else {d.valueReference for d in u.dependencies})

    def variable(self, name: str):
        return self.vars.get(name)

    def kind(self, v) -> Optional[str]:
        return value_kind(v, self.version)

    def unit(self, v) -> Optional[str]:
        return unit_of(self.md, v)

    def outputs(self):
        return [v for v in self.md.modelVariables if v.causality == "output"]

    def inputs(self):
        return [v for v in self.md.modelVariables if v.causality == "input"]

    def output_depends_on(self, out_vr: int, in_vr: int) -> bool:
        if out_vr not in self._deps:
            return True
        d = self._deps[out_vr]
        return True if d is None else in_vr in d

    def can_get_and_set_state(self) -> bool:
        cs = self.md.coSimulation
        return bool(cs and cs.canGetAndSetFMUstate)


class System:
    """A description checked against its FMUs: connections resolved to value references, the
    feedthrough graph built, parameter values checked. Instantiates nothing."""

    def __init__(self, desc: sspmod.SystemDescription, fmus: Optional[List[FmuInfo]] = None):
        self.desc = desc
        self.file = desc.file
        self.names = [c.name for c in desc.components]
        if fmus is None:
            fmus = []
            for c in desc.components:
                if c.path is None:
                    raise CosimError(desc.file, f"Component {c.name}@source", "not resolved")
                fmus.append(FmuInfo(c.path))
        self.fmus = fmus
        n = len(self.names)
        self.graph = PortGraph.new(self.names)
        self.out_ports: List[List[Tuple[int, str]]] = [[] for _ in range(n)]
        self.in_ports: List[List[Tuple[int, str]]] = [[] for _ in range(n)]
        self.connected: Dict[Tuple[int, int], str] = {}
        self.system_inputs: List[Tuple[str, List[Tuple[int, int, str]]]] = []
        self.step_of = [c.step for c in desc.components]
        self.start_time = desc.start_time
        self.stop_time = desc.stop_time
        for conn in desc.connections:
            self._connect(conn)
        for c in range(n):
            for o, (vo, _) in enumerate(self.out_ports[c]):
                for i, (vi, _) in enumerate(self.in_ports[c]):
                    if self.fmus[c].output_depends_on(vo, vi):
                        self.graph.feedthrough[c][o].append(i)
        self.settings: List[Setting] = []
        for p in desc.parameters:
            s = self._check_parameter(p)
            if s is not None:
                self.settings.append(s)

    def _connect(self, conn: sspmod.Connection):
        desc, file, label = self.desc, self.file, conn.label()

        def err(p):
            return CosimError(file, label, p)

        def end(el, c):
            if el is None:
                if any(k.name == c for k in desc.connectors):
                    return ("system", c)
                raise err(f"the system has no connector '{c}'")
            if el not in self.names:
                raise err(f"unknown component '{el}'")
            return (self.names.index(el), c)

        def var(c, name):
            comp = desc.components[c]
            decl = next((k for k in comp.connectors if k.name == name), None)
            if comp.connectors and decl is None:
                raise err(f"unknown connector: component '{comp.name}' declares no connector '{name}'")
            fmu = self.fmus[c]
            v = fmu.variable(name)
            if v is None:
                raise err(f"unknown connector: component '{comp.name}' ({fmu.file}) has no variable '{name}'")
            k = fmu.kind(v)
            if k is None:
                raise err(f"{comp.name}.{name} has type {v.type}, which the master does not move")
            if decl is not None and decl.kind_of_value is not None and decl.kind_of_value != k:
                raise err(f"type mismatch: connector {comp.name}.{name} is declared "
                          f"{decl.kind_of_value} in the SSD but the FMU's variable is {k}")
            unit = (decl.unit if decl is not None and decl.unit else None) or fmu.unit(v)
            return v, k, unit

        a = end(conn.start_element, conn.start_connector)
        b = end(conn.end_element, conn.end_connector)
        if a[0] == "system" and b[0] == "system":
            raise err("connects the system to itself")
        if b[0] == "system":
            ca, va = a
            v, _, _ = var(ca, va)
            if v.causality != "output":
                raise err(f"{self.names[ca]}.{va} is not an output (causality {v.causality})")
            return
        if a[0] == "system":
            s = a[1]
            cb, vb = b
            v, k, _ = var(cb, vb)
            if v.causality != "input":
                raise err(f"{self.names[cb]}.{vb} is not an input (causality {v.causality})")
            key = (cb, v.valueReference)
            if key in self.connected:
                raise err(f"input {self.names[cb]}.{vb} is connected twice (also by {self.connected[key]})")
            self.connected[key] = label
            for nm, d in self.system_inputs:
                if nm == s:
                    d.append((cb, v.valueReference, k))
                    break
            else:
                self.system_inputs.append((s, [(cb, v.valueReference, k)]))
            return
        (ca, va), (cb, vb) = a, b
        vo, ko, uo = var(ca, va)
        vi, ki, ui = var(cb, vb)
        if vo.causality != "output":
            raise err(f"start connector {self.names[ca]}.{va} is not an output (causality {vo.causality})")
        if vi.causality != "input":
            raise err(f"end connector {self.names[cb]}.{vb} is not an input (causality {vi.causality})")
        if ko != ki:
            raise err(f"type mismatch: {ko} output -> {ki} input")
        if ko == STRING:
            raise err("String connections are not supported")
        if uo is not None and ui is not None and uo != ui and not conn.suppress_unit_conversion:
            raise err(f"unit mismatch: '{uo}' -> '{ui}'")
        key = (cb, vi.valueReference)
        if key in self.connected:
            raise err(f"input {self.names[cb]}.{vb} is connected twice (also by {self.connected[key]})")
        self.connected[key] = label
        oi = self.graph.output(ca, va)
        if oi == len(self.out_ports[ca]):
            self.out_ports[ca].append((vo.valueReference, ko))
        ii = self.graph.input(cb, vb)
        if ii == len(self.in_ports[cb]):
            self.in_ports[cb].append((vi.valueReference, ki))
        self.graph.edges.append(((ca, oi), (cb, ii)))

    def _check_parameter(self, p: sspmod.ParameterValue) -> Optional[Setting]:
        if p.component not in self.names:
            raise CosimError(p.origin, "", f"unknown component '{p.component}'")
        c = self.names.index(p.component)
        fmu = self.fmus[c]
        v = fmu.variable(p.variable)
        if v is None:
            if p.lenient:
                return None
            raise CosimError(p.origin, "", f"component '{p.component}' ({fmu.file}) has no "
                                           f"variable '{p.variable}'")
        where = f"{p.component}.{p.variable}"
        why = _settable(v)
        if why:
            raise CosimError(p.origin, where, why)
        kind = fmu.kind(v)
        if kind is None:
            raise CosimError(p.origin, where, f"type {v.type} is not supported")
        try:
            value = _literal_for(kind, p.kind, p.value)
        except ValueError as e:
            raise CosimError(p.origin, where, str(e)) from None
        u = fmu.unit(v)
        if p.unit is not None and u is not None and p.unit != u:
            raise CosimError(p.origin, where, f"unit mismatch: the parameter set gives "
                                              f"'{p.unit}', the variable is in '{u}'")
        return Setting(c, v, kind, value, p.origin)

    def lookup(self, name: str):
        if "." not in name:
            raise ValueError(f"'{name}' is not of the form component.variable")
        c, v = name.split(".", 1)
        if c not in self.names:
            raise ValueError(f"unknown component '{c}' (components: {', '.join(self.names)})")
        ci = self.names.index(c)
        var = self.fmus[ci].variable(v)
        if var is None:
            raise ValueError(f"component '{c}' ({self.fmus[ci].file}) has no variable '{v}'")
        return ci, var

    def gauss_seidel(self):
        try:
            return self.graph.gauss_seidel()
        except AlgebraicLoop as e:
            cyc = e.ports
            comps = []
            for p in cyc:
                cpart = p.split(".", 1)[0]
                if not comps or comps[-1] != cpart:
                    comps.append(cpart)
            path = " -> ".join(cyc) + (f" -> {cyc[0]}" if cyc else "")
            raise CosimError(self.file, "algebraic loop",
                             f"a cycle of direct feedthrough through components {', '.join(comps)}: "
                             f"{path} (each output feeds the next input; each input feeds the next "
                             f"output directly); Gauss–Seidel cannot order it: use --algorithm "
                             f"jacobi or a component without direct feedthrough") from None


# ---------------------------------------------------------------- CSV inputs

class InputTable:
    """Time series for unconnected inputs (tools/cosim/src/input.rs)."""

    def __init__(self, file: str, text: str):
        self.file = file
        rows = [(ln, l) for ln, l in enumerate(text.splitlines())
                if l.strip() and not l.lstrip().startswith("#")]
        if not rows:
            raise CosimError(file, "header", "the file is empty")
        names = [s.strip().strip('"') for s in rows[0][1].split(",")]
        if names[0] != "time":
            raise CosimError(file, "header", f"the first column must be 'time', not '{names[0]}'")
        self.columns = names[1:]
        self.times: List[float] = []
        self.data: List[List[float]] = [[] for _ in self.columns]

        def cell(s):
            t = s.strip()
            if t == "true":
                return 1.0
            if t == "false":
                return 0.0
            return parse_f64(t)

        for ln, line in rows[1:]:
            cells = line.split(",")
            el = f"line {ln + 1}"
            if len(cells) != len(names):
                raise CosimError(file, el, f"{len(cells)} values, the header has {len(names)}")
            t = cell(cells[0])
            if t is None:
                raise CosimError(file, el, f"'{cells[0]}' is not a number")
            if self.times and t < self.times[-1]:
                raise CosimError(file, el, "times must not decrease")
            self.times.append(t)
            for k, c in enumerate(cells[1:]):
                v = cell(c)
                if v is None:
                    raise CosimError(file, el, f"'{c.strip()}' is not a number")
                self.data[k].append(v)
        if not self.times:
            raise CosimError(file, "", "no data rows")

    @classmethod
    def load(cls, path) -> "InputTable":
        try:
            text = Path(path).read_text()
        except OSError as e:
            raise CosimError(str(path), "", f"cannot read: {e}") from e
        return cls(str(path), text)

    def seek(self, t: float, cursor: int) -> int:
        n = len(self.times)
        while cursor > 0 and self.times[cursor] > t:
            cursor -= 1
        while cursor + 1 < n and self.times[cursor + 1] <= t:
            cursor += 1
        return cursor

    def value(self, col: int, t: float, k: int, interpolate: bool) -> float:
        v = self.data[col]
        if not interpolate or k + 1 >= len(self.times) or t <= self.times[k]:
            return v[k]
        t0, t1 = self.times[k], self.times[k + 1]
        if t1 <= t0:
            return v[k + 1]
        return v[k] + (v[k + 1] - v[k]) * ((t - t0) / (t1 - t0))


# ---------------------------------------------------------------- the simulation

class _Get:
    __slots__ = ("comp", "batches")

    def __init__(self, comp, batches):
        self.comp = comp
        self.batches = batches  # list of Batch (one per kind present)


class _Set:
    __slots__ = ("comp", "batches")

    def __init__(self, comp, batches):
        self.comp = comp
        # list of (Batch, [(j, src_values_array, k)])
        self.batches = batches


class Simulation:
    """An instantiated, initialized system, ready to run (see the module documentation)."""

    def __init__(self, system: System, opts: Options):
        self.sys = system
        file = system.file
        n = len(system.names)
        h = opts.step
        if not (h > 0.0 and math.isfinite(h)):
            raise CosimError("", "--step", f"must be positive, not {h}")
        t0 = opts.start_time if opts.start_time is not None else (
            system.start_time if system.start_time is not None else 0.0)
        t_stop = opts.stop_time if opts.stop_time is not None else system.stop_time
        if t_stop is None:
            raise CosimError(file, "DefaultExperiment",
                             "no stop time: give --stop-time or ssd:DefaultExperiment@stopTime")
        n_steps = multiple_of(t_stop - t0, h)
        if n_steps is None:
            raise CosimError("", "--stop-time", f"stop time − start time = {t_stop - t0} is not "
                                                f"a positive whole number of steps of {h}")
        out_every = 1
        if opts.output_interval is not None:
            out_every = multiple_of(opts.output_interval, h)
            if out_every is None:
                raise CosimError("", "--output-interval",
                                 f"{opts.output_interval} is not a multiple of the step {h}")
        mult = [1] * n
        for c, s in enumerate(system.step_of):
            if s is not None:
                m = multiple_of(s, h)
                if m is None:
                    raise CosimError(file, f"Component {system.names[c]} CommunicationStep",
                                     f"{s} is not a multiple of the base step {h}")
                mult[c] = m
        for name, s in opts.component_steps:
            if name not in system.names:
                raise CosimError("", "--component-step", f"unknown component '{name}'")
            m = multiple_of(s, h)
            if m is None:
                raise CosimError("", "--component-step",
                                 f"{s} for {name} is not a multiple of the base step {h}")
            mult[system.names.index(name)] = m
        self.tol = None
        if opts.error_control is not None:
            tol = opts.error_control
            if not tol > 0.0:
                raise CosimError("", "--error-control", "must be positive")
            if any(m != 1 for m in mult):
                raise CosimError("", "--error-control",
                                 "cannot be combined with components at their own steps")
            cannot = [f"{nm} ({f.file})" for f, nm in zip(system.fmus, system.names)
                      if not f.can_get_and_set_state()]
            if cannot:
                raise CosimError("", "--error-control",
                                 "needs FMUs that can get and set their state "
                                 f"(canGetAndSetFMUstate); these cannot: {', '.join(cannot)}")
            self.tol = tol
        if opts.algorithm == GAUSS_SEIDEL:
            steps = system.gauss_seidel()
        elif opts.algorithm == JACOBI:
            steps = system.graph.jacobi()
        else:
            raise CosimError("", "--algorithm", f"unknown algorithm '{opts.algorithm}'")

        # Instances (in SSD order) and parameters.
        echo = {"quiet": None, "warnings": 1, "all": 0}.get(opts.log, 1)
        self.insts: List[Slave] = []
        try:
            for c in range(n):
                s = Slave(system.fmus[c].path, system.names[c], echo_level=echo,
                          logging_on=opts.log == "all", model_description=system.fmus[c].md)
                self.insts.append(s)
                if opts.log == "all":
                    try:
                        s.fmu.setDebugLogging(True, [])
                    except FMICallException as e:
                        raise s._fail(e) from e
            self._setup(system, opts, steps, n, mult, t0, t_stop, h, n_steps, out_every)
        except BaseException:
            self.free()
            raise

    def _setup(self, system, opts, steps, n, mult, t0, t_stop, h, n_steps, out_every):
        insts = self.insts
        # Schedule -> actions with buffers (the Get batches are the value buffers).
        slot = [[None] * len(v) for v in system.out_ports]
        src_of = [[None] * len(v) for v in system.in_ports]
        for (a, o), (b, i) in system.graph.edges:
            src_of[b][i] = (a, o)
        self.actions = []
        for kind_, c, ports in steps:
            if kind_ == GET:
                by_kind: Dict[str, List[int]] = {}
                for o in ports:
                    vr, k = system.out_ports[c][o]
                    by_kind.setdefault(k, []).append((o, vr))
                batches = []
                for k in (REAL, INTEGER, BOOLEAN):
                    if k in by_kind:
                        b = insts[c].batch(k, [vr for _, vr in by_kind[k]])
                        for j, (o, _) in enumerate(by_kind[k]):
                            slot[c][o] = (b, j)
                        batches.append(b)
                self.actions.append(_Get(c, batches))
            else:
                by_kind = {}
                for i in ports:
                    vr, k = system.in_ports[c][i]
                    a, o = src_of[c][i]
                    by_kind.setdefault(k, []).append((vr, slot[a][o]))
                batches = []
                for k in (REAL, INTEGER, BOOLEAN):
                    if k in by_kind:
                        b = insts[c].batch(k, [vr for vr, _ in by_kind[k]])
                        copies = [(j, sb.values, sj) for j, (_, (sb, sj)) in enumerate(by_kind[k])]
                        batches.append((b, copies))
                self.actions.append(_Set(c, batches))
        self.get_batches = [b for a in self.actions if isinstance(a, _Get) for b in a.batches]

        settings = list(system.settings)
        for name, value in opts.params:
            el = f"--param {name}={value}"
            try:
                c, v = system.lookup(name)
            except ValueError as e:
                raise CosimError("", el, str(e)) from None
            why = _settable(v)
            if why:
                raise CosimError("", el, f"{name} {why}")
            kind = system.fmus[c].kind(v)
            if kind is None:
                raise CosimError("", el, f"type {v.type} is not supported")
            try:
                lit = _parse_value(kind, value)
            except ValueError as e:
                raise CosimError("", el, str(e)) from None
            settings.append(Setting(c, v, kind, lit, el))
        for s in settings:
            try:
                insts[s.comp].set_value(s.var, s.value)
            except CosimError as e:
                raise CosimError(s.origin, e.element, e.problem) from None

        # CSV inputs.
        self.csv = None
        if opts.input is not None:
            table = InputTable.load(opts.input)
            sets: Dict[int, Dict[str, List[Tuple[int, int]]]] = {}
            order: List[int] = []
            for col, name in enumerate(table.columns):
                el = f"column {name}"
                dests = None
                for sname, d in system.system_inputs:
                    if sname == name:
                        dests = list(d)
                        break
                if dests is None:
                    try:
                        c, v = system.lookup(name)
                    except ValueError as e:
                        raise CosimError(table.file, el, str(e)) from None
                    if v.causality != "input":
                        raise CosimError(table.file, el,
                                         f"{name} is not an input (causality {v.causality})")
                    if (c, v.valueReference) in system.connected:
                        raise CosimError(table.file, el,
                                         f"input {name} is connected "
                                         f"({system.connected[(c, v.valueReference)]}): it cannot "
                                         "also come from the CSV")
                    k = system.fmus[c].kind(v)
                    if k is None or k == STRING:
                        raise CosimError(table.file, el, f"type {v.type} is not supported")
                    dests = [(c, v.valueReference, k)]
                for c, vr, k in dests:
                    if c not in sets:
                        sets[c] = {}
                        order.append(c)
                    sets[c].setdefault(k, []).append((vr, col))
            csv_sets = []
            for c in order:
                bs = []
                for k in (REAL, INTEGER, BOOLEAN):
                    if k in sets[c]:
                        b = insts[c].batch(k, [vr for vr, _ in sets[c][k]])
                        bs.append((k, b, [col for _, col in sets[c][k]]))
                csv_sets.append((c, bs))
            self.csv = (table, csv_sets, not opts.input_hold)
            self.csv_cursor = 0

        # Recording.
        self.columns: List[str] = []
        self.col_int: List[bool] = []
        rec: Dict[int, Dict[str, List[Tuple[int, int]]]] = {c: {} for c in range(n)}

        def add(c, v, k, name):
            col = len(self.columns)
            self.columns.append(name)
            self.col_int.append(k != REAL)
            rec[c].setdefault(k, []).append((v.valueReference, col))

        if not opts.record:
            for c in range(n):
                for v in system.fmus[c].outputs():
                    k = system.fmus[c].kind(v)
                    if k is not None and k != STRING:
                        add(c, v, k, f"{system.names[c]}.{v.name}")
        else:
            for name in opts.record:
                el = f"--record {name}"
                try:
                    c, v = system.lookup(name)
                except ValueError as e:
                    raise CosimError("", el, str(e)) from None
                k = system.fmus[c].kind(v)
                if k is None or k == STRING:
                    raise CosimError("", el, f"type {v.type} cannot be recorded")
                add(c, v, k, name)
        self.rec = []
        for c in range(n):
            groups = []
            for k in (REAL, INTEGER, BOOLEAN):
                if k in rec[c]:
                    b = insts[c].batch(k, [vr for vr, _ in rec[c][k]])
                    groups.append((k, b, [col for _, col in rec[c][k]]))
            if groups:
                self.rec.append((c, groups))
        self.row = [0.0] * len(self.columns)

        # Error control groups: every Real output of every component.
        self.ec_groups = []
        if self.tol is not None:
            for c in range(n):
                vrs = [v.valueReference for v in system.fmus[c].outputs()
                       if system.fmus[c].kind(v) == REAL]
                self.ec_groups.append((c, insts[c].batch(REAL, vrs), insts[c].batch(REAL, vrs)))
            self.ec_states = [ctypes.c_void_p() for _ in range(n)]
            self.ec_backup = None

        self.n = n
        self.mult = mult
        self.next = [0] * n
        self.at = [True] * n
        self.all = [True] * n
        self.t0, self.h, self.n_steps, self.out_every = t0, h, n_steps, out_every
        self.t_stop = t_stop

        # Initialization.
        for inst in insts:
            inst.enter_initialization_mode(t0, t_stop)
        self.exchange_at(t0, True)
        for inst in insts:
            inst.exit_initialization_mode()

    # ------------------------------------------------------------ the loop pieces
    def exchange_at(self, t: float, all_: bool):
        at = self.all if all_ else self.at
        insts = self.insts
        if self.csv is not None:
            table, sets, interp = self.csv
            self.csv_cursor = k = table.seek(t, self.csv_cursor)
            for c, bs in sets:
                if not at[c]:
                    continue
                for kind, b, cols in bs:
                    vals = b.values
                    for j, col in enumerate(cols):
                        if kind == REAL:
                            vals[j] = table.value(col, t, k, interp)
                        elif kind == INTEGER:
                            vals[j] = int(rust_round(table.value(col, t, k, False)))
                        else:
                            vals[j] = table.value(col, t, k, False) != 0.0
                    insts[c].set(b)
        for a in self.actions:
            c = a.comp
            if not at[c]:
                continue
            if type(a) is _Get:
                inst = insts[c]
                for b in a.batches:
                    inst.get(b)
            else:
                inst = insts[c]
                for b, copies in a.batches:
                    dst = b.values
                    for j, src, k in copies:
                        dst[j] = src[k]
                    inst.set(b)

    def read_records(self, n: int, all_: bool):
        out_point = n % self.out_every == 0 or n == self.n_steps
        row = self.row
        for c, groups in self.rec:
            if (all_ or self.at[c]) and (out_point or self.mult[c] > 1):
                inst = self.insts[c]
                for kind, b, cols in groups:
                    vals = inst.get(b)
                    if kind == REAL:
                        for j, col in enumerate(cols):
                            row[col] = vals[j]
                    elif kind == INTEGER:
                        for j, col in enumerate(cols):
                            row[col] = float(vals[j])
                    else:
                        for j, col in enumerate(cols):
                            row[col] = 1.0 if vals[j] else 0.0

    def header(self) -> str:
        return "time" + "".join("," + c for c in self.columns) + "\n"

    def format_row(self, t: float) -> str:
        parts = [format_f64(t)]
        for v, is_int in zip(self.row, self.col_int):
            parts.append(str(int(v)) if is_int else format_f64(v))
        return ",".join(parts) + "\n"

    def run(self, w) -> Summary:
        start = _time.monotonic()
        w.write(self.header())
        s = self._run_error_control(w) if self.tol is not None else self._run_fixed(w)
        for inst in self.insts:
            inst.terminate()
        s.wall = _time.monotonic() - start
        return s

    def _run_fixed(self, w) -> Summary:
        s = Summary()
        N, h, t0 = self.n_steps, self.h, self.t0
        at, nxt, mult, insts = self.at, self.next, self.mult, self.insts
        n = 0
        while True:
            t = t0 + float(n) * h
            for c in range(self.n):
                at[c] = n == nxt[c] or n == N
            self.exchange_at(t, False)
            self.read_records(n, False)
            if n % self.out_every == 0 or n == N:
                w.write(self.format_row(t))
                s.rows += 1
            if n == N or s.terminated_at is not None:
                break
            for c in range(self.n):
                if at[c]:
                    m = min(mult[c], N - n)
                    term = insts[c].do_step(t, float(m) * h, True)
                    nxt[c] = n + m
                    if term:
                        ta = t0 + float(n + m) * h
                        print(f"maglev_cosim: {self.sys.names[c]} asked to terminate the "
                              f"simulation at t = {ta}", file=sys.stderr)
                        s.terminated_at = ta
            n += 1
            s.steps += 1
            if s.terminated_at is not None:
                for c in range(self.n):
                    nxt[c] = n
                t = t0 + float(n) * h
                for c in range(self.n):
                    at[c] = True
                self.exchange_at(t, True)
                self.read_records(n, True)
                w.write(self.format_row(t))
                s.rows += 1
                break
        return s

    # ------------------------------------------------------------ error control
    def _step_all(self, t: float, h: float) -> bool:
        term = False
        for inst in self.insts:
            term |= inst.do_step(t, h, False)
        return term

    def _save_all(self):
        for inst, st in zip(self.insts, self.ec_states):
            fn = "fmi3GetFMUState" if inst.is3 else "fmi2GetFMUstate"
            try:
                inst.fmu._call(fn, inst.c, byref(st))
            except FMICallException as e:
                raise inst._fail(e) from e
        self.ec_backup = [list(b.values) for b in self.get_batches]

    def _restore_all(self):
        for inst, st in zip(self.insts, self.ec_states):
            fn = "fmi3SetFMUState" if inst.is3 else "fmi2SetFMUstate"
            try:
                inst.fmu._call(fn, inst.c, st)
            except FMICallException as e:
                raise inst._fail(e) from e
        for b, saved in zip(self.get_batches, self.ec_backup):
            for j, v in enumerate(saved):
                b.values[j] = v

    def _read_err(self, second: bool):
        for c, a, b in self.ec_groups:
            self.insts[c].get(b if second else a)

    def _try_step(self, tick: int, st: int, time_) -> bool:
        """The step of `st` ticks from `tick` as one step and as two halves (these left done);
        returns whether a component asked to terminate."""
        hu = self.h / float(1 << TICK_BITS)
        t = time_(tick)
        self._save_all()
        term = self._step_all(t, float(st) * hu)
        self.exchange_at(time_(tick + st), True)
        self._read_err(False)
        self._restore_all()
        half = st // 2
        term |= self._step_all(t, float(half) * hu)
        self.exchange_at(time_(tick + half), True)
        term |= self._step_all(time_(tick + half), float(st - half) * hu)
        self.exchange_at(time_(tick + st), True)
        self._read_err(True)
        return term

    def _run_error_control(self, w) -> Summary:
        s = Summary()
        hu = self.h / float(1 << TICK_BITS)
        total = self.n_steps << TICK_BITS
        out_ticks = self.out_every << TICK_BITS
        k = 0
        tick = 0
        warned = False
        tol = self.tol
        t0 = self.t0

        def time_(tk):
            return t0 + float(tk) * hu

        self.exchange_at(time_(0), True)
        self.read_records(0, True)
        w.write(self.format_row(time_(0)))
        s.rows += 1
        while tick < total:
            st = 1 << (TICK_BITS - k)
            t = time_(tick)
            try:
                term = self._try_step(tick, st, time_)
            except CosimError as e:
                # A discarded step is one an FMU cannot take in one piece: retry it shorter.
                if k < KMAX and is_discard(e):
                    s.rejected += 1
                    self._restore_all()
                    k += 1
                    continue
                raise
            err = 0.0
            for _, a, b in self.ec_groups:
                for x, y in zip(a.values, b.values):
                    e = abs(x - y) / (tol * (1.0 + abs(y)))
                    if e > err or math.isnan(e):
                        err = math.inf if math.isnan(e) else e
            if err <= 1.0 or k == KMAX:
                if err > 1.0 and not warned:
                    print(f"maglev_cosim: error control: tolerance not met at t = {t} with the "
                          f"smallest step h/{1 << KMAX}; going on", file=sys.stderr)
                    warned = True
                tick += st
                s.steps += 1
                if tick % out_ticks == 0 or tick == total:
                    self.read_records(0, True)
                    w.write(self.format_row(time_(tick)))
                    s.rows += 1
                if term:
                    s.terminated_at = time_(tick)
                    break
                if err < 0.2 and k > 0 and tick % (2 * st) == 0:
                    k -= 1
            else:
                s.rejected += 1
                self._restore_all()
                k += 1
        return s

    def free(self):
        for i, inst in enumerate(getattr(self, "insts", [])):
            st = getattr(self, "ec_states", None)
            if st and st[i] and st[i].value:
                fn = "fmi3FreeFMUState" if inst.is3 else "fmi2FreeFMUstate"
                try:
                    inst.fmu._call(fn, inst.c, byref(st[i]))
                except Exception:  # noqa: BLE001
                    pass
            try:
                inst.free()
            except Exception:  # noqa: BLE001
                pass
        self.insts = []


# ---------------------------------------------------------------- entry points

def load_description(system: Optional[str], fmus: Sequence[str] = (),
                     resources: Sequence[str] = ()) -> sspmod.SystemDescription:
    res = [Path(r) for r in resources]
    if system is not None:
        return sspmod.load(system, res)
    if fmus:
        return quick([Path(f) for f in fmus])
    raise CosimError("", "run", "give a system (.ssp or .ssd) or FMUs with --fmu")


def quick(paths: Sequence[Path]) -> sspmod.SystemDescription:
    """Quick mode: FMUs connected by matching names (as the Rust master's quick mode)."""
    infos = [FmuInfo(p) for p in paths]
    names: List[str] = []
    for f in infos:
        base = f.md.modelName
        nm, k = base, 2
        while nm in names:
            nm = f"{base}_{k}"
            k += 1
        names.append(nm)
    conns = []
    for j, g in enumerate(infos):
        for inp in g.inputs():
            srcs = [i for i, f in enumerate(infos)
                    if i != j and any(o.name == inp.name for o in f.outputs())]
            if len(srcs) > 1:
                raise CosimError("quick mode", f"input {names[j]}.{inp.name}",
                                 f"ambiguous: output {inp.name} of "
                                 + " and ".join(names[i] for i in srcs))
            if srcs:
                conns.append(sspmod.Connection(names[srcs[0]], inp.name, names[j], inp.name))
    start = next((f.md.defaultExperiment.startTime for f in infos
                  if f.md.defaultExperiment is not None
                  and f.md.defaultExperiment.startTime is not None), None)
    d = sspmod.SystemDescription(
        file="quick mode", name="quick",
        components=[sspmod.Component(n, f.file, f.path) for f, n in zip(infos, names)],
        connectors=[], connections=conns, parameters=[],
        start_time=float(start) if start is not None else None, stop_time=None,
        base_dir=Path("."), parameter_sources=[])
    d._infos = infos
    return d


def run_description(desc: sspmod.SystemDescription, opts: Options, out: str) -> Summary:
    system = System(desc, getattr(desc, "_infos", None))
    sim = Simulation(system, opts)
    try:
        try:
            f = open(out, "w", newline="\n", buffering=1 << 16)
        except OSError as e:
            raise CosimError(str(out), "", f"cannot create: {e}") from e
        with f:
            return sim.run(f)
    finally:
        sim.free()


def run(system: Optional[str], opts: Options, out: str, fmus: Sequence[str] = (),
        resources: Sequence[str] = ()) -> Summary:
    desc = load_description(system, fmus, resources)
    try:
        return run_description(desc, opts, out)
    finally:
        desc.close()
