"""The options of the `run` command, shared by the command line (`cli`) and the cross-check
(`crosscheck`, which runs the fmpy runner with the Rust master's arguments): the argparse flags,
their parse into `runner.Options`, and the global preloading of libraries. Below both; imports
only `fmu` and `runner`."""

from __future__ import annotations

import argparse


def split_kv(s: str, what: str):
    """(NAME, VALUE) of a `NAME=VALUE` argument of option `what`, stripped."""
    if "=" not in s:
        from .fmu import CosimError
        raise CosimError("", what, f"'{s}' is not of the form NAME=VALUE")
    a, b = s.split("=", 1)
    return a.strip(), b.strip()


def add_run_options(p: argparse.ArgumentParser, step_required: bool = True):
    p.add_argument("--stop-time", type=float, help="stop time (default: the SSD's DefaultExperiment@stopTime)")
    p.add_argument("--start-time", type=float, help="start time (default: DefaultExperiment@startTime, else 0)")
    p.add_argument("--step", type=float, required=step_required, help="base communication step h")
    p.add_argument("--algorithm", choices=["gauss-seidel", "jacobi"], default="gauss-seidel")
    p.add_argument("--param", action="append", default=[], metavar="COMP.VAR=VALUE",
                   help="parameter override (repeat); set after the SSV bindings")
    p.add_argument("--record", action="append", default=[], metavar="COMP.VAR",
                   help="variable to record (repeat); default: all outputs of all components")
    p.add_argument("--output-interval", type=float, help="a multiple of the step (default: the step)")
    p.add_argument("--input", help="CSV time series for unconnected inputs: header time,comp.var,...")
    p.add_argument("--input-hold", action="store_true", help="zero-order hold for Real CSV inputs")
    p.add_argument("--error-control", type=float, metavar="TOL",
                   help="step doubling with FMU-state rollback (as the Rust master)")
    p.add_argument("--component-step", action="append", default=[], metavar="COMP=H",
                   help="a component's own communication step, a multiple of the base step")
    p.add_argument("--resources", action="append", default=[], metavar="DIR",
                   help="extra folder where sources are looked up by file name")
    p.add_argument("--log", choices=["quiet", "warnings", "all"], default="warnings")
    p.add_argument("--preload", action="append", default=[], metavar="LIB",
                   help="shared library to load globally before the FMUs (repeat), as cosim's "
                        "--preload; a pythonfmu FMU needs none (this process is Python, and "
                        "cosim finds libpython itself)")


def run_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="maglev_cosim run", add_help=False)
    p.add_argument("system", nargs="?")
    p.add_argument("--fmu", action="append", default=[])
    p.add_argument("--output", "-o", required=True)
    p.add_argument("--quiet", action="store_true")
    add_run_options(p)
    return p


def options_from_args(ns):
    from .fmu import CosimError
    from .runner import Options, parse_f64
    o = Options(start_time=ns.start_time, stop_time=ns.stop_time, step=ns.step,
                algorithm=ns.algorithm, record=list(ns.record),
                output_interval=ns.output_interval, input=ns.input, input_hold=ns.input_hold,
                error_control=ns.error_control, log=ns.log)
    for s in ns.param:
        o.params.append(split_kv(s, "--param"))
    for s in ns.component_step:
        k, v = split_kv(s, "--component-step")
        h = parse_f64(v)
        if h is None:
            raise CosimError("", "--component-step", f"'{v}' is not a number")
        o.component_steps.append((k, h))
    return o


def preload(libs) -> None:
    """Loads each library with RTLD_GLOBAL, so that FMU binaries find its symbols."""
    import ctypes
    from .fmu import CosimError
    for lib in libs:
        try:
            ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)
        except OSError as e:
            raise CosimError(str(lib), "preload", f"cannot load: {e}") from None
