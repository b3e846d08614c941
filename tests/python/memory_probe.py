"""Memory probes, run in a fresh Python process each so that one FMU's growth is measured
alone (the suite's test_memory.py runs them; run by hand for longer measurements):

    python tests/python/memory_probe.py cycles FMU [N]          # N simulate_fmu load/unload cycles
    python tests/python/memory_probe.py steps FMU [N] [EVERY]   # N steps, FMU state get/set/free every EVERY

Each prints one JSON line: the resident set size (kB) after warm-up and at the end, and the
growth per cycle or per million steps.
"""

from __future__ import annotations

import gc
import json
import os
import sys


def rss_kb() -> int:
    """Resident set size of this process in kB (Linux /proc)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def cycles(fmu: str, n: int) -> dict:
    """n fmpy simulate_fmu calls: each extracts, loads, instantiates, steps, frees and unloads."""
    from fmpy import simulate_fmu

    warm = max(10, n // 5)
    r0 = None
    for i in range(n):
        simulate_fmu(fmu, stop_time=0.01, output_interval=1e-3)
        gc.collect()
        if i == warm - 1:
            r0 = rss_kb()
    r1 = rss_kb()
    return {"fmu": fmu, "cycles": n, "warmup": warm, "rss_warm_kb": r0, "rss_end_kb": r1,
            "kb_per_cycle": (r1 - r0) / (n - warm)}


def _slave(fmu: str):
    from fmpy import extract, read_model_description

    md = read_model_description(fmu)
    d = extract(fmu)
    kw = dict(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="probe")
    if md.fmiVersion.startswith("3"):
        from fmpy.fmi3 import FMU3Slave
        s = FMU3Slave(**kw)
    else:
        from fmpy.fmi2 import FMU2Slave
        s = FMU2Slave(**kw)
    s.instantiate()
    return md, s


def steps(fmu: str, n: int, every: int) -> dict:
    """n doSteps at the FMU's default step; every `every` steps an FMU state is taken,
    restored and freed. RSS is sampled after the first tenth and at the end."""
    md, s = _slave(fmu)
    h = md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize \
        else 1e-3
    h = float(h)
    is3 = md.fmiVersion.startswith("3")
    if is3:
        s.enterInitializationMode(startTime=0.0)
    else:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    s.exitInitializationMode()
    warm = n // 10
    t, r0 = 0.0, None
    for i in range(n):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t = (i + 1) * h
        if (i + 1) % every == 0:
            st = s.getFMUState() if is3 else s.getFMUstate()
            if is3:
                s.setFMUState(st)
                s.freeFMUState(st)
            else:
                s.setFMUstate(st)
                s.freeFMUstate(st)
        if i + 1 == warm:
            gc.collect()
            r0 = rss_kb()
    gc.collect()
    r1 = rss_kb()
    s.terminate()
    s.freeInstance()
    return {"fmu": fmu, "steps": n, "every": every, "rss_warm_kb": r0, "rss_end_kb": r1,
            "kb_per_million_steps": (r1 - r0) / ((n - warm) / 1e6)}


def main(argv: list[str]) -> int:
    what, fmu = argv[1], argv[2]
    if what == "cycles":
        out = cycles(fmu, int(argv[3]) if len(argv) > 3 else 300)
    elif what == "steps":
        out = steps(fmu, int(argv[3]) if len(argv) > 3 else 1_000_000,
                    int(argv[4]) if len(argv) > 4 else 1000)
    else:
        print(__doc__, file=sys.stderr)
        return 2
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
