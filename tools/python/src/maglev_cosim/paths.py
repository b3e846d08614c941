"""Where the project's files are (docs/interface.md)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import List, Optional


def repo_root(start: Optional[Path] = None) -> Path:
    """The Cargo workspace root: $MAGLEV_ROOT, else the nearest ancestor of the current
    directory (then of this package) whose Cargo.toml has a [workspace] section."""
    env = os.environ.get("MAGLEV_ROOT")
    if env:
        return Path(env).resolve()
    for base in ([start] if start else []) + [Path.cwd(), Path(__file__).resolve().parent]:
        for d in [base.resolve(), *base.resolve().parents]:
            toml = d / "Cargo.toml"
            if toml.is_file():
                try:
                    if "[workspace]" in toml.read_text():
                        return d
                except OSError:
                    pass
    return Path.cwd()


def target_dir(root: Optional[Path] = None) -> Path:
    env = os.environ.get("CARGO_TARGET_DIR")
    root = root or repo_root()
    return Path(env) if env else root / "target"


def fmu_dir(version: str, root: Optional[Path] = None) -> Path:
    """target/fmu/fmi2 or target/fmu/fmi3 (version: "fmi2"/"fmi3")."""
    return target_dir(root) / "fmu" / version


def ssp_dir(version: str, root: Optional[Path] = None) -> Path:
    return target_dir(root) / "ssp" / version


def all_fmus(root: Optional[Path] = None) -> List[Path]:
    out = []
    for v in ("fmi2", "fmi3"):
        d = fmu_dir(v, root)
        if d.is_dir():
            out += sorted(d.glob("*.fmu"))
    return out


def example_names(root: Optional[Path] = None) -> List[str]:
    """Examples packed into target/ssp (names present in fmi2 or fmi3)."""
    names = set()
    for v in ("fmi2", "fmi3"):
        d = ssp_dir(v, root)
        if d.is_dir():
            names |= {p.stem for p in d.glob("*.ssp")}
    return sorted(names)


def cosim_binary(root: Optional[Path] = None) -> Path:
    return target_dir(root) / "release" / "cosim"
