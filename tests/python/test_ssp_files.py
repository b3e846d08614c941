"""The SSP files are valid SSP 1.0 for other tools too: well-formed XML that passes the SSP
schemas shipped with fmpy (fmpy.ssp.ssd.validate_tree), and fmpy's own SSP reader loads the
packed archives."""

import zipfile

import pytest
from lxml import etree

import oscssp
from conftest import EXAMPLES, VERSIONS, example_names, require_ssp

SSD = sorted(EXAMPLES.glob("*.ssd")) if EXAMPLES.is_dir() else []
SSV = sorted(EXAMPLES.glob("*.ssv")) if EXAMPLES.is_dir() else []


def schema_check(data: bytes, schema: str, what: str):
    from fmpy.ssp.ssd import validate_tree
    problem = None
    try:
        validate_tree(etree.fromstring(data), schema)
    except etree.XMLSyntaxError as e:
        problem = f"{what} is not well-formed XML: {e}"
    except Exception as e:  # noqa: BLE001
        problem = f"{what}: {e}"
    if problem:
        pytest.fail(problem, pytrace=False)


@pytest.mark.parametrize("path", SSD + SSV or [None], ids=lambda p: p.name if p else "none")
def test_example_file_is_valid_ssp(path):
    if path is None:
        pytest.skip("no examples/*.ssd yet")
    schema = ("SystemStructureDescription.xsd" if path.suffix == ".ssd"
              else "SystemStructureParameterValues.xsd")
    schema_check(path.read_bytes(), schema, str(path))


@pytest.mark.parametrize("name", example_names() or [None])
def test_fmpy_reads_the_packed_example(name):
    if name is None:
        pytest.skip("no example systems yet")
    from fmpy.ssp.ssd import read_ssd, read_ssv
    for v in VERSIONS:
        p = require_ssp(v, name)
        d, problem = None, None
        try:
            d = read_ssd(str(p), validate=True)
        except Exception as e:  # noqa: BLE001
            problem = f"fmpy.ssp.ssd.read_ssd({p}): {e}"
        if problem:
            pytest.fail(problem, pytrace=False)
        assert d.system.elements, f"{p}: no components"
        with zipfile.ZipFile(p) as z:
            names = z.namelist()
            for c in d.system.elements:
                assert c.source in names, f"{p}: {c.source} is not in the archive"
            for n in names:
                if n.endswith(".ssv"):
                    read_ssv(str(p), n, validate=True)


@pytest.mark.parametrize("text", [oscssp.coupled_ssd(), oscssp.chain_ssd(), oscssp.chain_ssd(("o3", "o2", "o1"))],
                         ids=["coupled", "chain", "chain-reversed"])
def test_the_suites_own_systems_are_valid_ssp(text):
    schema_check(text.encode(), "SystemStructureDescription.xsd", "test system")


def _parameter_sets(z: zipfile.ZipFile, ssd_root):
    """(component, ParameterSet element, where) of every binding in a packed SSD."""
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    out = []
    for comp in ssd_root.iterfind(".//ssd:Component", ns):
        bindings = comp.findall("ssd:ParameterBindings/ssd:ParameterBinding", ns)
        for b in bindings:
            src = b.get("source")
            if src is not None:
                assert src.startswith("resources/") and src in z.namelist(), \
                    f"{src}: a parameter source lives in the archive's resources/"
                out.append((comp, etree.fromstring(z.read(src)), src))
            else:
                for ps in b.iterfind("ssd:ParameterValues/ssv:ParameterSet", ns):
                    out.append((comp, ps, "inline"))
    return out


@pytest.mark.parametrize("name", example_names() or [None])
def test_each_component_has_one_parameter_set_named_after_the_system(name, tmp_path):
    """Ecos applies the sets whose name init(parameter_set=...) gives and keeps one set per name
    and component; engines differ on names a component lacks. So: one set per component, named
    after the system, holding only parameters of that component's FMU."""
    if name is None:
        pytest.skip("no example systems yet")
    from fmpy import read_model_description
    for v in VERSIONS:
        p = require_ssp(v, name)
        with zipfile.ZipFile(p) as z:
            root = etree.fromstring(z.read("SystemStructure.ssd"))
            system = root.find("{*}System").get("name")
            sets = _parameter_sets(z, root)
            assert sets, f"{p}: no parameter sets"
            seen = {}
            for comp, ps, where in sets:
                cname = comp.get("name")
                assert ps.get("name") == system, \
                    f"{p}: {cname}'s set ({where}) is named {ps.get('name')!r}, not {system!r}"
                assert cname not in seen, \
                    f"{p}: {cname} has two parameter sets ({seen[cname]} and {where})"
                seen[cname] = where
                with z.open(comp.get("source")) as f:
                    data = f.read()
                tmp = tmp_path / f"{v}-{cname}.fmu"
                tmp.write_bytes(data)
                names = {mv.name for mv in read_model_description(str(tmp)).modelVariables
                         if mv.causality in ("parameter", "structuralParameter")}
                lacking = [q.get("name") for q in ps.iterfind("{*}Parameters/{*}Parameter")
                           if q.get("name") not in names]
                assert not lacking, f"{p}: {cname} ({where}) lacks parameters {lacking}"


@pytest.mark.parametrize("edit,message", [
    (('<ssd:Connector name="base_x" kind="input"><ssc:Real unit="m"/>',
      '<ssd:Connector name="base_x" kind="input"><ssc:Real unit="mm"/>'),
     "Component plant/Connector base_x: unit 'mm' disagrees with the FMU (StewartPlatform): "
     "the variable's unit is 'm'"),
    (('<ssd:Connector name="payload_x" kind="output">', '<ssd:Connector name="payload_x" kind="input">'),
     "Component plant/Connector payload_x: kind 'input' disagrees with the FMU (StewartPlatform): "
     "the variable's causality is output"),
    (('<ssd:Connector name="base_x" kind="input">', '<ssd:Connector name="base_q" kind="input">'),
     "Component plant/Connector base_q: the component's FMU (StewartPlatform, "
     "resources/StewartPlatform.fmu) has no variable 'base_q'"),
], ids=["unit", "kind", "missing"])
def test_python_loader_refuses_connectors_that_disagree_with_the_fmu(edit, message, tmp_path):
    """maglev_cosim reads Connectors by the Rust master's rule (tools/cosim: same messages)."""
    from maglev_cosim import ssp as sspmod
    from maglev_cosim.fmu import CosimError
    src = require_ssp("fmi2", "paper_ladrc")
    bad = tmp_path / "bad.ssp"
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(bad, "w") as zo:
        for n in zi.namelist():
            data = zi.read(n)
            if n == "SystemStructure.ssd":
                text = data.decode()
                assert edit[0] in text
                data = text.replace(edit[0], edit[1], 1).encode()
            zo.writestr(n, data)
    with pytest.raises(CosimError) as e:
        sspmod.load(bad)
    assert message in str(e.value), str(e.value)
    assert str(e.value).startswith(f"{bad}/SystemStructure.ssd: ")


def test_python_loader_names_archive_members_not_the_unpacked_folder():
    from maglev_cosim import ssp as sspmod
    p = require_ssp("fmi2", "paper_ladrc")
    d = sspmod.load(p)
    try:
        origins = {q.origin.split(": Parameter")[0] for q in d.parameters}
    finally:
        d.close()
    assert f"{p}/resources/paper_ladrc_plant.ssv" in origins, origins
    assert all(o.startswith(str(p)) for o in origins), origins
