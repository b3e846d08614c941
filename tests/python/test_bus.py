"""The system-level closed loop `bus_closed_loop` (reaction wheel -> free SpacecraftBus <->
StewartPlatform + LadrcController): the Rust master and the fmpy runner give the same bits, for
FMI 2.0 and 3.0, and the loop is closed (the legs' reaction moves the bus)."""

import numpy as np
import pytest

from maglev_cosim.crosscheck import crosscheck, run_python
from maglev_cosim import paths

from conftest import ROOT


def _ssp(version):
    p = paths.ssp_dir(version, ROOT) / "bus_closed_loop.ssp"
    if not p.is_file():
        pytest.skip(f"{p} not packed (tools/setup.sh)")
    return p


def test_bus_closed_loop_rust_and_fmpy_bit_identical(cosim_exe):
    _ssp("fmi3")
    rep = crosscheck("bus_closed_loop", ["--step", "1e-4", "--stop-time", "0.05"], cosim=cosim_exe)
    assert rep.ok, rep.text()
    names = [w for w, _ in rep.comparisons]
    assert {"fmi2 Rust vs fmpy", "fmi3 Rust vs fmpy", "fmi2 vs fmi3 (fmpy)"} <= set(names), names
    for what, c in rep.comparisons:
        if "fmpy" in what:
            assert c.worst.ratio == 0.0, f"{what}: {c.summary()}"


def test_legs_push_the_bus_back(tmp_path):
    """With the wheel off and the payload thrown at 1 mm/s, the bus picks up the payload's
    momentum through the legs: m_bus * v_bus = -m_payload * dv_payload."""
    out = tmp_path / "r.csv"
    run_python(_ssp("fmi2"), ["--step", "1e-4", "--stop-time", "0.5",
                              "--param", "disturbance.rwa_enabled=false",
                              "--param", "plant.init_vx=1e-3"], out)
    data = np.genfromtxt(out, delimiter=",", names=True)
    v_bus = data["busbus_vx"]
    v_pay = data["plantpayload_vx"]
    assert abs(v_pay[-1]) < 1e-6, v_pay[-1]   # the controller stopped the payload
    p_total = 500.0 * v_bus + 8.14 * v_pay
    assert np.max(np.abs(p_total - p_total[0])) < 1e-4 * abs(p_total[0]), np.max(np.abs(p_total - p_total[0]))
    assert v_bus[-1] == pytest.approx(8.14e-3 / 500.0, rel=1e-3)
