"""The example systems (examples/*.ssd packed into target/ssp/fmi{2,3}/X.ssp): the Rust master
and the fmpy runner agree to 1e-12 on each, FMI 2.0 and 3.0; the paper's case plots."""

import re

import numpy as np
import pytest
from fmpy import read_model_description

from maglev_cosim import runner, ssp as sspmod
from maglev_cosim.crosscheck import crosscheck
from maglev_cosim.plot import plot_csv
from maglev_cosim.results import read_csv

from conftest import VERSIONS, example_names, require_ssp
from test_plot import check_figure

EXAMPLES = example_names()
STOP = 0.05  # s of simulated time per crosscheck run (short: the suite stays fast)


def no_examples():
    pytest.skip("no example systems yet: neither examples/*.ssd nor target/ssp/fmi*/*.ssp exist")


def example_step(path) -> float:
    """The communication step for an example: the controllers' sample period (from the SSP's
    parameter sets, else the FMU's default), else the smallest default-experiment step."""
    d = sspmod.load(path)
    try:
        periods, steps = [], []
        for c in d.components:
            md = read_model_description(str(c.path))
            names = {v.name: v for v in md.modelVariables}
            if "sample_period" in names:
                vals = [p.value for p in d.parameters
                        if p.component == c.name and p.variable == "sample_period"]
                periods.append(float(vals[-1]) if vals else float(names["sample_period"].start))
            if md.defaultExperiment is not None and md.defaultExperiment.stepSize is not None:
                steps.append(float(md.defaultExperiment.stepSize))
        return min(periods) if periods else (min(steps) if steps else 1e-4)
    finally:
        d.close()


def paper_case():
    for pat in (r"paper", r"ladrc.*sine|sine.*ladrc", r"ladrc"):
        hits = [n for n in EXAMPLES if re.search(pat, n, re.I) and not re.search(r"wheel|rw|runup|run_up", n, re.I)]
        if hits:
            return hits[0]
    return None


@pytest.mark.parametrize("name", EXAMPLES or [None])
def test_example_is_packed_for_both_versions(name):
    if name is None:
        no_examples()
    for v in VERSIONS:
        require_ssp(v, name)


@pytest.mark.parametrize("name", EXAMPLES or [None])
def test_crosscheck_example(name, cosim_exe):
    if name is None:
        no_examples()
    paths = {v: require_ssp(v, name) for v in VERSIONS}
    h = example_step(paths["fmi2"])
    n = max(1, int(round(STOP / h)))
    rep = crosscheck(name, ["--step", repr(h), "--stop-time", repr(n * h)], cosim=cosim_exe)
    assert rep.ok, rep.text()
    # FMI 2.0 and 3.0 each against fmpy, 2.0 against 3.0 (and any further output checks)
    assert len(rep.comparisons) >= 3, rep.text()
    for what, c in rep.comparisons:
        assert c.diffs and len(c.diffs) > 10, f"{what}: too few signals: {rep.text()}"
        # not a trivially agreeing all-zero run: some signal moves
        assert max(d.scale for d in c.diffs if d.name != "time") > 1e-200, rep.text()
    print(rep.text())


def test_paper_case_plots(tmp_path):
    if not EXAMPLES:
        no_examples()
    name = paper_case()
    assert name, f"no example looks like the paper's case (maglev + LADRC + base sine): {EXAMPLES}"
    path = require_ssp("fmi2", name)
    h = example_step(path)
    n = int(round(0.2 / h))
    csv = tmp_path / f"{name}.csv"
    runner.run(str(path), runner.Options(step=h, stop_time=n * h), str(csv))
    res = read_csv(csv)
    assert res.data.shape[0] == n + 1
    written = dict((p.name, (p, f)) for p, f in plot_csv(csv, tmp_path / "png", system=path))
    for fig_name in ("payload_pose", "leg_forces", "base_motion"):
        key = f"{name}_{fig_name}.png"
        assert key in written, f"{key} not written ({sorted(written)})"
        p, fig = written[key]
        check_figure(fig, p)
    pose = written[f"{name}_payload_pose.png"][1]
    assert [ax.get_ylabel() for ax in pose.axes] == ["translation (m)", "rotation (rad)"]
    assert [t.get_text() for t in pose.axes[0].get_legend().get_texts()] == \
        ["payload_x", "payload_y", "payload_z"]
    forces = written[f"{name}_leg_forces.png"][1]
    assert forces.axes[0].get_ylabel() == "leg force (N)"
    assert len(forces.axes[0].get_lines()) == 6
    # the payload moves under the base sine (a run that does nothing would plot flat lines)
    cols = [c for c in res.signals if c.endswith(".payload_z") or c.endswith(".payload_x")]
    assert cols and max(np.ptp(res[c]) for c in cols) > 0


@pytest.mark.parametrize("controller", ["LadrcController", "PdController"])
def test_quick_mode_plant_and_controller_same_csv_as_rust(controller, version, cosim_exe, tmp_path):
    """`run --fmu plant --fmu controller` (connected by matching names) in both masters gives the
    same CSV, byte for byte: the Stewart FMUs through the runner without any SSD."""
    import subprocess
    import sys

    from conftest import ROOT, require_fmu
    from maglev_cosim import paths
    d = paths.fmu_dir(version, ROOT)
    fmus = [require_fmu(d / "StewartPlatform.fmu"), require_fmu(d / f"{controller}.fmu")]
    args = [a for f in fmus for a in ("--fmu", str(f))] + [
        "--step", "1e-4", "--stop-time", "0.03", "--param", "StewartPlatform.init_z=1e-4",
        "--param", f"{controller}.ref_x=1e-4", "--output-interval", "5e-4"]
    a, b = tmp_path / "rust.csv", tmp_path / "fmpy.csv"
    r = subprocess.run([str(cosim_exe), "run", *args, "--output", str(a), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "maglev_cosim", "run", *args, "--output", str(b)],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert a.read_text() == b.read_text()
    res = read_csv(b)
    assert res.data.shape[0] == 61
    assert np.ptp(res["StewartPlatform.payload_z"]) > 1e-5, "the controller acts on the offset"


def test_crosscheck_paper_case_with_options(cosim_exe):
    """The paper's case with overrides, an output interval, recorded inputs and Jacobi."""
    name = paper_case()
    assert name, f"no paper case among {EXAMPLES}"
    rep = crosscheck(name, ["--step", "1e-4", "--stop-time", "0.05", "--output-interval", "1e-3",
                            "--algorithm", "jacobi", "--param", "controller.omega_c=80",
                            "--record", "plant.payload_x", "--record", "plant.leg_force_1",
                            "--record", "plant.base_x", "--record", "controller.leg_force_1"],
                     cosim=cosim_exe)
    assert rep.ok, rep.text()
    for _, c in rep.comparisons:
        assert [d.name for d in c.diffs] == ["time", "plant.payload_x", "plant.leg_force_1",
                                             "plant.base_x", "controller.leg_force_1"]
