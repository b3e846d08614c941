"""SSP 1.0 system descriptions: `.ssp` archives and bare `.ssd` files with their `.ssv`
parameter sets — the same reading rules as the Rust master (tools/cosim/src/ssp/).

Elements and attributes are matched on local names, so any namespace prefix (or none) works.

Sources (`Component@source`, `ParameterBinding@source`) are looked up, in this order:
1. relative to the folder of the `.ssd` (for an `.ssp`: the archive's root),
2. by file name in that folder,
3. by file name in each extra resource folder given.
`file:` URIs are taken as paths.

Declared Connectors are checked against the FMUs when a system is loaded (`check_connectors`):
a missing variable, or a kind, type or unit that disagrees, is an error naming the component
and the Connector.

Parameter bindings are applied in this order: the system's, then each component's (in the
SSD's element order). A binding on a component is lenient (names the FMU does not have are
skipped, so one parameter set feeds several components); a binding on the system needs names
`component.variable` that exist.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple, Union

from lxml import etree

from .fmu import CosimError, BOOLEAN, INTEGER, REAL, STRING


def local(tag) -> str:
    if not isinstance(tag, str):
        return ""  # comments, processing instructions
    return tag.rsplit("}", 1)[-1]


def attr(el, name: str) -> Optional[str]:
    """Attribute by local name (SSP attributes are unqualified, but be lenient)."""
    v = el.get(name)
    if v is not None:
        return v
    for k, v in el.attrib.items():
        if local(k) == name:
            return v
    return None


def children(el, name: Optional[str] = None):
    return [c for c in el if isinstance(c.tag, str) and (name is None or local(c.tag) == name)]


def child(el, name: str):
    for c in el:
        if isinstance(c.tag, str) and local(c.tag) == name:
            return c
    return None


def parse_double(s: str) -> Optional[float]:
    t = s.strip()
    if t in ("INF", "+INF"):
        return float("inf")
    if t == "-INF":
        return float("-inf")
    if t == "NaN":
        return float("nan")
    try:
        # Rust's f64::from_str accepts "1e3", "inf", "nan", "+1"; Python's float() too.
        return float(t)
    except ValueError:
        return None


def parse_bool(s: str) -> Optional[bool]:
    t = s.strip()
    if t in ("true", "1"):
        return True
    if t in ("false", "0"):
        return False
    return None


@dataclass
class Connector:
    name: str
    kind: str
    kind_of_value: Optional[str] = None
    unit: Optional[str] = None
    #: the type element's local name as written (Real, Integer, Boolean, String, Binary, ...)
    type_name: Optional[str] = None


@dataclass
class Component:
    name: str
    source: str
    path: Optional[Path]
    connectors: List[Connector] = field(default_factory=list)
    #: communication step of this component (annotation type="cosim", CommunicationStep@value)
    step: Optional[float] = None
    line: int = 0


@dataclass
class Connection:
    start_element: Optional[str]
    start_connector: str
    end_element: Optional[str]
    end_connector: str
    line: int = 0
    #: suppressUnitConversion="true": values pass as they are between different units
    suppress_unit_conversion: bool = False

    def label(self) -> str:
        a = f"{self.start_element}.{self.start_connector}" if self.start_element else self.start_connector
        b = f"{self.end_element}.{self.end_connector}" if self.end_element else self.end_connector
        return f"Connection {a} -> {b}"


@dataclass
class ParameterValue:
    component: str
    variable: str
    #: (kind, value): kind one of Real, Integer, Boolean, String
    kind: str
    value: Union[float, int, bool, str]
    unit: Optional[str]
    origin: str
    lenient: bool


@dataclass
class SystemDescription:
    file: str
    name: str
    components: List[Component]
    connectors: List[Connector]
    connections: List[Connection]
    parameters: List[ParameterValue]
    start_time: Optional[float]
    stop_time: Optional[float]
    base_dir: Path
    parameter_sources: List[Tuple[str, Path]]
    _tmp: Optional[str] = None

    def close(self):
        if self._tmp:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001
            pass

    def component(self, name: str) -> Optional[Component]:
        for c in self.components:
            if c.name == name:
                return c
        return None


def resolve_source(base: Path, source: str, resources: Sequence[Path] = ()) -> Optional[Path]:
    s = source
    if s.startswith("file://"):
        s = s[len("file://"):]
    elif s.startswith("file:"):
        s = s[len("file:"):]
    p = Path(s)
    if p.is_absolute():
        return p if p.is_file() else None
    direct = base / p
    if direct.is_file():
        return direct
    if not p.name:
        return None
    b = base / p.name
    if b.is_file():
        return b
    for r in resources:
        c = Path(r) / p.name
        if c.is_file():
            return c
    return None


def _num(file: str, element: str, a: str, s: str) -> float:
    v = parse_double(s)
    if v is None:
        raise CosimError(file, element, f"attribute {a}='{s}' is not a number")
    return v


def _value_kind_child(el) -> Tuple[Optional[str], Optional[str], Optional[str]]:
    """(the runner's value kind, the type element's local name, unit) of a Connector."""
    for c in children(el):
        n = local(c.tag)
        if n not in ("Real", "Integer", "Enumeration", "Boolean", "String", "Binary"):
            continue
        k = {"Real": REAL, "Integer": INTEGER, "Enumeration": INTEGER, "Boolean": BOOLEAN,
             "String": STRING}.get(n)
        return k, n, attr(c, "unit")
    return None, None, None


def _connectors(file: str, owner: str, el) -> List[Connector]:
    out = []
    if el is None:
        return out
    for c in children(el, "Connector"):
        name = attr(c, "name")
        if name is None:
            raise CosimError(file, f"{owner}/Connectors/Connector (line {c.sourceline})",
                             "attribute name is missing")
        k, type_name, unit = _value_kind_child(c)
        out.append(Connector(name, attr(c, "kind") or "input", k, unit, type_name))
    return out


def _parse_xml(file: str, data: bytes):
    """Strict XML; a document that is not well-formed is read in libxml2's recovery mode with
    a warning on stderr (the Rust master's reader is lenient too, e.g. about "--" inside
    comments), and rejected if even that finds no root element."""
    try:
        return etree.fromstring(data, parser=etree.XMLParser(remove_blank_text=False))
    except etree.XMLSyntaxError as e:
        try:
            root = etree.fromstring(data, parser=etree.XMLParser(recover=True))
        except etree.XMLSyntaxError:
            root = None
        if root is None:
            raise CosimError(file, "", f"malformed XML: {e}") from e
        print(f"maglev_cosim: warning: {file}: not well-formed XML ({e}); read in recovery mode",
              file=sys.stderr)
        return root


def _literal(file: str, element: str, p):
    for c in children(p):
        n = local(c.tag)
        if n not in ("Real", "Integer", "Enumeration", "Boolean", "String"):
            continue
        v = attr(c, "value")
        if v is None:
            raise CosimError(file, element, f"<{n}> has no value attribute")
        if n == "Real":
            return REAL, _num(file, element, "value", v), attr(c, "unit")
        if n in ("Integer", "Enumeration"):
            try:
                return INTEGER, int(v.strip()), attr(c, "unit")
            except ValueError:
                raise CosimError(file, element, f"value='{v}' is not an integer") from None
        if n == "Boolean":
            b = parse_bool(v)
            if b is None:
                raise CosimError(file, element, f"value='{v}' is not a boolean")
            return BOOLEAN, b, attr(c, "unit")
        return STRING, v, attr(c, "unit")
    return None


def parse_parameter_set(file: str, root) -> List[Tuple[str, str, object, Optional[str], int]]:
    """(name, kind, value, unit, line) of an ssv:ParameterSet element."""
    if local(root.tag) != "ParameterSet":
        raise CosimError(file, local(root.tag), "root element is not ssv:ParameterSet")
    out = []
    for ps in children(root, "Parameters"):
        for p in children(ps, "Parameter"):
            name = attr(p, "name")
            if name is None:
                raise CosimError(file, f"Parameter (line {p.sourceline})",
                                 "attribute name is missing")
            el = f"Parameter {name}"
            lit = _literal(file, el, p)
            if lit is None:
                raise CosimError(file, el,
                                 "has no ssv:Real, ssv:Integer, ssv:Boolean or ssv:String value")
            out.append((name, lit[0], lit[1], lit[2], p.sourceline))
    return out


def parse_ssv(file: str, data: bytes):
    return parse_parameter_set(file, _parse_xml(file, data))


_SSC_TYPE = {"Real": "Real", "Float64": "Real", "Float32": "Real", "Boolean": "Boolean",
             "String": "String", "Binary": "Binary", "Enumeration": "Integer"}
_KIND = {"input": "input", "output": "output", "parameter": "parameter",
         "structuralParameter": "parameter", "calculatedParameter": "calculatedParameter"}


def _ssc_type(var) -> Optional[str]:
    t = var.type
    if t in _SSC_TYPE:
        return _SSC_TYPE[t]
    return "Integer" if t.startswith(("Int", "UInt", "Integer")) else None


def _unit(var) -> Optional[str]:
    if getattr(var, "unit", None):
        return var.unit
    dt = getattr(var, "declaredType", None)
    return getattr(dt, "unit", None) if dt is not None else None


def check_connectors(d: SystemDescription) -> None:
    """Every declared Connector of every component agrees with its FMU: the variable exists,
    and kind, type and unit agree (the Rust master's rule, with its messages). A Connector
    without a type or unit takes the FMU's."""
    from fmpy import read_model_description
    for c in d.components:
        if not c.connectors or c.path is None:
            continue
        md = read_model_description(str(c.path), validate=False)
        variables = {v.name: v for v in md.modelVariables}
        seen = set()
        for k in c.connectors:
            el = f"Component {c.name}/Connector {k.name}"
            if k.name in seen:
                raise CosimError(d.file, el, "is declared twice")
            seen.add(k.name)
            v = variables.get(k.name)
            if v is None:
                raise CosimError(d.file, el, f"the component's FMU ({md.modelName}, {c.source}) "
                                             f"has no variable '{k.name}'")
            want = _KIND.get(v.causality)
            if want != k.kind:
                raise CosimError(d.file, el, f"kind '{k.kind}' disagrees with the FMU "
                                             f"({md.modelName}): the variable's causality is "
                                             f"{want or v.causality.lower()}")
            if k.type_name is not None:
                t = "Integer" if k.type_name == "Enumeration" else k.type_name
                if _ssc_type(v) != t:
                    raise CosimError(d.file, el, f"type ssc:{t} disagrees with the FMU "
                                                 f"({md.modelName}): the variable is {v.type}")
            if k.unit is not None and _unit(v) != k.unit:
                u = _unit(v)
                raise CosimError(d.file, el, f"unit '{k.unit}' disagrees with the FMU "
                                             f"({md.modelName}): " +
                                 (f"the variable's unit is '{u}'" if u else
                                  "the variable declares no unit"))


def load(path: Union[str, Path], resources: Sequence[Path] = ()) -> SystemDescription:
    """Loads an `.ssp` archive (unpacked into a temporary directory, removed by close()) or a
    bare `.ssd` file, its declared Connectors checked against the FMUs
    ([check_connectors])."""
    d = _load(Path(path), resources)
    try:
        check_connectors(d)
    except BaseException:
        d.close()
        raise
    return d


def _load(path: Path, resources: Sequence[Path]) -> SystemDescription:
    shown = str(path)
    if path.suffix.lower() == ".ssp":
        try:
            z = zipfile.ZipFile(path)
        except FileNotFoundError as e:
            raise CosimError(shown, "", f"cannot open: {e}") from e
        except zipfile.BadZipFile as e:
            raise CosimError(shown, "", f"not a zip archive: {e}") from e
        tmp = tempfile.mkdtemp(prefix="maglev-cosim-ssp-")
        try:
            with z:
                z.extractall(tmp)
            ssd = Path(tmp) / "SystemStructure.ssd"
            if not ssd.is_file():
                raise CosimError(shown, "SystemStructure.ssd", "missing from the archive")
            d = parse(f"{shown}/SystemStructure.ssd", ssd.read_bytes(), Path(tmp), resources,
                      shown_base=shown)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        d._tmp = tmp
        return d
    try:
        data = path.read_bytes()
    except OSError as e:
        raise CosimError(shown, "", f"cannot read: {e}") from e
    base = path.parent if str(path.parent) else Path(".")
    return parse(shown, data, base, resources)


def parse(file: str, data: bytes, base: Path, resources: Sequence[Path] = (),
          resolve: bool = True, shown_base: Optional[str] = None) -> SystemDescription:
    root = _parse_xml(file, data)
    if local(root.tag) != "SystemStructureDescription":
        raise CosimError(file, local(root.tag),
                         "root element is not ssd:SystemStructureDescription")
    sys_el = child(root, "System")
    if sys_el is None:
        raise CosimError(file, "SystemStructureDescription", "has no ssd:System")
    d = SystemDescription(file=file, name=attr(sys_el, "name") or "system", components=[],
                          connectors=_connectors(file, "System", child(sys_el, "Connectors")),
                          connections=[], parameters=[], start_time=None, stop_time=None,
                          base_dir=base, parameter_sources=[])
    de = child(root, "DefaultExperiment")
    if de is not None:
        if attr(de, "startTime") is not None:
            d.start_time = _num(file, "DefaultExperiment", "startTime", attr(de, "startTime"))
        if attr(de, "stopTime") is not None:
            d.stop_time = _num(file, "DefaultExperiment", "stopTime", attr(de, "stopTime"))
    comp_bindings = []
    els = child(sys_el, "Elements")
    if els is not None:
        for e in children(els):
            n = local(e.tag)
            if n == "System":
                raise CosimError(file, f"System {attr(e, 'name') or '?'} (line {e.sourceline})",
                                 "nested systems are not supported")
            if n == "SignalDictionaryReference":
                raise CosimError(file, f"SignalDictionaryReference (line {e.sourceline})",
                                 "signal dictionaries are not supported")
            if n != "Component":
                continue
            name = attr(e, "name")
            if name is None:
                raise CosimError(file, f"Component (line {e.sourceline})",
                                 "attribute name is missing")
            el = f"Component {name}"
            if d.component(name) is not None:
                raise CosimError(file, el, "a component of this name exists already")
            t = attr(e, "type")
            if t is not None and t != "application/x-fmu-sharedlibrary":
                raise CosimError(file, el, f"type '{t}' is not supported "
                                           "(only application/x-fmu-sharedlibrary)")
            if attr(e, "implementation") == "ModelExchange":
                raise CosimError(file, el, "implementation ModelExchange is not supported "
                                           "(Co-Simulation only)")
            source = attr(e, "source")
            if source is None:
                raise CosimError(file, el, "attribute source is missing")
            p = None
            if resolve:
                p = resolve_source(base, source, resources)
                if p is None:
                    looked = str(base) + "".join(f", {r}" for r in resources)
                    raise CosimError(file, f"{el}@source", f"'{source}' not found (looked in {looked})")
            step = None
            for anns in children(e, "Annotations"):
                for a in children(anns, "Annotation"):
                    if attr(a, "type") == "cosim":
                        cs = child(a, "CommunicationStep")
                        if cs is not None and attr(cs, "value") is not None:
                            step = _num(file, el, "CommunicationStep@value", attr(cs, "value"))
            d.components.append(Component(name, source, p,
                                          _connectors(file, el, child(e, "Connectors")),
                                          step, e.sourceline or 0))
            pb = child(e, "ParameterBindings")
            if pb is not None:
                comp_bindings.append((name, pb))
    cs = child(sys_el, "Connections")
    if cs is not None:
        for c in children(cs, "Connection"):
            def need(a):
                v = attr(c, a)
                if v is None:
                    raise CosimError(file, f"Connection (line {c.sourceline})",
                                     f"attribute {a} is missing")
                return v
            d.connections.append(Connection(attr(c, "startElement"), need("startConnector"),
                                            attr(c, "endElement"), need("endConnector"),
                                            c.sourceline or 0,
                                            parse_bool(attr(c, "suppressUnitConversion") or "")
                                            or False))
    pb = child(sys_el, "ParameterBindings")
    if pb is not None:
        _bindings(d, file, None, pb, base, resources, resolve, shown_base)
    for comp, pb in comp_bindings:
        _bindings(d, file, comp, pb, base, resources, resolve, shown_base)
    return d


def _bindings(d: SystemDescription, file: str, component: Optional[str], pb, base: Path,
              resources, resolve: bool, shown_base: Optional[str] = None):
    for b in children(pb, "ParameterBinding"):
        src = attr(b, "source")
        el = (f"Component {component}/" if component else "") + "ParameterBinding" + \
             (f" {src}" if src else "") + f" (line {b.sourceline})"
        prefix = attr(b, "prefix") or ""
        t = attr(b, "type")
        if t is not None and t != "application/x-ssp-parameter-set":
            raise CosimError(file, el, f"parameter source type '{t}' is not supported")
        if src is not None:
            if not resolve:
                continue
            p = resolve_source(base, src, resources)
            if p is None:
                raise CosimError(file, el, f"parameter source '{src}' not found")
            # A member of an archive is named X.ssp/member, never by the unpacked folder.
            origin = (f"{shown_base}/{p.relative_to(base).as_posix()}"
                      if shown_base and p.is_relative_to(base) else str(p))
            try:
                data = p.read_bytes()
            except OSError as e:
                raise CosimError(origin, "", f"cannot read: {e}") from e
            d.parameter_sources.append((src, p))
            pset = parse_ssv(origin, data)
        else:
            pv = child(b, "ParameterValues")
            if pv is None:
                raise CosimError(file, el, "has neither a source nor inline ssd:ParameterValues")
            ps = child(pv, "ParameterSet")
            if ps is None:
                raise CosimError(file, el, "ParameterValues holds no ssv:ParameterSet")
            origin = file
            pset = parse_parameter_set(file, ps)
        for name, kind, value, unit, line in pset:
            full = prefix + name
            if component is not None:
                comp, var = component, full
            else:
                if "." not in full:
                    raise CosimError(origin, f"Parameter {name} (line {line})",
                                     "a system-level binding needs names of the form "
                                     "component.variable")
                comp, var = full.split(".", 1)
            d.parameters.append(ParameterValue(comp, var, kind, value, unit,
                                               f"{origin}: Parameter {name}",
                                               component is not None))
