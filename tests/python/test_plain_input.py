"""One input file, two masters: a CSV in the plain format that fmpy and fmusim read
(``time,F``: the FMU's own variable names) drives ``cosim run --fmu`` and fmpy's
``simulate_fmu(input=...)`` to the same result (issue 23, item 2, for the Real inputs the
master supports today). The ``component.variable`` form gives cosim the same answer."""

import subprocess

import numpy as np


def _input_file(path):
    # A ramp, a jump (two rows at t = 0.4) and a hold: linear interpolation between rows.
    rows = [(0.0, 0.0), (0.2, 2.0), (0.4, 2.0), (0.4, -1.0), (1.0, 0.5)]
    path.write_text("time,F\n" + "".join(f"{t!r},{f!r}\n" for t, f in rows))
    return np.array(rows, dtype=[("time", np.float64), ("F", np.float64)])


def _cosim(cosim_exe, fmu, csv, out):
    r = subprocess.run(
        [str(cosim_exe), "run", "--fmu", str(fmu), "--input", str(csv), "-o", str(out),
         "--stop-time", "1", "--step", "1e-3", "--quiet"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    return np.genfromtxt(out, delimiter=",", names=True)


def test_plain_input_file_gives_cosim_and_fmpy_one_answer(osc_fmu, cosim_exe, tmp_path):
    from fmpy import simulate_fmu

    signal = _input_file(tmp_path / "in.csv")
    ours = _cosim(cosim_exe, osc_fmu, tmp_path / "in.csv", tmp_path / "cosim.csv")
    theirs = simulate_fmu(
        str(osc_fmu), start_time=0.0, stop_time=1.0, step_size=1e-3, output_interval=1e-3,
        input=signal, output=["x", "v"],
    )
    assert len(ours) == len(theirs) == 1001
    np.testing.assert_array_equal(ours["time"], theirs["time"])
    peak = np.max(np.abs(theirs["x"]))
    # genfromtxt turns the header "Oscillator.x" into the field "Oscillatorx".
    x, v = ours["Oscillatorx"], ours["Oscillatorv"]
    assert np.max(np.abs(x - theirs["x"])) <= 1e-12 * peak
    assert np.max(np.abs(v - theirs["v"])) <= 1e-12 * np.max(np.abs(theirs["v"]))
    # The input did act: the response differs from the free one.
    free = simulate_fmu(str(osc_fmu), stop_time=1.0, step_size=1e-3, output_interval=1e-3)
    assert np.max(np.abs(free["x"] - theirs["x"])) > 1e-3 * peak


def test_component_variable_columns_give_the_same_run(osc_fmu, cosim_exe, tmp_path):
    _input_file(tmp_path / "plain.csv")
    text = (tmp_path / "plain.csv").read_text().replace("time,F", "time,Oscillator.F", 1)
    (tmp_path / "qualified.csv").write_text(text)
    a = (tmp_path / "a.csv")
    b = (tmp_path / "b.csv")
    _cosim(cosim_exe, osc_fmu, tmp_path / "plain.csv", a)
    _cosim(cosim_exe, osc_fmu, tmp_path / "qualified.csv", b)
    assert a.read_bytes() == b.read_bytes()


def test_an_unknown_plain_column_names_the_file_column_and_fmu(osc_fmu, cosim_exe, tmp_path):
    (tmp_path / "bad.csv").write_text("time,G\n0,1\n")
    r = subprocess.run(
        [str(cosim_exe), "run", "--fmu", str(osc_fmu), "--input", str(tmp_path / "bad.csv"),
         "-o", str(tmp_path / "o.csv"), "--stop-time", "0.01", "--step", "1e-3", "--quiet"],
        capture_output=True, text=True,
    )
    assert r.returncode != 0
    assert "bad.csv" in r.stderr and "column G" in r.stderr and "Oscillator.fmu" in r.stderr, r.stderr
