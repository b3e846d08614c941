"""One run of a sweep, as a Dask worker executes it.

`run_task` runs the Rust master (`cosim run ...`) into a scratch folder, then
`maglev-metrics` on its CSV, and returns only the metrics (plus status and timings); the CSV is
deleted unless the task asks to keep it. This module imports nothing heavy: it is what every
worker process loads.

Errors:
* the run's own failures (a bad parameter, an FMU error, a metric that cannot be computed, a
  time-out) are *results*: status "failed" with the tool's message — deterministic, never
  retried;
* infrastructure failures (no scratch space, a binary missing on this worker) raise, so that
  Dask retries the task (`retries=`), possibly on another worker; a worker that dies is
  replaced and its task rescheduled by the scheduler itself.
"""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional

#: the master's summary line on stderr: "... written to X in 0.260 s"
_SUMMARY = re.compile(r" in ([0-9.eE+-]+) s(?:,|$)", re.M)
_MAX_ERROR = 800


def _scratch_root() -> Optional[str]:
    """The Dask worker's own local directory when running on a worker, else the default."""
    try:
        from distributed import get_worker
        return get_worker().local_directory
    except (ImportError, ValueError, AttributeError):
        return None


def _message(stderr: str, tool: str) -> str:
    """The error lines of a tool's stderr (else its last lines), shortened."""
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    errs = [ln for ln in lines if "error" in ln.lower()]
    text = " | ".join(errs or lines[-3:]) or f"{tool} failed without a message"
    return text if len(text) <= _MAX_ERROR else text[:_MAX_ERROR - 3] + "..."


def run_task(task: Dict) -> Dict:
    """Runs one task: `cosim` = the master's command line without `--output`, `metrics` = the
    maglev-metrics arguments after the CSV, `timeout` (s), `keep` = paths to copy the CSV to.
    Returns {"status", "error", "metrics", "wall_s", "sim_s"} (and, for a run that got through,
    "cosim_s" and "metrics_s": the two processes' wall times, "cpu_s": their CPU time, user +
    system — the task runs its processes one after the other); wall_s is the whole task,
    sim_s the master's own time for the run as it reports it (stepping and writing)."""
    t0 = time.perf_counter()
    for exe in (task["cosim"][0], task["metrics_exe"]):
        if not os.access(exe, os.X_OK):
            raise FileNotFoundError(f"{exe} is not an executable on this worker")
    scratch = Path(tempfile.mkdtemp(prefix="maglev-sweep-", dir=_scratch_root()))
    try:
        return _run_in(scratch, task, t0)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _failed(error: str, t0: float, sim_s=None) -> Dict:
    return {"status": "failed", "error": error, "metrics": {},
            "wall_s": time.perf_counter() - t0, "sim_s": sim_s}


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run_in(scratch: Path, task: Dict, t0: float) -> Dict:
    csv = scratch / "result.csv"
    cpu0 = _children_cpu()
    timeout = float(task["timeout"])
    cmd: List[str] = list(task["cosim"]) + ["--output", str(csv)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=scratch)
    except subprocess.TimeoutExpired:
        return _failed(f"cosim: timed out after {timeout} s", t0)
    t1 = time.perf_counter()
    m = _SUMMARY.search(p.stderr)
    sim_s = float(m.group(1)) if m else None
    if p.returncode < 0:
        return _failed(f"cosim was killed by signal {-p.returncode} (a crash in an FMU?); "
                       + _message(p.stderr, "cosim"), t0, sim_s)
    if p.returncode != 0:
        return _failed(_message(p.stderr, "cosim"), t0, sim_s)
    left = max(1.0, timeout - (time.perf_counter() - t0))
    try:
        q = subprocess.run([task["metrics_exe"], str(csv)] + list(task["metrics"]),
                           capture_output=True, text=True, timeout=left, cwd=scratch)
    except subprocess.TimeoutExpired:
        return _failed(f"maglev-metrics: timed out after {left:.0f} s", t0, sim_s)
    if q.returncode != 0:
        return _failed(_message(q.stderr, "maglev-metrics"), t0, sim_s)
    try:
        metrics = json.loads(q.stdout)
    except json.JSONDecodeError as e:
        return _failed(f"maglev-metrics: unreadable output ({e})", t0, sim_s)
    for dest in task.get("keep", ()):
        Path(dest).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(csv, dest)
    t2 = time.perf_counter()
    return {"status": "ok", "error": "", "metrics": metrics, "wall_s": t2 - t0, "sim_s": sim_s,
            "cosim_s": t1 - t0, "metrics_s": t2 - t1, "cpu_s": _children_cpu() - cpu0}
