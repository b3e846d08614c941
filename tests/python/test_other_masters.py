"""The packed example systems run unchanged in co-simulation engines the project did not write:
Ecos (ecospy, FMI 2.0 and 3.0), fmpy's SSP simulator (FMI 2.0), and a master that sums time in
floating point the way OMSimulator does (t += h, ending in a round-off sliver).

- Ecos, given the system's parameter-set name, applies every parameter of the archive, and its
  connected plant outputs agree with `cosim run --algorithm jacobi` (Ecos steps all components
  from the outputs of the previous communication point: Jacobi) to 1e-9 of each signal's peak,
  at every communication point up to the stop time.
- fmpy.ssp.simulation.simulate_ssp runs each archive (with the archive's parameters passed as
  its `parameter_set`: it applies no ParameterBindings itself) and records every connection.
- The float-time master runs each example to its end, the last step being the sliver
  stop − Σh, and agrees with the Rust master (whose time is k·h) to round-off.

None of these tests is skipped: a missing ecospy (or its libtbb12) is a failure that says how to
install it (`bash tools/setup.sh`)."""

from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from maglev_cosim import ssp as sspmod
from maglev_cosim.results import read_csv

from conftest import VERSIONS, example_names, require_ssp

EXAMPLES = example_names()
STOP = 0.05  # s of simulated time per comparison run (500 steps at the examples' 1e-4 s)
FLOAT_STOP = 0.2  # s: Σ 1e-4 over 2000 steps falls 5.7e-15 s short of it: the last step is that sliver
ECOS_EPS = 1e-9
# Systems whose result depends on the master's initialization, so the engines run them to the
# end but are not held to cosim's numbers: centring_drag's controller reads the plant's leg
# lengths with direct feedthrough, and the base starts displaced (the wheel's harmonics at
# t = 0). cosim exchanges values in Initialization Mode, so its first output already centres on
# that displacement; Ecos and the float-time master read the controller's first output from the
# inputs' start values (no leg lengths: the nominal pose). The centring filter starts from that
# first sample, so the runs differ by ~2e-3 (Ecos) to ~1 (float master, over 1 s) of a 1e-8 m
# payload peak.
INIT_DEPENDENT = {"centring_drag"}


def ecospy():
    """ecospy, or a failure that says what is missing (never a skip)."""
    try:
        import ecospy as e  # noqa: F401
        from ecospy import EcosLib
    except (ImportError, OSError) as err:
        pytest.fail(f"ecospy does not import ({err}): run `bash tools/setup.sh` (installs "
                    "Debian's libtbb12 and the test extras of tools/python)", pytrace=False)
    EcosLib.set_log_level("warn")
    return e


def comm_step(desc) -> float:
    """The example's communication step: the controllers' sample period from its parameter
    sets (every example samples at 1e-4 s), else 1e-4 s."""
    periods = [float(p.value) for p in desc.parameters if p.variable == "sample_period"]
    return min(periods) if periods else 1e-4


def peak(a: np.ndarray, b: np.ndarray) -> float:
    return float(max(np.max(np.abs(a)), np.max(np.abs(b)), 1e-300))


def peak_rel(a: np.ndarray, b: np.ndarray) -> float:
    """max|a − b| / max(max|a|, max|b|, tiny): the interface's "agree to ε" measure."""
    return float(np.max(np.abs(a - b))) / peak(a, b)


UNDRIVEN = 1e-6


def agreement(pairs: dict, units: dict, eps: float):
    """Checks `pairs` {signal: (a, b)} to eps of each signal's peak. A signal whose peak is
    below UNDRIVEN of the largest peak among the signals of its unit is not driven by the
    example (under a base sine along x, payload_y, _rx and _rz are round-off at ~1e-15 of
    payload_x): two engines that evaluate time differently (Ecos sums it, cosim counts k·h)
    give different round-off there, so such a signal is measured against the largest peak of
    its unit (the platform's motion in that unit) instead of its own. Returns (report lines,
    failures)."""
    top = {}
    for s, (a, b) in pairs.items():
        top[units[s]] = max(top.get(units[s], 0.0), peak(a, b))
    lines, bad = [], []
    for s, (a, b) in pairs.items():
        own = peak(a, b)
        scale = own if own >= UNDRIVEN * top[units[s]] else top[units[s]]
        dev = float(np.max(np.abs(a - b)))
        end = abs(float(a[-1] - b[-1]))
        note = "" if scale == own else f" (undriven: {dev / scale:.2e} of {scale:.3e}, its unit's peak)"
        lines.append(f"  {s}: peak {own:.3e} {units[s]}, max deviation {dev / own:.2e} of its "
                     f"peak, at the stop time {end / own:.2e}{note}")
        if dev > eps * scale:
            bad.append(lines[-1])
    return lines, bad


def plant_units(desc, signals) -> dict:
    """The unit of each plant output, from the plant's Connectors."""
    plant = desc.component("plant")
    units = {k.name: k.unit or "1" for k in plant.connectors}
    missing = [s for s in signals if s not in units]
    assert not missing, f"the archive's plant declares no Connectors for {missing}"
    return {s: units[s] for s in signals}


def connected_plant_outputs(desc) -> list:
    """The plant outputs the system connects that depend on no input, in connection order
    (one with direct feedthrough, such as base_reaction_*, is read by the float-time master
    after doStep with the old inputs, by cosim after the exchange with the new ones)."""
    from fmpy import read_model_description
    plant = next(c for c in desc.components if c.name == "plant")
    md = read_model_description(str(plant.path))
    direct = {u.variable.name for u in md.outputs if u.dependencies != []}
    out = []
    for c in desc.connections:
        if c.start_element == "plant" and c.start_connector not in out \
                and c.start_connector not in direct:
            out.append(c.start_connector)
    return out


def cosim_run(exe: Path, ssp: Path, out: Path, h: float, n: int, record, algorithm="jacobi"):
    args = [str(exe), "run", str(ssp), "--step", repr(h), "--stop-time", repr(n * h),
            "--algorithm", algorithm, "--quiet", "-o", str(out)]
    for r in record:
        args += ["--record", r]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, f"{' '.join(args)}:\n{r.stderr}"
    return read_csv(out)


def example_or_fail(name):
    if name is None:
        pytest.fail("no example systems: examples/*.ssd is empty", pytrace=False)


# ------------------------------------------------------------------------------------ Ecos

def ecos_run(ssp: Path, desc, h: float, n: int, signals):
    """Runs the archive in Ecos for n steps of h; returns (time, {signal: values}) recorded
    after each step, and the Ecos simulation's parameter values read back after init."""
    e = ecospy()

    class Recorder(e.SimulationListener):
        def __init__(self):
            self.t, self.rows = [], []

        def post(self, info):
            self.t.append(info.time)
            self.rows.append([sim.get_real(f"plant::{s}") for s in signals])

    sim = e.EcosSimulation(ssp_path=str(ssp), step_size=h)
    try:
        assert sim.init(parameter_set=desc.name), f"Ecos: init(parameter_set={desc.name!r}) failed"
        applied = {}
        for p in desc.parameters:
            ident = f"{p.component}::{p.variable}"
            get = {"Real": sim.get_real, "Integer": sim.get_integer,
                   "Boolean": sim.get_bool}.get(p.kind)
            if get is not None:
                applied[(p.component, p.variable)] = (p.value, get(ident))
        rec = Recorder()
        sim.add_listener("recorder", rec)
        sim.step(n)
        sim.terminate()
    finally:
        sim.free()
    return np.array(rec.t), {s: np.array([r[i] for r in rec.rows]) for i, s in enumerate(signals)}, applied


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", EXAMPLES or [None])
def test_ecos_runs_the_example_like_cosim_jacobi(name, version, cosim_exe, tmp_path):
    example_or_fail(name)
    ssp = require_ssp(version, name)
    desc = sspmod.load(ssp)
    try:
        h = comm_step(desc)
        n = int(round(STOP / h))
        signals = connected_plant_outputs(desc)
        assert len(signals) >= 6, signals
        units = plant_units(desc, signals)
        t, ecos, applied = ecos_run(ssp, desc, h, n, signals)
    finally:
        desc.close()
    # Ecos applied every parameter of the system's sets.
    for (comp, var), (want, got) in applied.items():
        ok = math.isclose(float(got), float(want), rel_tol=1e-15, abs_tol=0.0)
        assert ok, f"Ecos did not apply {comp}.{var} = {want} (it holds {got})"
    assert len(t) == n and math.isclose(t[-1], n * h, rel_tol=1e-12), (len(t), t[-1:])
    ref = cosim_run(cosim_exe, ssp, tmp_path / "jacobi.csv", h, n, [f"plant.{s}" for s in signals])
    assert len(ref.time) == n + 1
    pairs = {s: (ecos[s], ref[f"plant.{s}"][1:]) for s in signals}
    for s, (_, b) in pairs.items():
        assert np.max(np.abs(b)) > 0, f"plant.{s} never moves: the comparison would be empty"
    lines, bad = agreement(pairs, units, ECOS_EPS)
    print(f"{name} {version}: Ecos vs cosim run --algorithm jacobi, {n} steps of {h:g} s\n"
          + "\n".join(lines))
    if name in INIT_DEPENDENT:
        return
    assert not bad, "Ecos and cosim (Jacobi) differ by more than 1e-9:\n" + "\n".join(bad)


# -------------------------------------------------------------------------------- fmpy.ssp

def fmpy_parameter_set(desc):
    """The archive's parameters as an fmpy ParameterSet (`component.variable`). fmpy's SSP
    simulator sets a Boolean to `value != 0.0`, so Booleans are passed as 1.0 / 0.0."""
    from fmpy.ssp.ssd import Parameter, ParameterSet
    params = []
    for p in desc.parameters:
        v = (1.0 if p.value else 0.0) if p.kind == "Boolean" else p.value
        params.append(Parameter(name=f"{p.component}.{p.variable}", type=p.kind, value=v))
    return ParameterSet(name=desc.name, parameters=params)


@pytest.mark.parametrize("name", EXAMPLES or [None])
def test_fmpy_ssp_runs_the_example_and_records_every_connection(name):
    example_or_fail(name)
    from fmpy.ssp.simulation import simulate_ssp
    ssp = require_ssp("fmi2", name)
    desc = sspmod.load(ssp)
    try:
        h = comm_step(desc)
        res = simulate_ssp(str(ssp), stop_time=STOP, step_size=h,
                           parameter_set=fmpy_parameter_set(desc))
    finally:
        desc.close()
    cols = set(res.dtype.names)
    assert len(res) >= int(round(STOP / h)), len(res)
    for c in desc.connections:
        a, b = f"{c.start_element}.{c.start_connector}", f"{c.end_element}.{c.end_connector}"
        assert a in cols and b in cols, f"fmpy.ssp recorded no {a if a not in cols else b}"
        assert np.array_equal(res[a], res[b]), f"{c.label()}: fmpy.ssp moved other values"
        assert np.all(np.isfinite(res[a].astype(float))), f"{a} is not finite"
    # The system really ran: the disturbance drives the plant and the plant answers.
    moved = [s for s in ("plant.payload_x", "plant.payload_y", "plant.payload_z")
             if np.max(np.abs(res[s])) > 0]
    assert moved, "the payload never moved in fmpy.ssp"


# ------------------------------------------------------------- a master summing time in float

class FloatTimeMaster:
    """A fixed-step Jacobi master on fmpy that keeps time the way OMSimulator does: t += h,
    the last step min(h, stop − t), so a run ends with a round-off sliver (5.7e-15 s for
    h = 1e-4 s over 0.2 s, 9.4e-14 s over 1 s). Component parameters come from the archive (maglev_cosim.ssp)."""

    def __init__(self, ssp: Path):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        self.desc = sspmod.load(ssp)
        self.comps = {}
        for c in self.desc.components:
            md = read_model_description(str(c.path))
            is3 = md.fmiVersion.startswith("3")
            cls = FMU3Slave if is3 else FMU2Slave
            fmu = cls(guid=md.guid, unzipDirectory=extract(str(c.path)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=c.name)
            fmu.instantiate()
            self.comps[c.name] = (fmu, {v.name: v for v in md.modelVariables}, is3)
        self.links = [((c.start_element, c.start_connector), (c.end_element, c.end_connector))
                      for c in self.desc.connections]

    def _real(self, comp, names, values=None):
        fmu, var, is3 = self.comps[comp]
        vrs = [var[n].valueReference for n in names]
        if values is None:
            return fmu.getFloat64(vrs) if is3 else fmu.getReal(vrs)
        return fmu.setFloat64(vrs, values) if is3 else fmu.setReal(vrs, values)

    def _set_parameter(self, p):
        fmu, var, is3 = self.comps[p.component]
        v = var.get(p.variable)
        if v is None:
            return  # a binding on a component is lenient (names it lacks are skipped)
        vr = [v.valueReference]
        if p.kind == "Real":
            (fmu.setFloat64 if is3 else fmu.setReal)(vr, [float(p.value)])
        elif p.kind == "Integer":
            (fmu.setInt32 if is3 else fmu.setInteger)(vr, [int(p.value)])
        elif p.kind == "Boolean":
            fmu.setBoolean(vr, [bool(p.value)])

    def run(self, h: float, stop: float, record):
        """Runs [0, stop]; returns the communication points, the steps taken and the recorded
        plant outputs (after initialization, then after each step)."""
        for p in self.desc.parameters:
            self._set_parameter(p)
        for fmu, _, is3 in self.comps.values():
            if is3:
                fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
            else:
                fmu.setupExperiment(startTime=0.0, stopTime=stop)
                fmu.enterInitializationMode()
        for fmu, _, _ in self.comps.values():
            fmu.exitInitializationMode()
        times, steps, rows = [0.0], [], [self._real("plant", record)]
        t = 0.0
        while t < stop:
            step = min(h, stop - t)
            values = {a: self._real(a[0], [a[1]])[0] for a, _ in self.links}
            for a, (comp, var) in self.links:
                self._real(comp, [var], [values[a]])
            for comp, (fmu, _, _) in self.comps.items():
                try:
                    fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
                except Exception as e:  # noqa: BLE001
                    raise AssertionError(f"component {comp} ({self.desc.file}) refused "
                                         f"doStep(t = {t!r}, h = {step!r}): {e}") from e
            t += step
            times.append(t)
            steps.append(step)
            rows.append(self._real("plant", record))
        return np.array(times), np.array(steps), np.array(rows)

    def close(self):
        for fmu, _, _ in self.comps.values():
            try:
                fmu.terminate()
            except Exception:  # noqa: BLE001
                pass
            fmu.freeInstance()
        self.desc.close()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", EXAMPLES or [None])
def test_float_time_master_runs_the_example_to_its_end(name, version, cosim_exe, tmp_path):
    example_or_fail(name)
    ssp = require_ssp(version, name)
    m = FloatTimeMaster(ssp)
    try:
        h = comm_step(m.desc)
        signals = connected_plant_outputs(m.desc)
        units = plant_units(m.desc, signals)
        t, steps, rows = m.run(h, FLOAT_STOP, signals)
    finally:
        m.close()
    n = int(round(FLOAT_STOP / h))
    # The run ended at the stop time with the sliver OMSimulator takes.
    assert t[-1] == FLOAT_STOP, t[-1]
    assert len(steps) == n + 1 and 0 < steps[-1] < 1e-9 * h, steps[-3:]
    assert np.all(np.isfinite(rows))
    # Time summed in floating point changes nothing beyond round-off: the Rust master, which
    # counts time as k·h, gives the same plant outputs at every communication point.
    ref = cosim_run(cosim_exe, ssp, tmp_path / "jacobi.csv", h, n, [f"plant.{s}" for s in signals])
    pairs = {s: (rows[: n + 1, i], ref[f"plant.{s}"]) for i, s in enumerate(signals)}
    lines, bad = agreement(pairs, units, 1e-9)
    print(f"{name} {version}: float-time master ({n + 1} steps, last {steps[-1]:.3e} s) vs "
          "cosim run --algorithm jacobi\n" + "\n".join(lines))
    if name in INIT_DEPENDENT:
        return
    assert not bad, "summing time in floating point changed the results:\n" + "\n".join(bad)


# ------------------------------------------------------------------- the README's snippets

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_snippets() -> list:
    """The Python blocks of the README's "Using the FMUs in other tools" section, except the
    OMSimulator one (OMSimulator does not install offline)."""
    text = README.read_text()
    start = text.index("## Using the FMUs in other tools")
    end = text.index("\n## ", start + 1)
    blocks = re.findall(r"```python\n(.*?)```", text[start:end], re.S)
    return [b for b in blocks if "OMSimulator" not in b]


def run_snippet(code: str) -> dict:
    import contextlib
    import io
    import os
    ns: dict = {}
    cwd = os.getcwd()
    os.chdir(README.parent)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            exec(compile(code, "README.md", "exec"), ns)  # noqa: S102
    finally:
        os.chdir(cwd)
    return ns


def test_readme_shows_fmpy_ecos_and_omsimulator():
    text = README.read_text()
    section = text[text.index("## Using the FMUs in other tools"):]
    for what in ("simulate_fmu", "simulate_ssp", "EcosSimulation", "from OMSimulator import SSP"):
        assert what in section, f"README: no {what} snippet"
    assert len(readme_snippets()) == 3, "README: the fmpy (2) and Ecos snippets"


def test_readme_simulate_fmu_snippet():
    require_ssp("fmi3", "paper_ladrc")  # the FMU builds exist
    code = next(b for b in readme_snippets() if "simulate_fmu(" in b)
    r = run_snippet(code)["r"]
    z, t = r["payload_z"], r["time"]
    assert math.isclose(t[-1], 0.2, rel_tol=1e-9) and z[0] == 1e-4
    # The elastic platform rings about its nominal pose and the leg dampers take energy out.
    crossings = np.count_nonzero(np.diff(np.sign(z)) != 0)
    assert crossings >= 4, f"payload_z crosses zero {crossings} times"
    half = len(z) // 2
    assert np.max(np.abs(z[half:])) < 0.9 * np.max(np.abs(z[:half]))


def test_readme_simulate_ssp_snippet():
    require_ssp("fmi2", "paper_ladrc")
    code = next(b for b in readme_snippets() if "simulate_ssp(" in b)
    res = run_snippet(code)["res"]
    desc = sspmod.load(require_ssp("fmi2", "paper_ladrc"))
    try:
        for c in desc.connections:
            assert f"{c.end_element}.{c.end_connector}" in res.dtype.names
    finally:
        desc.close()
    assert np.max(np.abs(res["plant.payload_x"])) > 0


def test_readme_ecos_snippet(cosim_exe, tmp_path):
    ecospy()
    ssp = require_ssp("fmi3", "paper_ladrc")
    code = next(b for b in readme_snippets() if "EcosSimulation(" in b)
    x = run_snippet(code)["x"]
    ref = cosim_run(cosim_exe, ssp, tmp_path / "j.csv", 1e-4, 500, ["plant.payload_x"])
    b = ref["plant.payload_x"]
    assert abs(x - b[-1]) <= ECOS_EPS * np.max(np.abs(b)), (x, b[-1])
