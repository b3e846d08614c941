"""Memory stays flat: loading and unloading an FMU's library, as a parameter sweep with fmpy
does, and a long run with FMU-state get/set/free, grow the process by (next to) nothing.

Each measurement runs in a fresh Python process (memory_probe.py), so that one FMU's growth
is measured alone. MAGLEV_MEMORY_CYCLES / MAGLEV_MEMORY_STEPS change the counts.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import all_fmus, require_fmu

PROBE = Path(__file__).with_name("memory_probe.py")
CYCLES = int(os.environ.get("MAGLEV_MEMORY_CYCLES", "300"))
STEPS = int(os.environ.get("MAGLEV_MEMORY_STEPS", "200000"))
# Limits: a leak of the model description on each unload was 66-281 kB per cycle; glibc's
# heap and fmpy's own bookkeeping move by a few kB.
KB_PER_CYCLE = 10.0
KB_PER_MILLION_STEPS = 64.0


def probe(*args) -> dict:
    r = subprocess.run([sys.executable, str(PROBE), *map(str, args)], capture_output=True,
                       text=True, timeout=1800)
    assert r.returncode == 0, f"memory probe {args} failed:\n{r.stderr[-3000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("fmu", all_fmus(), ids=lambda p: f"{p.parent.name}-{p.stem}")
def test_load_unload_cycles_do_not_grow_the_process(fmu):
    out = probe("cycles", require_fmu(fmu), CYCLES)
    assert out["kb_per_cycle"] < KB_PER_CYCLE, (
        f"{fmu.name}: {out['kb_per_cycle']:.1f} kB per load/unload cycle over "
        f"{out['cycles'] - out['warmup']} cycles after warm-up ({out})")


@pytest.mark.parametrize("fmu", all_fmus(), ids=lambda p: f"{p.parent.name}-{p.stem}")
def test_long_run_with_fmu_states_keeps_rss_flat(fmu):
    out = probe("steps", require_fmu(fmu), STEPS, 1000)
    assert out["kb_per_million_steps"] < KB_PER_MILLION_STEPS, (
        f"{fmu.name}: RSS grew {out['rss_end_kb'] - out['rss_warm_kb']} kB over "
        f"{out['steps']} steps with an FMU state get/set/free every 1000 ({out})")
