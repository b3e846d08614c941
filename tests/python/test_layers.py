"""Layers import downward only: no import circle among the modules of any Rust crate of the
workspace, nor among the modules of the ``maglev_cosim`` package (issue 27). A circle means
a shared piece belongs one layer down. Comments are ignored; a reference in code
(``crate::x``, ``super::x``, ``from .x import``, ``import maglev_cosim.x``, also inside
functions) is an edge."""

import pathlib
import re

ROOT = pathlib.Path(__import__('os').environ.get('LAYERS_ROOT') or pathlib.Path(__file__).resolve().parents[2])


def _cycles(graph):
    state, stack, found = {}, [], []

    def visit(u):
        state[u] = 1
        stack.append(u)
        for v in sorted(graph.get(u, ())):
            if state.get(v) == 1:
                found.append(stack[stack.index(v):] + [v])
            elif v not in state:
                visit(v)
        stack.pop()
        state[u] = 2

    for u in sorted(graph):
        if u not in state:
            visit(u)
    return found


def _rust_modules(src):
    mods = {}
    for path in src.rglob("*.rs"):
        name = "::".join(path.relative_to(src).with_suffix("").parts)
        name = name.removesuffix("::mod")
        if name not in ("lib", "main") and not name.startswith("bin"):
            mods[name] = path
    return mods


def _rust_graph(src):
    mods = _rust_modules(src)
    graph = {}
    for me, path in mods.items():
        text = re.sub(r"//[^\n]*", "", path.read_text())
        edges = set()
        for m in re.finditer(r"\bcrate::([a-z_0-9]+)(?:::([a-z_0-9]+))?", text):
            sub = f"{m[1]}::{m[2]}" if m[2] else None
            target = sub if sub in mods else m[1]
            if target in mods and target != me and not me.startswith(target + "::"):
                edges.add(target)
        if "::" in me:
            parent = me.rsplit("::", 1)[0]
            for m in re.finditer(r"\bsuper::([a-z_0-9]+)", text):
                target = f"{parent}::{m[1]}"
                if target in mods and target != me:
                    edges.add(target)
        graph[me] = edges
    return graph


def _crates():
    for toml in sorted(ROOT.glob("**/Cargo.toml")):
        rel = toml.relative_to(ROOT).parts
        if rel[0] in ("target", "fuzz") or ".venv" in rel:
            continue
        src = toml.parent / "src"
        if src.is_dir():
            yield src


def test_no_rust_crate_has_an_import_circle():
    crates = list(_crates())
    assert len(crates) >= 15, crates
    circles = {str(s.relative_to(ROOT)): c for s in crates if (c := _cycles(_rust_graph(s)))}
    assert not circles, circles


def _python_graph(pkg):
    mods = {
        ".".join(p.relative_to(pkg).with_suffix("").parts).removesuffix(".__init__"): p
        for p in pkg.rglob("*.py")
    }
    graph = {}
    for me, path in mods.items():
        text = re.sub(r"#[^\n]*", "", path.read_text())
        here = me.rsplit(".", 1)[0] if "." in me and path.name != "__init__.py" else ""
        if path.name == "__init__.py":
            here = me if me != "__init__" else ""
        edges = set()
        for m in re.finditer(r"^\s*from\s+(\.+)([\w.]*)\s+import\s+([\w, ()\n]+)", text, re.M):
            base = here.split(".") if here else []
            base = base[: len(base) - (len(m[1]) - 1)] if len(m[1]) > 1 else base
            head = ".".join(base + ([m[2]] if m[2] else []))
            names = [n.split(" as ")[0].strip() for n in m[3].replace("(", "").replace(")", "").split(",")]
            for n in names:
                full = f"{head}.{n}" if head else n
                edges.add(full if full in mods else head)
        for m in re.finditer(r"\bmaglev_cosim\.([\w.]+)", text):
            parts = m[1].split(".")
            for k in range(len(parts), 0, -1):
                if ".".join(parts[:k]) in mods:
                    edges.add(".".join(parts[:k]))
                    break
        graph[me] = {e for e in edges if e in mods and e != me and e != "__init__"}
    return graph


def test_maglev_cosim_has_no_import_circle():
    graph = _python_graph(ROOT / "tools/python/src/maglev_cosim")
    assert len(graph) >= 15
    assert not _cycles(graph), _cycles(graph)


def test_the_checks_see_a_circle(tmp_path):
    """The checkers can fail: a two-module circle is found in both languages."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "a.rs").write_text("use crate::b::B;\n")
    (src / "b.rs").write_text("// crate::a in a comment is no edge\nfn f() { crate::a::g() }\n")
    assert _cycles(_rust_graph(src)) == [["a", "b", "a"]]
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "x.py").write_text("from .y import f\n")
    (pkg / "y.py").write_text("def f():\n    from .x import g\n")
    assert _cycles(_python_graph(pkg)) == [["x", "y", "x"]]
