"""Units of recorded signals: from the FMUs' model descriptions of a system, or from the
interface contract's names (docs/interface.md)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Dict, Optional

_T, _R = "xyz", ("rx", "ry", "rz")

#: variable name (regex, full match) -> unit, per docs/interface.md
INTERFACE_UNITS = [
    (r"(payload|base|init|ref)_[xyz]", "m"),
    (r"(payload|base|init|ref)_r[xyz]", "rad"),
    (r"(payload|base|init)_v[xyz]", "m/s"),
    (r"(payload|base|init)_w[xyz]", "rad/s"),
    (r"(payload|base)_a[xyz]", "m/s2"),
    (r"(payload|base)_dw[xyz]", "rad/s2"),
    (r"leg_force_[1-6]", "N"),
    (r"leg_length_[1-6]", "m"),
    (r"leg_velocity_[1-6]", "m/s"),
    (r"leg_on_stop_[1-6]", "1"),
    (r"base_reaction_f[xyz]", "N"),
    (r"base_reaction_t[xyz]", "N.m"),
    (r"ext_f[xyz]", "N"),
    (r"ext_t[xyz]", "N.m"),
    (r"time", "s"),
    # the Oscillator test model
    (r"x|x0", "m"),
    (r"v|v0", "m/s"),
    (r"a", "m/s2"),
    (r"F", "N"),
]


def interface_unit(var: str) -> Optional[str]:
    for pat, unit in INTERFACE_UNITS:
        if re.fullmatch(pat, var):
            return unit
    return None


def units_from_system(system_path, resources=()) -> Dict[str, str]:
    """comp.var -> unit for every variable of every component of an .ssp / .ssd."""
    from fmpy import read_model_description

    from . import ssp
    from .fmu import unit_of
    d = ssp.load(system_path, [Path(r) for r in resources])
    out: Dict[str, str] = {}
    try:
        for c in d.components:
            md = read_model_description(str(c.path))
            for v in md.modelVariables:
                u = unit_of(md, v)
                if u:
                    out[f"{c.name}.{v.name}"] = u
    finally:
        d.close()
    return out


def unit_of_signal(name: str, table: Optional[Dict[str, str]] = None) -> Optional[str]:
    """The unit of a CSV column `comp.var`: from the table if given, else by the interface
    name of `var`."""
    if table and name in table:
        return table[name]
    var = name.split(".", 1)[1] if "." in name else name
    return interface_unit(var)
