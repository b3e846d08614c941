"""One FMI 2.0 / 3.0 Co-Simulation instance on fmpy's FMU2Slave / FMU3Slave.

The wrapper hides the version differences the runner does not care about (setupExperiment,
Real vs Float64, Integer vs Int32, C-int vs C-bool Booleans), keeps the FMU's log messages
(the last error is quoted in exceptions), and moves values through ctypes arrays built once
(no per-call list conversion in the stepping loop).
"""

from __future__ import annotations

import inspect
import itertools
import weakref
import ctypes
import shutil
import sys
import tempfile
from ctypes import byref
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, List, Optional, Sequence

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from .pythonfmu_host import release_py_state

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

#: kinds of values the runner moves (FMI 3.0 Float32, Int8..UInt64, Binary, Clock are not moved,
#: like the Rust master)
REAL, INTEGER, BOOLEAN, STRING = "Real", "Integer", "Boolean", "String"


class CosimError(Exception):
    """An error of the runner: names the file, the element and the problem."""

    def __init__(self, file: str, element: str, problem: str):
        self.file, self.element, self.problem = str(file), str(element), str(problem)
        parts = [p for p in (self.file, self.element, self.problem) if p]
        super().__init__(": ".join(parts))


def value_kind(var, fmi_version: str) -> Optional[str]:
    """The kind of an fmpy ModelVariable as the runner moves it, or None (not moved)."""
    t = var.type
    if t in ("Real", "Float64"):
        return REAL
    if t in ("Integer", "Int32"):
        return INTEGER
    if t == "Enumeration" and fmi_version.startswith("2"):
        return INTEGER
    if t == "Boolean":
        return BOOLEAN
    if t == "String":
        return STRING
    return None


def unit_of(md, var) -> Optional[str]:
    """The declared unit of a variable: its own, or that of its declared type."""
    u = getattr(var, "unit", None)
    if u:
        return u
    dt = getattr(var, "declaredType", None)
    if dt is not None and getattr(dt, "unit", None):
        return dt.unit
    return None


@dataclass
class LogRecord:
    instance: str
    status: int
    category: str
    message: str


class LogSink:
    """Collects an instance's log messages; prints those at or above `echo_level` on stderr."""

    def __init__(self, instance: str, echo_level: int = 1, stream=None):
        self.instance = instance
        self.echo_level = echo_level
        self.stream = stream
        self.records: List[LogRecord] = []

    def __call__(self, status: int, category: bytes | str | None, message: bytes | str | None):
        dec = lambda s: s.decode("utf-8", "replace") if isinstance(s, bytes) else (s or "")
        rec = LogRecord(self.instance, int(status), dec(category), dec(message))
        self.records.append(rec)
        if self.echo_level is not None and rec.status >= self.echo_level:
            label = STATUS[rec.status] if 0 <= rec.status < len(STATUS) else str(rec.status)
            print(f"[{self.instance}] {label} {rec.category}: {rec.message}",
                  file=self.stream or sys.stderr)

    def last_error(self) -> str:
        for r in reversed(self.records):
            if r.status >= 3:
                return r.message
        return ""


# fmpy's native logger proxy (fmpy.logging.addLoggerProxy) keeps the last registered Python
# logger in one process-wide pointer and calls it for every FMI 2.0 instance that logs through
# the proxy, ours or not (fmpy.ssp's, say). A thunk per instance would leave that pointer
# dangling once the instance is gone, and the next FMU to log would crash the process. So one
# thunk lives as long as the module and dispatches to the instance's sink by the
# componentEnvironment token.
_SINKS: "dict[int, weakref.WeakMethod | Callable]" = {}
_NEXT_TOKEN = itertools.count(1)
_FMI2_LOGGER = None


def _dispatch_fmi2_log(env, instance_name, status, category, message):
    ref = _SINKS.get(env or 0)
    sink = ref() if isinstance(ref, weakref.WeakMethod) else ref
    if sink is not None:
        sink(status, category, message)


def _release_sink(token: int) -> None:
    _SINKS.pop(token, None)


def make_fmi2_callbacks(sink: Callable[[int, object, object], None]):
    """fmi2CallbackFunctions whose logger calls sink(status, category, message).

    fmpy's native logger proxy formats the variadic message first (ctypes cannot receive
    varargs). Keep the returned object alive as long as the instance; its sink is dropped with
    it (the callbacks object's finalizer).
    """
    global _FMI2_LOGGER
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    from fmpy import calloc, free
    from fmpy.logging import addLoggerProxy

    if _FMI2_LOGGER is None:
        _FMI2_LOGGER = fmi2CallbackLoggerTYPE(_dispatch_fmi2_log)
    token = next(_NEXT_TOKEN)
    _SINKS[token] = weakref.WeakMethod(sink) if inspect.ismethod(sink) else sink
    cb = fmi2CallbackFunctions()
    cb.logger = _FMI2_LOGGER
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.componentEnvironment = token
    addLoggerProxy(byref(cb))
    weakref.finalize(cb, _release_sink, token)
    return cb


def make_fmi3_log_message(sink: Callable[[int, object, object], None]):
    """A logMessage callback for FMU3Slave.instantiate."""

    def log_message(env, status, category, message):
        sink(status, category, message)

    return log_message


class Slave:
    """A Co-Simulation instance of one FMU, unpacked into its own temporary directory."""

    def __init__(self, fmu_path: str | Path, instance_name: str, echo_level: int = 1,
                 logging_on: bool = False, model_description=None):
        self.file = str(fmu_path)
        self.instance_name = instance_name
        try:
            self.md = model_description or read_model_description(self.file)
        except Exception as e:  # noqa: BLE001
            raise CosimError(self.file, "modelDescription.xml", f"cannot read: {e}") from e
        if self.md.coSimulation is None:
            raise CosimError(self.file, "modelDescription.xml: CoSimulation",
                             "the FMU has no Co-Simulation interface")
        self.version = self.md.fmiVersion
        self.is3 = self.version.startswith("3")
        self.log = LogSink(instance_name, echo_level)
        self._dir = tempfile.mkdtemp(prefix="maglev-cosim-fmu-")
        try:
            extract(self.file, self._dir)
        except Exception as e:  # noqa: BLE001
            shutil.rmtree(self._dir, ignore_errors=True)
            raise CosimError(self.file, "", f"cannot unzip: {e}") from e
        ident = self.md.coSimulation.modelIdentifier
        kw = dict(guid=self.md.guid, unzipDirectory=self._dir, modelIdentifier=ident,
                  instanceName=instance_name)
        try:
            if self.is3:
                from fmpy.fmi3 import FMU3Slave
                self.fmu = FMU3Slave(**kw)
                self._log_cb = make_fmi3_log_message(self.log)
                self.fmu.instantiate(loggingOn=logging_on, logMessage=self._log_cb)
                # With loggingOn = false an FMI 3.0 FMU logs errors at most (FMI 3.0.2
                # §2.3.1): ask for the warnings too, in the categories it declares.
                names = [c.name for c in (getattr(self.md, "logCategories", None) or [])]
                wanted = [n for n in ("logStatusWarning", "logStatusDiscard") if n in names]
                if wanted and not logging_on:
                    # Best effort, as cosim: the FMU's next call says if it minded.
                    try:
                        self.fmu.setDebugLogging(True, wanted)
                    except FMICallException:
                        pass
            else:
                from fmpy.fmi2 import FMU2Slave
                self.fmu = FMU2Slave(**kw)
                self._callbacks = make_fmi2_callbacks(self.log)
                self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        except FMICallException as e:
            self._cleanup()
            raise self._fail(e) from e
        except Exception as e:  # noqa: BLE001
            self._cleanup()
            last = self.log.last_error()
            raise CosimError(self.file, "instantiate",
                             f"{e}" + (f"; the FMU said: {last}" if last else "")) from e
        self.c = self.fmu.component
        self.vars = {v.name: v for v in self.md.modelVariables}
        self._freed = False
        self._bind()

    # ------------------------------------------------------------------ plumbing
    def _bind(self):
        f = self.fmu
        if self.is3:
            from fmpy.fmi3 import fmi3Float64, fmi3Int32, fmi3Boolean, fmi3String, fmi3ValueReference
            self._ctype = {REAL: fmi3Float64, INTEGER: fmi3Int32, BOOLEAN: fmi3Boolean,
                           STRING: fmi3String}
            self._vrtype = fmi3ValueReference
            self._get = {REAL: f.fmi3GetFloat64, INTEGER: f.fmi3GetInt32,
                         BOOLEAN: f.fmi3GetBoolean, STRING: f.fmi3GetString}
            self._set = {REAL: f.fmi3SetFloat64, INTEGER: f.fmi3SetInt32,
                         BOOLEAN: f.fmi3SetBoolean, STRING: f.fmi3SetString}
        else:
            from fmpy.fmi2 import fmi2Real, fmi2Integer, fmi2Boolean, fmi2String, fmi2ValueReference
            self._ctype = {REAL: fmi2Real, INTEGER: fmi2Integer, BOOLEAN: fmi2Boolean,
                           STRING: fmi2String}
            self._vrtype = fmi2ValueReference
            self._get = {REAL: f.fmi2GetReal, INTEGER: f.fmi2GetInteger,
                         BOOLEAN: f.fmi2GetBoolean, STRING: f.fmi2GetString}
            self._set = {REAL: f.fmi2SetReal, INTEGER: f.fmi2SetInteger,
                         BOOLEAN: f.fmi2SetBoolean, STRING: f.fmi2SetString}

    def _fail(self, e: FMICallException, where: str = "") -> CosimError:
        last = self.log.last_error()
        st = STATUS[e.status] if 0 <= e.status < len(STATUS) else str(e.status)
        el = f"{e.function} (instance {self.instance_name}){where}"
        return CosimError(self.file, el, f"returned {st}" + (f": {last}" if last else ""))

    def batch(self, kind: str, vrs: Sequence[int]) -> "Batch":
        """Prebuilt arrays for repeated get/set of these value references."""
        n = len(vrs)
        return Batch(kind, (self._vrtype * n)(*vrs), (self._ctype[kind] * n)(), n)

    def _transfer(self, calls, b: "Batch") -> None:
        """One get or set call (`calls`: the getters or setters by kind) on the batch."""
        if b.n:
            try:
                if self.is3:
                    calls[b.kind](self.c, b.vrs, b.n, b.values, b.n)
                else:
                    calls[b.kind](self.c, b.vrs, b.n, b.values)
            except FMICallException as e:
                raise self._fail(e) from e

    def get(self, b: "Batch"):
        """Reads the batch's variables into b.values (returns the ctypes array)."""
        self._transfer(self._get, b)
        return b.values

    def set(self, b: "Batch"):
        """Writes b.values to the batch's variables."""
        self._transfer(self._set, b)

    def set_value(self, var, value):
        """Sets one variable (a parameter or start value) from a Python value."""
        kind = value_kind(var, self.version)
        if kind is None:
            raise CosimError(self.file, f"variable {var.name}",
                             f"type {var.type} is not supported")
        b = self.batch(kind, [var.valueReference])
        if kind == STRING:
            b.values[0] = str(value).encode("utf-8")
        elif kind == BOOLEAN:
            b.values[0] = bool(value)
        elif kind == INTEGER:
            b.values[0] = int(value)
        else:
            b.values[0] = float(value)
        self.set(b)

    def enter_initialization_mode(self, start_time: float, stop_time: Optional[float],
                                  tolerance: Optional[float] = None):
        try:
            if self.is3:
                self.fmu.enterInitializationMode(tolerance=tolerance, startTime=start_time,
                                                 stopTime=stop_time)
            else:
                self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time,
                                         stopTime=stop_time)
                self.fmu.enterInitializationMode()
        except FMICallException as e:
            raise self._fail(e) from e

    def exit_initialization_mode(self):
        try:
            self.fmu.exitInitializationMode()
        except FMICallException as e:
            raise self._fail(e) from e

    def do_step(self, t: float, h: float, no_set_prior: bool = True) -> bool:
        """One communication step; returns True when the FMU asks to end the simulation."""
        f = self.fmu
        try:
            if self.is3:
                ev, term, early, last = (ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(),
                                         ctypes.c_double())
                st = f._functions["fmi3DoStep"](self.c, t, h, bool(no_set_prior), byref(ev), byref(term),
                                                byref(early), byref(last))
                if st in (0, 1) or (st == 2 and term.value):
                    return bool(term.value)
                raise FMICallException("fmi3DoStep", st)
            st = f._functions["fmi2DoStep"](self.c, t, h, 1 if no_set_prior else 0)
            if st in (0, 1):
                return False
            if st == 2:
                from fmpy.fmi2 import fmi2Terminated, fmi2Boolean
                v = fmi2Boolean(0)
                try:
                    s2 = f._functions["fmi2GetBooleanStatus"](self.c, fmi2Terminated, byref(v))
                except Exception:  # noqa: BLE001
                    s2 = 3
                if s2 == 0 and v.value:
                    return True
            raise FMICallException("fmi2DoStep", st)
        except FMICallException as e:
            raise self._fail(e, f" at t = {t!r} s, step {h!r} s") from e

    def terminate(self):
        try:
            self.fmu.terminate()
        except FMICallException as e:
            raise self._fail(e) from e

    def free(self):
        if getattr(self, "_freed", True):
            return
        self._freed = True
        try:
            self.fmu.freeInstance()
            # A pythonfmu binary would otherwise corrupt this process's heap at exit.
            release_py_state(self._dir, self.md.coSimulation.modelIdentifier)
        finally:
            self._cleanup()

    def _cleanup(self):
        shutil.rmtree(self._dir, ignore_errors=True)

    def __del__(self):
        try:
            self.free()
        except Exception:  # noqa: BLE001
            pass


@dataclass
class Batch:
    kind: str
    vrs: object
    values: object
    n: int
