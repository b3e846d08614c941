"""The fmpy runner's cost per communication step, against its own FMI-call floor, in one run.

    .venv/bin/python tools/python/bench/runner_bench.py target/ssp/fmi3/paper_ladrc.ssp \
        --step 1e-4 --steps 20000 --record plant.payload_x --record plant.payload_z \
        --record controller.leg_force_1

Each figure is a whole run of N steps from t = 0 on a fresh instantiation (best of R rounds,
the variants in alternation): the floor (a Python loop making only the runner's get/set/doStep
calls, on its prepared batches), the runner without output (rows only at the start and the end),
with the --record signals at every step, and with every output at every step (CSV). Printed
as µs per step and as ratios to the floor and to the run without output.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from maglev_cosim import runner  # noqa: E402


def floor(desc, opts: runner.Options) -> float:
    """Seconds per step of the runner's FMI calls alone."""
    sim = runner.Simulation(runner.System(desc, getattr(desc, "_infos", None)), opts)
    try:
        insts, actions, h = sim.insts, sim.actions, sim.h
        start = time.perf_counter()
        for n in range(sim.n_steps):
            t = n * h
            for a in actions:
                inst = insts[a.comp]
                if type(a) is runner._Get:
                    for b in a.batches:
                        inst.get(b)
                else:
                    for b, _ in a.batches:
                        inst.set(b)
            for inst in insts:
                inst.do_step(t, h, True)
        return (time.perf_counter() - start) / sim.n_steps
    finally:
        sim.free()


def one_run(desc, opts: runner.Options, out: str) -> float:
    sim = runner.Simulation(runner.System(desc, getattr(desc, "_infos", None)), opts)
    try:
        with open(out, "w", newline="\n", buffering=1 << 16) as f:
            s = sim.run(f)
        return s.wall / sim.n_steps
    finally:
        sim.free()


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("system")
    p.add_argument("--step", type=float, required=True)
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--record", action="append", default=[])
    a = p.parse_args(argv)
    desc = runner.load_description(a.system, (), ())
    base = dict(start_time=0.0, stop_time=a.steps * a.step, step=a.step, log="quiet")
    variants = [
        ("fmpy FMI-call floor (gets, sets, doSteps only)", None),
        ("fmpy runner, no output", runner.Options(**base, output_interval=a.steps * a.step)),
        ("fmpy runner, few signals every step, csv", runner.Options(**base, record=a.record)),
        ("fmpy runner, every output every step, csv", runner.Options(**base)),
    ]
    best = [float("inf")] * len(variants)
    with tempfile.TemporaryDirectory(prefix="runner-bench-") as d:
        out = os.path.join(d, "r.csv")
        try:
            for _ in range(a.rounds):
                for k, (_, o) in enumerate(variants):
                    s = floor(desc, runner.Options(**base)) if o is None else one_run(desc, o, out)
                    best[k] = min(best[k], s)
        finally:
            desc.close()
    print(f"system:  {a.system}")
    print(f"run:     {a.steps} steps of {a.step} s, best of {a.rounds} rounds (wall time)")
    print(f"few:     {', '.join(a.record)}")
    print(f"{'variant (µs per step)':<50} {'wall':>9} {'×floor':>7} {'×none':>7}")
    for (label, _), b in zip(variants, best):
        print(f"{label:<50} {b * 1e6:>9.2f} {b / best[0]:>7.3f} {b / best[1]:>7.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
