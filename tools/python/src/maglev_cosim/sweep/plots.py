"""Plots of a sweep's results (matplotlib, Agg), one PNG per numeric metric:

* a 2-D grid (product of two non-random axes): `heatmap_<metric>.png`, cells coloured by the
  metric (log colour scale when it spans more than a decade), log axes for `log` ranges, the
  value written in each cell of grids up to 12 × 12, and for an ISS ratio the contour
  ratio = 1 (the limit);
* a Monte Carlo sweep (any random axis): `mc_<metric>.png`, the histogram of the metric and its
  scatter against each swept parameter (up to four);
* a 1-D sweep: `line_<metric>.png`, the metric against the parameter.

Failed runs are left out (a grid shows them as blank cells).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, List, Sequence

from . import spec as specmod


def _numeric(rows: Sequence[Dict], col: str) -> bool:
    vals = [r.get(col) for r in rows if r.get("status") == "ok"]
    return bool(vals) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)


def _numeric_axis(a: specmod.Axis) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in a.values)


def _edges(vals: Sequence[float], log: bool):
    import numpy as np
    v = np.log10(vals) if log else np.asarray(vals, dtype=float)
    if len(v) == 1:
        e = np.array([v[0] - 0.5, v[0] + 0.5]) if not log else np.array([v[0] - 0.1, v[0] + 0.1])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    return 10 ** e if log else e


def _label(name: str, metric: specmod.MetricSpec = None) -> str:
    units = {"amplitude": "", "rms": "", "peak_stroke": " (m)", "peak_force": " (N)",
             "iss_ratio": " (band RMS / ISS limit)"}
    return name + (units.get(metric.kind, "") if metric else "")


def _metrics(spec: specmod.Spec, rows) -> List[specmod.MetricSpec]:
    return [m for m in spec.metrics if _numeric(rows, m.name)]


def plot_sweep(spec: specmod.Spec, rows: List[Dict], out: Path) -> List[Path]:
    import matplotlib
    matplotlib.use("Agg")
    if not any(r.get("status") == "ok" for r in rows):
        return []
    grid = spec.grid_shape()
    if grid and all(_numeric_axis(a) for a in grid):
        return [_heatmap(spec, grid, rows, m, out) for m in _metrics(spec, rows)]
    if spec.is_monte_carlo():
        return [_monte_carlo(spec, rows, m, out) for m in _metrics(spec, rows)]
    if len(spec.axes) == 1 and _numeric_axis(spec.axes[0]):
        return [_line(spec, rows, m, out) for m in _metrics(spec, rows)]
    return []


def _heatmap(spec, grid, rows, m: specmod.MetricSpec, out: Path) -> Path:
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import LogNorm
    ax0, ax1 = grid
    z = np.full((len(ax0.values), len(ax1.values)), np.nan)
    for r in rows:
        if r.get("status") == "ok" and isinstance(r.get(m.name), (int, float)):
            i, j = divmod(r["run"], len(ax1.values))
            z[i, j] = r[m.name]
    fin = z[np.isfinite(z)]
    log_c = fin.size > 0 and fin.min() > 0 and fin.max() / fin.min() > 10
    fig, ax = plt.subplots(figsize=(7.5, 5.8))
    xe, ye = _edges(ax1.values, ax1.kind == "log"), _edges(ax0.values, ax0.kind == "log")
    mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(z), cmap="viridis", shading="flat",
                         norm=LogNorm(vmin=fin.min(), vmax=fin.max()) if log_c else None)
    fig.colorbar(mesh, ax=ax, label=_label(m.name, m))
    _value_ticks(ax.xaxis, ax1, ax.set_xscale)
    _value_ticks(ax.yaxis, ax0, ax.set_yscale)
    if m.kind == "iss_ratio" and fin.size and fin.min() < 1 < fin.max():
        ax.contour(ax1.values, ax0.values, np.ma.masked_invalid(z), levels=[1.0], colors="w",
                   linewidths=2)
    if z.shape[0] <= 12 and z.shape[1] <= 12:
        for i, y in enumerate(ax0.values):
            for j, x in enumerate(ax1.values):
                if np.isfinite(z[i, j]):
                    ax.text(x, y, f"{z[i, j]:.2g}", ha="center", va="center", fontsize=7,
                            color="w" if _dark(mesh, z[i, j]) else "k")
    ax.set_xlabel(ax1.name)
    ax.set_ylabel(ax0.name)
    ax.set_title(f"{spec.title}: {m.name}", fontsize=10)
    fig.tight_layout()
    p = out / f"heatmap_{m.name}.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def _value_ticks(axis, a: specmod.Axis, set_scale):
    """Log scale for log ranges; ticks at the grid values when there are few."""
    from matplotlib.ticker import FixedLocator, NullLocator
    if a.kind == "log":
        set_scale("log")
    if len(a.values) <= 12:
        axis.set_major_locator(FixedLocator(list(a.values)))
        axis.set_minor_locator(NullLocator())
        axis.set_major_formatter(lambda v, _: f"{v:.4g}")


def _dark(mesh, v) -> bool:
    r, g, b, _ = mesh.cmap(mesh.norm(v))
    return 0.299 * r + 0.587 * g + 0.114 * b < 0.5


def _monte_carlo(spec, rows, m: specmod.MetricSpec, out: Path) -> Path:
    import matplotlib.pyplot as plt
    import numpy as np
    ok = [r for r in rows if r.get("status") == "ok" and isinstance(r.get(m.name), (int, float))
          and math.isfinite(r[m.name])]
    y = np.array([r[m.name] for r in ok])
    params = [a for a in spec.axes if _numeric(rows, a.name)][:4]
    fig, axes = plt.subplots(1, 1 + len(params), figsize=(3.6 * (1 + len(params)), 3.4),
                             squeeze=False)
    ax = axes[0, 0]
    ax.hist(y, bins=min(40, max(5, int(math.sqrt(len(y))) + 1)), color="C0")
    ax.set_xlabel(_label(m.name, m))
    ax.set_ylabel("runs")
    ax.set_title(f"{len(y)} runs: mean {y.mean():.3g}, max {y.max():.3g}", fontsize=9)
    for k, a in enumerate(params, 1):
        axk = axes[0, k]
        axk.scatter([r[a.name] for r in ok], y, s=8, alpha=0.7)
        axk.set_xlabel(a.name)
        axk.set_ylabel(m.name)
    fig.suptitle(f"{spec.title}: {m.name}", fontsize=10)
    fig.tight_layout()
    p = out / f"mc_{m.name}.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def _line(spec, rows, m: specmod.MetricSpec, out: Path) -> Path:
    import matplotlib.pyplot as plt
    a = spec.axes[0]
    ok = [r for r in rows if r.get("status") == "ok" and isinstance(r.get(m.name), (int, float))]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([r[a.name] for r in ok], [r[m.name] for r in ok], "o-")
    if a.kind == "log":
        ax.set_xscale("log")
    ax.set_xlabel(a.name)
    ax.set_ylabel(_label(m.name, m))
    ax.set_title(f"{spec.title}: {m.name}", fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    p = out / f"line_{m.name}.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p
