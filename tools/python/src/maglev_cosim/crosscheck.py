"""`crosscheck`: the Rust master (`target/release/cosim run ...`) and the fmpy runner on the
same system with the same options, for the FMI 2.0 and the FMI 3.0 archive of an example;
agreement to ε as the interface contract defines it. The two FMI versions are also compared
with each other (both runs of the fmpy runner), since the interface promises the same
behaviour, and the Rust master's Parquet results with its CSV (they must hold the same bits;
checked when pyarrow is installed)."""

from __future__ import annotations

import os
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from . import paths
from .results import Comparison, compare_files


@dataclass
class CrossReport:
    system: str
    comparisons: List[Tuple[str, Comparison]] = field(default_factory=list)
    errors: List[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors and all(c.ok for _, c in self.comparisons)

    def text(self) -> str:
        lines = [f"{self.system}: {'OK' if self.ok else 'FAILED'}"]
        for what, c in self.comparisons:
            lines.append(f"  {what}: " + c.summary().replace("\n", "\n  "))
        for e in self.errors:
            lines.append(f"  error: {e}")
        return "\n".join(lines)


def systems_for(arg: str, root: Optional[Path] = None) -> List[Tuple[str, Path]]:
    """(label, path) of the systems to check for an argument: an example name (both
    target/ssp/fmi2/X.ssp and fmi3/X.ssp), a path inside target/ssp/fmiN (both versions too),
    or any other .ssp / .ssd (just that one)."""
    p = Path(arg)
    if p.suffix.lower() not in (".ssp", ".ssd") and not p.exists():
        name = arg
    elif p.parent.name in ("fmi2", "fmi3") and p.parent.parent.name == "ssp":
        name = p.stem
        root_ssp = p.parent.parent
        out = []
        for v in ("fmi2", "fmi3"):
            q = root_ssp / v / p.name
            if q.is_file():
                out.append((v, q))
        return out or [(p.parent.name, p)]
    else:
        return [(p.suffix.lstrip("."), p)]
    out = []
    for v in ("fmi2", "fmi3"):
        q = paths.ssp_dir(v, root) / f"{name}.ssp"
        if q.is_file():
            out.append((v, q))
    return out


def ensure_cosim(root: Optional[Path] = None, build: bool = True) -> Path:
    exe = paths.cosim_binary(root)
    if exe.is_file():
        return exe
    if not build:
        raise FileNotFoundError(f"{exe} does not exist: build it with `cargo build --release -p cosim`")
    r = subprocess.run(["cargo", "build", "--release", "-p", "cosim"],
                       cwd=paths.repo_root(root), capture_output=True, text=True)
    if r.returncode != 0 or not exe.is_file():
        raise RuntimeError(f"`cargo build --release -p cosim` failed:\n{r.stderr[-4000:]}")
    return exe


def run_rust(exe: Path, system: Path, run_args: Sequence[str], out: Path) -> None:
    cmd = [str(exe), "run", str(system), *run_args, "--output", str(out), "--quiet"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr.strip()}")


def run_python(system: Path, run_args: Sequence[str], out: Path) -> None:
    from . import runner
    from .run_options import options_from_args, preload, run_parser
    ns = run_parser().parse_args([str(system), *run_args, "--output", str(out)])
    preload(ns.preload)
    opts = options_from_args(ns)
    runner.run(str(system), opts, str(out), resources=ns.resources or [])


def _have_pyarrow() -> bool:
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def crosscheck(arg: str, run_args: Sequence[str], eps: float = 1e-12,
               cosim: Optional[Path] = None, keep: Optional[Path] = None,
               root: Optional[Path] = None, cross_version: bool = True,
               build: bool = True) -> CrossReport:
    rep = CrossReport(arg)
    systems = systems_for(arg, root)
    if not systems:
        rep.errors.append(f"no system '{arg}' (looked for {paths.ssp_dir('fmi2', root)}/{arg}.ssp "
                          f"and {paths.ssp_dir('fmi3', root)}/{arg}.ssp)")
        return rep
    try:
        exe = cosim or ensure_cosim(root, build)
    except Exception as e:  # noqa: BLE001
        rep.errors.append(str(e))
        return rep
    tmp = None
    if keep is None:
        tmp = tempfile.TemporaryDirectory(prefix="maglev-crosscheck-")
        work = Path(tmp.name)
    else:
        work = Path(keep)
        work.mkdir(parents=True, exist_ok=True)
    try:
        py_results = []
        for label, sysp in systems:
            stem = f"{sysp.stem}_{label}"
            a, b = work / f"{stem}_rust.csv", work / f"{stem}_fmpy.csv"
            pq = work / f"{stem}_rust.parquet"
            try:
                run_rust(exe, sysp, run_args, a)
                run_python(sysp, run_args, b)
            except Exception as e:  # noqa: BLE001
                rep.errors.append(f"{sysp}: {e}")
                continue
            rep.comparisons.append((f"{label} Rust vs fmpy", compare_files(a, b, eps)))
            py_results.append((label, b))
            if _have_pyarrow():
                try:
                    run_rust(exe, sysp, run_args, pq)
                    c = compare_files(a, pq, eps)
                except Exception as e:  # noqa: BLE001
                    rep.errors.append(f"{sysp} (Parquet): {e}")
                    continue
                if not c.bit_identical:
                    c.problems.append("the Parquet values are not bit-identical to the CSV's")
                rep.comparisons.append((f"{label} Rust CSV vs Parquet", c))
        if cross_version and len(py_results) == 2:
            (la, pa), (lb, pb) = py_results
            rep.comparisons.append((f"{la} vs {lb} (fmpy)", compare_files(pa, pb, eps)))
    finally:
        if tmp is not None:
            tmp.cleanup()
    return rep
