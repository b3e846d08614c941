"""Steady amplitude of a recorded signal at one frequency: the analysis' own least-squares fit
(``maglev-metrics``, tools/analysis), so that ``maglev_cosim fit``, the sweeps and
``maglev-report`` measure alike. The fit is a·cos(ωt) + b·sin(ωt) plus a quadratic polynomial
(what is left of slow transients and drift) over the window; the amplitude is √(a² + b²)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Optional

from . import paths
from .fmu import CosimError


def metrics_binary(root: Optional[Path] = None, build: bool = True) -> Path:
    """target/release/maglev-metrics, built with cargo when missing."""
    exe = paths.target_dir(root) / "release" / "maglev-metrics"
    if not exe.is_file() and build:
        r = subprocess.run(["cargo", "build", "--release", "-p", "maglev-analysis", "--bin",
                            "maglev-metrics"], cwd=paths.repo_root(root))
        if r.returncode != 0:
            raise CosimError(str(exe), "cargo build", "building maglev-metrics failed")
    if not exe.is_file():
        raise CosimError(str(exe), "", "not found: cargo build --release -p maglev-analysis")
    return exe


def amplitude(csv, signal: str, omega: float, t_from: float = 1.0,
              t_to: Optional[float] = None, exe: Optional[Path] = None) -> float:
    """Amplitude of `signal` (a CSV column) at `omega` rad/s over [t_from, t_to] s."""
    if not Path(csv).is_file():
        raise CosimError(str(csv), "", "no such file")
    metric = f"name=a,kind=amplitude,signal={signal},omega={omega!r},from={t_from!r}"
    if t_to is not None:
        metric += f",to={t_to!r}"
    r = subprocess.run([str(exe or metrics_binary()), str(csv), "--metric", metric],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise CosimError(str(csv), f"fit {signal}", r.stderr.strip().removeprefix("maglev-metrics: "))
    return float(json.loads(r.stdout)["a"])
