"""Faults during a run, through the fmpy runner: the test FMU of the Rust master's fault tests
(tools/cosim/tests/fixtures/faultfmu.c, compiled here with the system C compiler and
every function of the standard, which fmpy resolves) returns
Discard, Error or Fatal from doStep at t > 0.5. The runner stops with a CosimError naming the
component, the function, the time and the status; the rows computed so far are in the CSV.
With error control a discarded step is retried at smaller steps."""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from maglev_cosim import runner
from maglev_cosim.fmu import CosimError

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tools" / "cosim" / "tests" / "fixtures"
TOKEN = "{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
STATUS = {2: "Discard", 3: "Error", 4: "Fatal"}

XML2 = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Faulty" guid="{TOKEN}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Faulty" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>
"""

XML3 = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Faulty" instantiationToken="{TOKEN}">
  <CoSimulation modelIdentifier="Faulty" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="1"/>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="k" valueReference="3" causality="parameter" variability="fixed" initial="exact" start="1"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="2" dependencies=""/></ModelStructure>
</fmiModelDescription>
"""


def fault_fmu(dir: Path, version: str, status: int, time: float = 0.5,
              max_step: float = 0.0) -> Path:
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        pytest.fail(f"the C compiler '{cc}' is needed to build the fault test FMU", pytrace=False)
    so = dir / f"Faulty-{version}-{status}.so"
    cmd = [cc, "-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o", str(so),
           str(FIXTURES / "faultfmu.c"), "-DMODEL=2", f'-DTOKEN="{TOKEN}"',
           "-DALL_FUNCTIONS", f"-DFAULT_STATUS={status}", f"-DFAULT_TIME={time!r}", f"-DFAULT_MAX_STEP={max_step!r}"]
    if version == "fmi3":
        cmd.append("-DFMI3")
    subprocess.run(cmd, check=True)
    fmu = dir / f"Faulty-{version}-{status}-{max_step}.fmu"
    platform = "x86_64-linux" if version == "fmi3" else "linux64"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", XML3 if version == "fmi3" else XML2)
        z.write(so, f"binaries/{platform}/Faulty.so")
    return fmu


def rows(csv: Path):
    lines = csv.read_text().splitlines()
    return [[float(x) for x in line.split(",")] for line in lines[1:]]


@pytest.mark.parametrize("status", sorted(STATUS))
def test_a_failing_step_stops_the_runner_with_the_rows_so_far(tmp_path, version, status):
    fmu = fault_fmu(tmp_path, version, status)
    out = tmp_path / "out.csv"
    opts = runner.Options(step=0.1, stop_time=1.0)
    with pytest.raises(CosimError) as e:
        runner.run(None, opts, str(out), fmus=[str(fmu)])
    msg = str(e.value)
    for word in ["Faulty", f"{version}DoStep", "t = 0.5 s", STATUS[status]]:
        assert word in msg, f"'{word}' missing from: {msg}"
    if status > 2:  # the runner quotes the FMU's last Error / Fatal message
        assert "injected fault" in msg, msg
    times = [r[0] for r in rows(out)]
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5]), times


def test_error_control_retries_a_discarded_step_at_smaller_steps(tmp_path, version):
    fmu = fault_fmu(tmp_path, version, 2, max_step=0.03)
    out = tmp_path / "out.csv"
    s = runner.run(None, runner.Options(step=0.1, stop_time=1.0, error_control=1e-3), str(out),
                   fmus=[str(fmu)])
    assert s.rejected >= 2, s
    times = [r[0] for r in rows(out)]
    assert times[-1] == pytest.approx(1.0), times
    with pytest.raises(CosimError, match="Discard"):
        runner.run(None, runner.Options(step=0.1, stop_time=1.0), str(tmp_path / "o.csv"),
                   fmus=[str(fmu)])
