"""The fmpy runner on Oscillator-only SSP systems written here: results against an independent
reference, the Gauss–Seidel order, options, errors, and the same CSV as the Rust master."""

import subprocess
import sys

import numpy as np
import pytest

from maglev_cosim import runner
from maglev_cosim.fmu import CosimError
from maglev_cosim.results import read_csv

import oscssp
from conftest import ROOT

K = 39.47841760435743


def expm(a):
    """Matrix exponential by scaling and squaring with a Taylor series (numpy only)."""
    n = max(0, int(np.ceil(np.log2(max(np.linalg.norm(a, 1), 1e-300)))) + 4)
    x = a / 2.0 ** n
    e, term = np.eye(len(a)), np.eye(len(a))
    for j in range(1, 25):
        term = term @ x / j
        e = e + term
    for _ in range(n):
        e = e @ e
    return e


def zoh(m, k, c, h):
    """Exact discretization of m x'' + c x' + k x = F with F held over the step."""
    a = np.zeros((3, 3))
    a[0, 1] = 1.0
    a[1, 0], a[1, 1], a[1, 2] = -k / m, -c / m, 1.0 / m
    e = expm(a * h)
    return e[:2, :2], e[:2, 2]


def run(ssp, out, **kw):
    opts = runner.Options(**kw)
    runner.run(str(ssp), opts, str(out))
    return read_csv(out)


def test_coupled_oscillators_match_the_reference(version, tmp_path):
    ssp = oscssp.write_ssp(oscssp.coupled_ssd(stop=2.0), version, tmp_path / "coupled.ssp")
    h = 0.01
    r = run(ssp, tmp_path / "out.csv", step=h)
    assert r.columns == ["time", "driver.x", "driver.v", "driver.a",
                         "driven.x", "driven.v", "driven.a"]
    n = 200
    assert r.data.shape[0] == n + 1
    assert np.array_equal(r.time, 0.0 + np.arange(n + 1) * h), "t_n = t0 + n h"
    # the driver's free response (its own closed form, sampled)
    phi1, _ = zoh(1.0, K, 0.4, h)
    z1 = np.array([1.0, 0.0])
    # the driven: F_n = driver.x(t_n), held over [t_n, t_n+1)
    phi2, gam2 = zoh(1.0, K, 1.5, h)
    z2 = np.array([0.0, 0.0])
    ref = []
    for _ in range(n + 1):
        ref.append([z1[0], z1[1], z2[0], z2[1], (z1[0] - 1.5 * z2[1] - K * z2[0])])
        z2 = phi2 @ z2 + gam2 * z1[0]
        z1 = phi1 @ z1
    ref = np.array(ref)
    for j, col in enumerate(["driver.x", "driver.v", "driven.x", "driven.v", "driven.a"]):
        err = np.max(np.abs(r[col] - ref[:, j])) / np.max(np.abs(ref[:, j]))
        assert err < 1e-10, f"{col}: relative error {err:.3e}"
    assert np.ptp(r["driven.x"]) > 1e-3, "the driven oscillator moves"


def test_gauss_seidel_order_follows_the_data_not_the_ssd(version, tmp_path):
    """o1.a -> o2.F -> o2.a -> o3.F at the same point: o3.F(t_n) = o2.a(t_n) computed with
    o2.F(t_n) = o1.a(t_n), whatever the element order; Jacobi lags one step instead."""
    rec = ["o1.a", "o2.F", "o2.a", "o3.F", "o3.x"]
    h = 0.005
    res = {}
    for label, order in [("natural", ("o1", "o2", "o3")), ("reversed", ("o3", "o2", "o1"))]:
        ssp = oscssp.write_ssp(oscssp.chain_ssd(order), version, tmp_path / f"{label}.ssp")
        res[label] = run(ssp, tmp_path / f"{label}.csv", step=h, record=rec)
        jac = run(ssp, tmp_path / f"{label}-j.csv", step=h, record=rec, algorithm="jacobi")
        res[label + "-jacobi"] = jac
    gs = res["natural"]
    assert np.array_equal(gs.data, res["reversed"].data)
    assert np.array_equal(gs["o2.F"], gs["o1.a"])
    assert np.array_equal(gs["o3.F"], gs["o2.a"])
    for label in ("natural-jacobi", "reversed-jacobi"):
        j = res[label]
        # Jacobi: every input takes its source as read before any input was set at t_n, so
        # o3.F(t_n) is o2.a with o2.F still at its value from t_(n-1)
        assert not np.array_equal(j["o3.F"], j["o2.a"])
        assert np.array_equal(j["o2.F"], j["o1.a"])  # o1.a has no feedthrough
    assert np.array_equal(res["natural-jacobi"].data, res["reversed-jacobi"].data)
    assert not np.array_equal(gs["o3.x"], res["natural-jacobi"]["o3.x"])


def test_options_param_record_interval_start(version, tmp_path):
    ssp = oscssp.write_ssp(oscssp.coupled_ssd(stop=1.0), version, tmp_path / "c.ssp")
    r = run(ssp, tmp_path / "o.csv", step=0.001, start_time=0.25, stop_time=0.75,
            output_interval=0.01, record=["driven.x", "driver.k", "driven.F"],
            params=[("driver.k", "50"), ("driven.c", "2.5")])
    assert r.columns == ["time", "driven.x", "driver.k", "driven.F"]
    assert r.data.shape[0] == 51
    assert r.time[0] == 0.25 and r.time[-1] == 0.25 + 500 * 0.001
    assert np.all(r["driver.k"] == 50.0)
    # the driver started at x0 = 1 at t = 0.25, with k = 50
    assert r["driven.F"][0] == 1.0


def test_csv_input_drives_an_unconnected_input(version, tmp_path):
    text = oscssp.ssd("single", [oscssp.component("osc")], [], stop=0.1)
    ssp = oscssp.write_ssp(text, version, tmp_path / "single.ssp")
    inp = tmp_path / "in.csv"
    inp.write_text("time,osc.F\n0,0\n0.05,10\n0.05,-5\n0.1,-5\n")
    r = run(ssp, tmp_path / "o.csv", step=0.01, input=str(inp), record=["osc.F"])
    assert list(r["osc.F"]) == pytest.approx([0, 2, 4, 6, 8, -5, -5, -5, -5, -5, -5], rel=1e-12)
    r = run(ssp, tmp_path / "h.csv", step=0.01, input=str(inp), record=["osc.F"], input_hold=True)
    assert list(r["osc.F"]) == [0, 0, 0, 0, 0, -5, -5, -5, -5, -5, -5]


@pytest.mark.parametrize("case", ["unit", "loop", "component", "connector", "stop", "source",
                                  "param-unit", "param-name"])
def test_broken_systems_give_named_errors(case, tmp_path):
    comps = [oscssp.component("a"), oscssp.component("b")]
    conns = [("a", "x", "b", "F")]
    kw = dict(step=0.01)
    expect = {"unit": "unit mismatch: 'm' -> 'N'",
              "loop": "algebraic loop",
              "component": "unknown component 'c'",
              "connector": "has no variable 'q'",
              "stop": "not a positive whole number of steps",
              "source": "not found",
              "param-unit": "unit mismatch",
              "param-name": "has no variable 'nope'"}[case]
    text = None
    if case == "loop":
        conns = [("a", "a", "a", "F", True)]  # m/s2 -> N as it is (suppressUnitConversion)
        comps = [oscssp.component("a", [("a", "output", None), ("F", "input", None)])]
    elif case == "component":
        conns = [("a", "x", "c", "F")]
    elif case == "connector":
        conns = [("a", "q", "b", "F")]
    elif case == "stop":
        conns = []
        kw["stop_time"] = 0.015
    elif case == "source":
        text = oscssp.ssd("s", comps, [], 1.0).replace("resources/Oscillator.fmu", "resources/Nope.fmu", 1)
    elif case == "param-unit":
        comps = [oscssp.component("a"), oscssp.component("b", params={"k": 3.0})]
        conns = []
    elif case == "param-name":
        conns = []
        kw["params"] = [("a.nope", "1")]
    if text is None:
        text = oscssp.ssd("s", comps, conns, 1.0)
    if case == "param-unit":
        text = text.replace('<ssv:Real value="3.0"/>', '<ssv:Real value="3.0" unit="N"/>')
    ssp = oscssp.write_ssp(text, "fmi2", tmp_path / "s.ssp")
    with pytest.raises(CosimError) as e:
        run(ssp, tmp_path / "o.csv", **kw)
    assert expect in str(e.value), str(e.value)
    if case == "loop":
        assert "a.a -> a.F -> a.a" in str(e.value)
    if case in ("unit", "component", "connector"):
        assert "Connection a." in str(e.value), "the error names the connection"


def test_cli_run_reports_errors_with_status_1(tmp_path):
    text = oscssp.ssd("s", [oscssp.component("a"), oscssp.component("b")], [("a", "x", "b", "F")])
    ssp = oscssp.write_ssp(text, "fmi3", tmp_path / "s.ssp")
    r = subprocess.run([sys.executable, "-m", "maglev_cosim", "run", str(ssp), "--step", "0.01",
                        "--output", str(tmp_path / "o.csv")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 1
    assert "unit mismatch" in r.stderr and "Traceback" not in r.stderr, r.stderr


RUST_CASES = {
    "default": [],
    "options": ["--stop-time", "1.5", "--output-interval", "0.05", "--param", "driver.k=60",
                "--param", "driven.c=0.1", "--record", "driven.x", "--record", "driver.a",
                "--record", "driven.F"],
    "start": ["--start-time", "0.3", "--stop-time", "0.8"],
    "jacobi": ["--algorithm", "jacobi"],
    "component-step": ["--component-step", "driven=0.03", "--stop-time", "1.0"],
    "error-control": ["--error-control", "1e-6", "--stop-time", "0.5", "--output-interval", "0.05"],
    "error-control-tight": ["--error-control", "1e-13", "--stop-time", "0.1"],
}


@pytest.mark.parametrize("case", list(RUST_CASES))
def test_same_csv_as_the_rust_master(case, version, tmp_path, cosim_exe):
    """Byte-identical CSV from the Rust master and the fmpy runner (a stronger check than the
    1e-12 agreement of the crosscheck)."""
    ssp = oscssp.write_ssp(oscssp.coupled_ssd(stop=2.0), version, tmp_path / "coupled.ssp")
    args = ["--step", "0.01", *RUST_CASES[case]]
    a, b = tmp_path / "rust.csv", tmp_path / "fmpy.csv"
    r = subprocess.run([str(cosim_exe), "run", str(ssp), *args, "--output", str(a), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "maglev_cosim", "run", str(ssp), *args,
                        "--output", str(b), "--quiet"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ta, tb = a.read_text(), b.read_text()
    assert len(ta.splitlines()) > 10
    if ta != tb:
        la, lb = ta.splitlines(), tb.splitlines()
        first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
        pytest.fail(f"CSVs differ from line {first + 1}:\nrust: {la[first:first + 1]}\n"
                    f"fmpy: {lb[first:first + 1]}")
