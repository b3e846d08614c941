"""Result file (CSV or Parquet) -> PNG figures (matplotlib, Agg backend), axes labelled with
units.

Default layout (the paper's case): one figure each for the payload pose (x y z in m, rx ry rz
in rad), the payload acceleration, the base motion and the leg forces (N) — each made when the
CSV holds those signals. A CSV with none of them (e.g. the Oscillator systems) gets one figure
with a panel per unit. `signals` selects columns instead (full names `comp.var`, bare variable
names, or fnmatch patterns such as `plant.payload_*`).

Several result files (`plot_overlay`, `maglev_cosim plot A.csv B.csv` or `LABEL=FILE`): one
figure, a panel per selected signal (default: the payload translation `payload_x/y/z`), a curve
per file, labelled — e.g. one controller against another on the same system.
"""

from __future__ import annotations

import fnmatch
import re
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .results import Result, read_results  # noqa: E402
from .units import unit_of_signal  # noqa: E402

#: (file stem, title, [(quantity, variable-name regex)])
PAPER_FIGURES = [
    ("payload_pose", "Payload pose deviation from nominal",
     [("translation", r"payload_[xyz]"), ("rotation", r"payload_r[xyz]")]),
    ("payload_acceleration", "Payload acceleration",
     [("linear acceleration", r"payload_a[xyz]"), ("angular acceleration", r"payload_dw[xyz]")]),
    ("base_motion", "Base motion (disturbance)",
     [("translation", r"base_[xyz]"), ("rotation", r"base_r[xyz]")]),
    ("leg_forces", "Actuator forces along the legs", [("leg force", r"leg_force_[1-6]")]),
]

QUANTITY = {"m": "displacement", "rad": "angle", "m/s": "velocity", "rad/s": "angular velocity",
            "m/s2": "acceleration", "rad/s2": "angular acceleration", "N": "force",
            "N.m": "torque", "1": "value", "s": "time", "kg": "mass"}


def _var(col: str) -> str:
    return col.split(".", 1)[1] if "." in col else col


def _labels(cols: Sequence[str]) -> List[str]:
    vs = [_var(c) for c in cols]
    return vs if len(set(vs)) == len(vs) else list(cols)


def _unit_label(quantity: str, units: List[Optional[str]]) -> str:
    us = sorted({u for u in units if u})
    if not us:
        return f"{quantity} (unit unknown)"
    return f"{quantity} ({', '.join(us)})"


def _panel(ax, res: Result, cols: Sequence[str], quantity: str, table):
    t = res.time
    styles = ["-", "--", "-.", ":"]
    for i, (c, lab) in enumerate(zip(cols, _labels(cols))):
        # line styles vary too, so that coinciding curves (symmetric legs) stay visible
        ax.plot(t, res[c], label=lab, linewidth=1.2, linestyle=styles[i % 4] if len(cols) > 3 else "-")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(_unit_label(quantity, [unit_of_signal(c, table) for c in cols]))
    ax.grid(True, alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
    ax.legend(loc="best", fontsize="small", ncol=2 if len(cols) > 3 else 1)
    ax.set_title(quantity)


def _figure(title: str, panels: List[Tuple[str, List[str]]], res: Result, table) -> Figure:
    n = len(panels)
    fig = Figure(figsize=(8, 2.8 * n + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, (q, cols) in zip(axes, panels):
        _panel(ax, res, cols, q, table)
    fig.suptitle(title)
    return fig


def select(res: Result, patterns: Sequence[str]) -> List[str]:
    out: List[str] = []
    for p in patterns:
        hits = [c for c in res.signals
                if c == p or _var(c) == p or fnmatch.fnmatchcase(c, p) or fnmatch.fnmatchcase(_var(c), p)]
        if not hits:
            raise ValueError(f"{res.path}: no signal matches '{p}' (signals: {', '.join(res.signals[:20])}"
                             + (", ..." if len(res.signals) > 20 else "") + ")")
        out += [h for h in hits if h not in out]
    return out


def by_unit(res: Result, cols: Sequence[str], table) -> List[Tuple[str, List[str]]]:
    groups: Dict[str, List[str]] = {}
    for c in cols:
        groups.setdefault(unit_of_signal(c, table) or "?", []).append(c)
    return [(QUANTITY.get(u, "value") if u != "?" else "value", cs) for u, cs in groups.items()]


def make_figures(res: Result, units: Optional[Dict[str, str]] = None,
                 signals: Optional[Sequence[str]] = None) -> List[Tuple[str, Figure]]:
    """The figures for a result: [(file stem, Figure)]."""
    stem = Path(res.path).stem
    if signals:
        cols = select(res, signals)
        return [(f"{stem}_signals", _figure(f"{stem}: selected signals", by_unit(res, cols, units),
                                            res, units))]
    figs = []
    for name, title, spec in PAPER_FIGURES:
        panels = []
        for q, pat in spec:
            cols = [c for c in res.signals if re.fullmatch(pat, _var(c))]
            if cols:
                panels.append((q, cols))
        if panels:
            figs.append((f"{stem}_{name}", _figure(title, panels, res, units)))
    if not figs:
        panels = by_unit(res, res.signals, units)
        if panels:
            figs.append((f"{stem}_signals", _figure(f"{stem}: all signals", panels, res, units)))
    return figs


def plot_csv(csv_path, out_dir=None, signals: Optional[Sequence[str]] = None,
             system=None, dpi: int = 120, resources=()) -> List[Tuple[Path, Figure]]:
    """Writes the PNGs of a result file (`.csv`, or `.parquet`); returns [(path, Figure)]."""
    res = read_results(csv_path)
    units = None
    if system is not None:
        from .units import units_from_system
        units = units_from_system(system, resources)
    out = Path(out_dir) if out_dir else Path(csv_path).parent
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, fig in make_figures(res, units, signals):
        p = out / f"{name}.png"
        fig.savefig(p, dpi=dpi)
        written.append((p, fig))
    return written


#: Signals overlaid when none are selected: the payload translation.
OVERLAY_DEFAULT = ["*payload_x", "*payload_y", "*payload_z"]


def plot_overlay(runs: Sequence[Tuple[str, str]], out_dir=None,
                 signals: Optional[Sequence[str]] = None, system=None, dpi: int = 120,
                 resources=()) -> List[Tuple[Path, Figure]]:
    """One PNG overlaying several result files: runs = [(label, path)]; a panel per signal
    (matched in the first file; every file must have it), a curve per run."""
    if not runs:
        raise ValueError("plot: no result file")
    results = [(label, read_results(path)) for label, path in runs]
    units = None
    if system is not None:
        from .units import units_from_system
        units = units_from_system(system, resources)
    first = results[0][1]
    cols = select(first, signals) if signals else [
        c for c in first.signals if any(fnmatch.fnmatchcase(c, p) for p in OVERLAY_DEFAULT)]
    if not cols:
        raise ValueError(f"{first.path}: none of the signals {', '.join(OVERLAY_DEFAULT)}; "
                         "select some with --signals")
    for label, r in results[1:]:
        missing = [c for c in cols if c not in r.signals]
        if missing:
            raise ValueError(f"{r.path} ({label}): no signal {', '.join(missing)}")
    fig = Figure(figsize=(8, 2.6 * len(cols) + 0.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(cols), 1, sharex=True, squeeze=False)[:, 0]
    styles = ["-", "--", "-.", ":"]
    for ax, c in zip(axes, cols):
        for i, (label, r) in enumerate(results):
            ax.plot(r.time, r[c], label=label, linewidth=1.2, linestyle=styles[i % 4])
        ax.set_ylabel(_unit_label(_var(c), [unit_of_signal(c, units)]))
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        ax.legend(loc="best", fontsize="small")
        ax.set_title(c)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(" vs ".join(label for label, _ in results))
    out = Path(out_dir) if out_dir else Path(runs[0][1]).parent
    out.mkdir(parents=True, exist_ok=True)
    p = out / "overlay.png"
    fig.savefig(p, dpi=dpi)
    return [(p, fig)]
