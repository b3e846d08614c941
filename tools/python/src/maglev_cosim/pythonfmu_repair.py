"""Make an FMU built by pythonfmu (FMI 2.0) a complete one: build it, then repair its model
description.

pythonfmu 0.7 writes ``ModelStructure/Outputs`` but no ``InitialUnknowns``, so ``fmpy validate``
rejects the FMU ("ModelStructure/InitialUnknowns does not contain the expected set of
variables"), and its ``Real`` variables carry no unit. :func:`repair` rewrites
``modelDescription.xml`` inside the archive:

* every output (and calculated parameter) whose ``initial`` is calculated or approx — the
  default for an output — is listed in ``InitialUnknowns`` (FMI 2.0 §2.2.8);
* each output and initial unknown gets an explicit ``dependencies`` list: every input. A
  getter-based output (the law computed in the getter) is direct feedthrough of the inputs,
  and FMI 2.0 reads an absent list the same way; writing it makes the exchange order visible
  to every tool (``cosim info``);
* a ``Real`` without a unit whose name is one of the interface's (``leg_force_i`` N,
  ``leg_length_i`` m, ``payload_x`` m, ...) gets that unit, declared in ``UnitDefinitions``;
  so does one whose description ends with a known unit in parentheses (``"... (N/m)"``: the
  template's way to give units, as pythonfmu has no unit argument); ``units`` adds or
  overrides others (``{"leg_kp": "N/m"}``).

Everything else is kept byte for byte (other archive members, their order).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Dict, List, Optional

from .fmu import CosimError
from .units import interface_unit

MD = "modelDescription.xml"

#: SI base-unit exponents of the units the repair may declare.
BASE_UNITS = {
    "m": {"m": "1"}, "rad": {"rad": "1"}, "s": {"s": "1"}, "kg": {"kg": "1"},
    "m/s": {"m": "1", "s": "-1"}, "rad/s": {"rad": "1", "s": "-1"},
    "m/s2": {"m": "1", "s": "-2"}, "rad/s2": {"rad": "1", "s": "-2"},
    "N": {"kg": "1", "m": "1", "s": "-2"}, "N.m": {"kg": "1", "m": "2", "s": "-2"},
    "N/m": {"kg": "1", "s": "-2"}, "N.s/m": {"kg": "1", "s": "-1"},
    "kg.m2": {"kg": "1", "m": "2"},
}


def is_pythonfmu(fmu: Path) -> bool:
    """Whether an FMU was made by pythonfmu (generationTool, or its resources/slavemodule.txt)."""
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        if "resources/slavemodule.txt" in names:
            return True
        root = ET.fromstring(z.read(MD))
    return root.get("generationTool", "").startswith("PythonFMU")


def _described_unit(sv: ET.Element) -> Optional[str]:
    m = re.search(r"\(([^()\s]+)\)\s*$", sv.get("description") or "")
    return m.group(1) if m and m.group(1) in BASE_UNITS else None


def _initial(sv: ET.Element) -> str:
    if sv.get("initial"):
        return sv.get("initial")
    c, v = sv.get("causality", "local"), sv.get("variability", "continuous")
    if c == "output" or c == "calculatedParameter":
        return "calculated"
    return "exact" if v in ("constant", "fixed", "tunable") or c in ("parameter", "input") else "calculated"


def _unknown(parent: ET.Element, index: int, deps: List[int]) -> None:
    ET.SubElement(parent, "Unknown", index=str(index), dependencies=" ".join(map(str, deps)),
                  dependenciesKind=" ".join(["dependent"] * len(deps)))


def repair_xml(text: bytes, units: Optional[Dict[str, str]] = None) -> (bytes, List[str]):
    """The repaired model description and what was changed (one line each)."""
    root = ET.fromstring(text)
    if root.get("fmiVersion") != "2.0":
        raise CosimError(MD, "fmiModelDescription@fmiVersion",
                         f"'{root.get('fmiVersion')}': only FMI 2.0 model descriptions are repaired")
    svs = root.findall("ModelVariables/ScalarVariable")
    inputs = [i + 1 for i, sv in enumerate(svs) if sv.get("causality") == "input"]
    changes: List[str] = []
    declared = set()
    for sv in svs:
        real = sv.find("Real")
        if real is None:
            continue
        unit = (units or {}).get(sv.get("name")) or (
            None if real.get("unit") else interface_unit(sv.get("name")) or _described_unit(sv))
        if unit and real.get("unit") != unit:
            real.set("unit", unit)
            changes.append(f"{sv.get('name')}: unit {unit}")
        if real.get("unit"):
            declared.add(real.get("unit"))
    _declare_units(root, declared)
    ms = root.find("ModelStructure")
    if ms is None:
        ms = ET.SubElement(root, "ModelStructure")
    outs = [i + 1 for i, sv in enumerate(svs) if sv.get("causality") == "output"]
    for tag in ("Outputs", "InitialUnknowns"):
        old = ms.find(tag)
        if old is not None:
            ms.remove(old)
    initial = [i + 1 for i, sv in enumerate(svs)
               if (sv.get("causality") in ("output", "calculatedParameter"))
               and _initial(sv) in ("calculated", "approx")]
    order = []
    if outs:
        o = ET.Element("Outputs")
        for i in outs:
            _unknown(o, i, inputs)
        order.append(o)
    der = ms.find("Derivatives")
    if der is not None:
        ms.remove(der)
        order.append(der)
    if initial:
        iu = ET.Element("InitialUnknowns")
        for i in initial:
            _unknown(iu, i, inputs)
        order.append(iu)
        changes.append(f"InitialUnknowns: {', '.join(svs[i - 1].get('name') for i in initial)}")
    for k, el in enumerate(order):
        ms.insert(k, el)
    if outs:
        changes.append(f"Outputs: dependencies on the {len(inputs)} input(s)")
    ET.indent(root, space="\t")
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True) + b"\n", changes


def _declare_units(root: ET.Element, names) -> None:
    ud = root.find("UnitDefinitions")
    have = set() if ud is None else {u.get("name") for u in ud.findall("Unit")}
    todo = sorted(n for n in names if n not in have)
    if not todo:
        return
    if ud is None:
        ud = ET.Element("UnitDefinitions")
        # UnitDefinitions comes right after CoSimulation/ModelExchange (FMI 2.0 schema order).
        kids = list(root)
        pos = max((k for k, e in enumerate(kids) if e.tag in ("ModelExchange", "CoSimulation")),
                  default=-1) + 1
        root.insert(pos, ud)
    for n in todo:
        u = ET.SubElement(ud, "Unit", name=n)
        if n in BASE_UNITS:
            ET.SubElement(u, "BaseUnit", BASE_UNITS[n])


def repair(fmu, units: Optional[Dict[str, str]] = None) -> List[str]:
    """Repairs a pythonfmu FMU in place; returns the changes (empty: nothing to do)."""
    fmu = Path(fmu)
    try:
        with zipfile.ZipFile(fmu) as z:
            members = [(i, z.read(i.filename)) for i in z.infolist()]
    except (OSError, zipfile.BadZipFile) as e:
        raise CosimError(str(fmu), "", f"cannot read the archive: {e}") from None
    md = [d for i, d in members if i.filename == MD]
    if not md:
        raise CosimError(str(fmu), MD, "missing from the archive")
    new, changes = repair_xml(md[0], units)
    if new == md[0]:
        return []
    tmp = fmu.with_name(fmu.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for info, data in members:
            z.writestr(info, new if info.filename == MD else data)
    tmp.replace(fmu)
    return changes


def build(script, out_dir, units: Optional[Dict[str, str]] = None, python: Optional[str] = None):
    """``pythonfmu build -f SCRIPT -d OUT_DIR``, then :func:`repair`; returns (FMU, changes)."""
    script, out_dir = Path(script), Path(out_dir)
    if not script.is_file():
        raise CosimError(str(script), "", "no such file (the pythonfmu script)")
    out_dir.mkdir(parents=True, exist_ok=True)
    cmd = [python or sys.executable, "-m", "pythonfmu", "build", "-f", str(script), "-d", str(out_dir)]
    with tempfile.TemporaryFile() as err:
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=err)
        if r.returncode != 0:
            err.seek(0)
            raise CosimError(str(script), "pythonfmu build",
                             err.read().decode(errors="replace").strip().splitlines()[-1:] or "failed")
    fmu = out_dir / f"{script.stem}.fmu"
    if not fmu.is_file():
        raise CosimError(str(script), "pythonfmu build", f"did not write {fmu}")
    return fmu, repair(fmu, units)
