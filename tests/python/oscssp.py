"""Oscillator-only SSP systems written by the tests (so the runner is tested on its own)."""

from pathlib import Path

from conftest import oscillator, pack_ssp, require_fmu

HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    version="1.0" name="{name}">
  <ssd:System name="{name}">
    <ssd:Elements>
"""
TAIL = """  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop}"/>
</ssd:SystemStructureDescription>
"""


def component(name, connectors=(), params=None, extra=""):
    """connectors: (name, kind, unit or None); params: {name: value} as inline ssv:Real."""
    s = f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="resources/Oscillator.fmu">\n'
    if connectors:
        s += "        <ssd:Connectors>\n"
        for n, kind, unit in connectors:
            u = f' unit="{unit}"' if unit else ""
            s += f'          <ssd:Connector name="{n}" kind="{kind}"><ssc:Real{u}/></ssd:Connector>\n'
        s += "        </ssd:Connectors>\n"
    if params:
        s += ("        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n"
              f'          <ssv:ParameterSet version="1.0" name="{name}-parameters"><ssv:Parameters>\n')
        for k, v in params.items():
            s += f'            <ssv:Parameter name="{k}"><ssv:Real value="{v!r}"/></ssv:Parameter>\n'
        s += ("          </ssv:Parameters></ssv:ParameterSet>\n"
              "        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n")
    s += extra
    s += "      </ssd:Component>\n"
    return s


def ssd(name, components, connections, stop=1.0, system_extra=""):
    s = HEAD.format(name=name) + "".join(components) + "    </ssd:Elements>\n"
    s += "    <ssd:Connections>\n"
    for a, o, b, i, *raw in connections:
        flag = ' suppressUnitConversion="true"' if raw and raw[0] else ""
        s += (f'      <ssd:Connection startElement="{a}" startConnector="{o}" '
              f'endElement="{b}" endConnector="{i}"{flag}/>\n')
    s += "    </ssd:Connections>\n" + system_extra
    return s + TAIL.format(stop=stop)


def coupled_ssd(stop=1.0):
    """Two Oscillators: driver.x drives driven.F (a coupling gain of 1 N/m: the connection
    passes the value from m to N as it is, suppressUnitConversion)."""
    return ssd("coupled", [
        component("driver", [("x", "output", "m")]),
        component("driven", [("F", "input", "N")], params=dict(x0=0.0, c=1.5)),
    ], [("driver", "x", "driven", "F", True)], stop)


def chain_ssd(order=("o1", "o2", "o3"), stop=0.5):
    """o1.a -> o2.F -> (feedthrough) o2.a -> o3.F: an order that matters (direct feedthrough),
    the components listed in `order` in the SSD."""
    comps = {
        "o1": component("o1", [("a", "output", None)]),
        "o2": component("o2", [("F", "input", "N"), ("a", "output", None)], params=dict(x0=0.5)),
        "o3": component("o3", [("F", "input", "N")], params=dict(x0=-0.2, k=20.0)),
    }
    return ssd("chain", [comps[c] for c in order],
               [("o1", "a", "o2", "F", True), ("o2", "a", "o3", "F", True)], stop)


def write_ssp(text, version, out: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    return pack_ssp(text, {"resources/Oscillator.fmu": require_fmu(oscillator(version))}, out)


def ssp_pair(text, tmp_path, name):
    """target/ssp-like layout: <tmp>/ssp/fmi2/<name>.ssp and fmi3/<name>.ssp."""
    return {v: write_ssp(text, v, tmp_path / "ssp" / v / f"{name}.ssp") for v in ("fmi2", "fmi3")}
