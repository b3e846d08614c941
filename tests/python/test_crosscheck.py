"""`crosscheck` and the comparison to ε of docs/interface.md."""

import subprocess
import sys

import numpy as np
import pytest

from maglev_cosim.crosscheck import crosscheck, systems_for
from maglev_cosim.results import Result, compare

import oscssp
from conftest import ROOT


def res(cols, rows, path="x.csv"):
    return Result(path, ["time", *cols], np.array(rows, dtype=float))


def test_compare_is_relative_to_each_signals_peak():
    a = res(["big", "small"], [[0, 1e3, 1e-9], [1, -2e3, 2e-9]])
    b = res(["big", "small"], [[0, 1e3 + 1e-10, 1e-9], [1, -2e3, 2e-9 + 1e-22]], "y.csv")
    c = compare(a, b, 1e-12)
    assert c.ok, c.summary()   # 1e-10 / 2e3 = 5e-14; 1e-22 / 2e-9 = 5e-14
    b.data[1, 2] = 2e-9 * (1 + 1e-11)
    c = compare(a, b, 1e-12)
    assert not c.ok and c.worst.name == "small"
    assert c.worst.ratio == pytest.approx(1e-11, rel=1e-3)
    assert "DISAGREE" in c.summary() and "small" in c.summary()


def test_compare_zero_signals_and_nan_and_structure():
    a = res(["z"], [[0, 0.0], [1, 0.0]])
    assert compare(a, res(["z"], [[0, 0.0], [1, 0.0]]), 1e-12).ok
    assert not compare(a, res(["z"], [[0, 0.0], [1, 1e-290]]), 1e-12).ok  # tiny = 1e-300
    assert not compare(a, res(["z"], [[0, 0.0], [1, np.nan]]), 1e-12).ok
    assert compare(res(["z"], [[0, np.nan]]), res(["z"], [[0, np.nan]]), 1e-12).ok
    assert not compare(a, res(["w"], [[0, 0.0], [1, 0.0]]), 1e-12).ok  # different signals
    assert not compare(a, res(["z"], [[0, 0.0]]), 1e-12).ok            # different rows
    assert not compare(a, res(["z"], [[0, 0.0], [1.5, 0.0]]), 1e-12).ok  # different times


@pytest.fixture
def pair(tmp_path):
    return oscssp.ssp_pair(oscssp.coupled_ssd(stop=1.0), tmp_path, "coupled")


def test_systems_for_finds_both_versions(pair):
    got = systems_for(str(pair["fmi2"]))
    assert got == [("fmi2", pair["fmi2"]), ("fmi3", pair["fmi3"])]


def test_crosscheck_agrees_on_the_oscillator_system(pair, cosim_exe, tmp_path):
    rep = crosscheck(str(pair["fmi3"]), ["--step", "0.01", "--param", "driver.k=45"], cosim=cosim_exe,
                     keep=tmp_path)
    assert rep.ok, rep.text()
    assert [w for w, _ in rep.comparisons] == [
        "fmi2 Rust vs fmpy", "fmi2 Rust CSV vs Parquet", "fmi3 Rust vs fmpy",
        "fmi3 Rust CSV vs Parquet", "fmi2 vs fmi3 (fmpy)"]
    for _, c in rep.comparisons:
        assert len(c.diffs) == 7 and c.worst.ratio == 0.0 and c.bit_identical, c.summary()
    # The same bits give the same text: both write the shortest round-trip form alike.
    for v in ("fmi2", "fmi3"):
        rust = (tmp_path / f"coupled_{v}_rust.csv").read_bytes()
        assert len(rust) > 1000 and rust == (tmp_path / f"coupled_{v}_fmpy.csv").read_bytes()


def test_format_f64_is_the_shortest_round_trip_text():
    from maglev_cosim.results import format_f64
    cases = [(0.0, "0.0"), (-0.0, "-0.0"), (1e-3, "0.001"), (1.5e-5, "0.000015"),
             (1e-5, "0.00001"), (9.9e-6, "9.9e-6"), (123.0, "123.0"),
             (1e15, "1000000000000000.0"), (1e16, "1e+16"), (-2.5e-300, "-2.5e-300"),
             (0.1 + 0.2, "0.30000000000000004"), (5e-324, "5e-324"), (float("nan"), "NaN"),
             (float("inf"), "inf"), (float("-inf"), "-inf")]
    for x, text in cases:
        assert format_f64(x) == text, x
        if x == x:
            assert float(text) == x and np.signbit(float(text)) == np.signbit(x)


def test_crosscheck_cli_passes_and_reports_the_worst_signal(pair, cosim_exe):
    r = subprocess.run([sys.executable, "-m", "maglev_cosim", "crosscheck", str(pair["fmi2"]),
                        "--step", "0.01", "--stop-time", "0.5", "--cosim", str(cosim_exe)],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count("agree to 1e-12") == 5 and "worst" in r.stdout, r.stdout


def test_crosscheck_fails_on_disagreement(pair, cosim_exe, tmp_path):
    """A 'Rust master' whose driven.v is off by 1e-9 relative: exit status 1, worst signal named."""
    fake = tmp_path / "fake-cosim"
    fake.write_text(f"""#!{sys.executable}
import subprocess, sys
r = subprocess.run([{str(cosim_exe)!r}] + sys.argv[1:])
out = sys.argv[sys.argv.index("--output") + 1]
if not out.endswith(".csv"):
    sys.exit(r.returncode)
lines = open(out).read().splitlines()
col = lines[0].split(",").index("driven.v")
rows = [lines[0]]
for l in lines[1:]:
    c = l.split(",")
    c[col] = repr(float(c[col]) * (1 + 1e-9))
    rows.append(",".join(c))
open(out, "w").write("\\n".join(rows) + "\\n")
sys.exit(r.returncode)
""")
    fake.chmod(0o755)
    r = subprocess.run([sys.executable, "-m", "maglev_cosim", "crosscheck", str(pair["fmi2"]),
                        "--step", "0.01", "--cosim", str(fake)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "DISAGREE" in r.stdout and "worst driven.v" in r.stdout, r.stdout
    assert "fmi2 vs fmi3 (fmpy): agree" in r.stdout, r.stdout


def test_crosscheck_of_a_missing_example_fails():
    rep = crosscheck("no_such_example", ["--step", "0.01"])
    assert not rep.ok and "no system 'no_such_example'" in rep.text()
