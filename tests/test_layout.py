"""The package's layers (ARCHITECTURE.md), checked from its own import statements (ast; nothing run).

core < meshes < kernels < results < multibody: a module imports only modules of its own layer or
of the layers below; exudyn is imported in the multibody layer alone; no import circle between
modules; no module imports another module's underscored names; no module over 500 lines, no class over 300."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "exudyn_ancf_tri"
LAYERS = ("core", "meshes", "kernels", "results", "multibody")
MAX_LINES = 500
MAX_CLASS_LINES = 300


def _modules() -> dict:
    out = {}
    for f in PKG.rglob("*.py"):
        rel = f.relative_to(PKG.parent).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        out[".".join(parts)] = f
    return out


MODULES = _modules()


def _imports(name: str, f: Path):
    """(imported module, imported names or None) of every import statement in module ``name``."""
    base = name if f.name == "__init__.py" else name.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(f.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                parts = base.split(".")[: len(base.split(".")) - node.level + 1]
                mod = ".".join(parts + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            yield mod, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, None


def _layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "exudyn_ancf_tri" and parts[1] in LAYERS else None


def _graph() -> dict:
    """module -> package modules it imports (a name imported from a package that is a submodule
    counts as that submodule); faces (__init__.py) are left out, as they only re-export."""
    faces = {n for n, f in MODULES.items() if f.name == "__init__.py"}
    g = {}
    for n, f in MODULES.items():
        if n in faces:
            continue
        deps = set()
        for mod, names in _imports(n, f):
            for a in names or [None]:
                full = f"{mod}.{a}" if a else mod
                deps.add(full if full in MODULES else mod)
        g[n] = {d for d in deps if d in MODULES and d != n and d not in faces}
    return g


def test_every_module_sits_in_a_layer():
    stray = [n for n in MODULES if n != "exudyn_ancf_tri" and _layer(n) is None]
    assert not stray, f"modules outside the layer folders {LAYERS}: {stray}"


def test_a_layer_imports_only_itself_and_the_layers_below():
    bad = []
    for n, f in MODULES.items():
        if n == "exudyn_ancf_tri":
            continue
        mine = LAYERS.index(_layer(n))
        for mod, _ in _imports(n, f):
            other = _layer(mod)
            if other is not None and LAYERS.index(other) > mine:
                bad.append(f"{n} imports {mod}")
    assert not bad, "imports against the layer order " + " < ".join(LAYERS) + ":\n" + "\n".join(bad)


def test_exudyn_is_imported_in_the_multibody_layer_only():
    bad = [f"{n} imports {mod}" for n, f in MODULES.items() if _layer(n) != "multibody"
           for mod, _ in _imports(n, f) if mod == "exudyn" or mod.startswith("exudyn.")]
    assert not bad, "\n".join(bad)


def test_no_import_circle_between_modules():
    g = _graph()
    index, low, stack, on, circles, counter = {}, {}, [], set(), [], [0]

    def visit(v):                                              # Tarjan's strongly connected components
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in g:
        if v not in index:
            visit(v)
    assert not circles, "import circles: " + "; ".join(" <-> ".join(c) for c in circles)


def test_no_module_imports_another_modules_private_names():
    bad = [f"{n}: from {mod} import {a}" for n, f in MODULES.items()
           for mod, names in _imports(n, f) if mod.startswith("exudyn_ancf_tri")
           for a in names or () if a.startswith("_") and not a.startswith("__")]
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_module_is_small(name):
    n = sum(1 for _ in MODULES[name].open())
    assert n <= MAX_LINES, f"{MODULES[name]} has {n} lines (> {MAX_LINES}): split it by concern"


@pytest.mark.parametrize("name", sorted(MODULES))
def test_classes_are_small(name):
    big = [(node.name, node.end_lineno - node.lineno + 1) for node in ast.walk(ast.parse(MODULES[name].read_text()))
           if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > MAX_CLASS_LINES]
    assert not big, f"{MODULES[name]}: classes over {MAX_CLASS_LINES} lines {big}: split them by concern"


def test_one_import_for_a_model_without_exudyn_until_it_is_used():
    """``import exudyn_ancf_tri`` and the kernels import no exudyn; every name of ``__all__``
    resolves (the Exudyn-side ones on first use)."""
    script = ("import sys\n"
              "import exudyn_ancf_tri as e\n"
              "e.MeshKernels(e.plate('FNMC', 1.0, 1.0, 0.1, nm=1), e.SaintVenantKirchhoff(2.1e6, 0.27, 7860))\n"
              "assert 'exudyn' not in sys.modules, 'exudyn imported by the core / kernels'\n"
              "missing = [n for n in e.__all__ if getattr(e, n, None) is None]\n"
              "assert not missing, missing\n"
              "assert 'exudyn' in sys.modules\n"
              "from exudyn_ancf_tri import add_plate, PlateBody\n"
              "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=PKG.parent)
    assert out.returncode == 0, out.stderr


def _resolves(dotted: str) -> bool:
    import importlib
    parts = dotted.split(".")
    obj = importlib.import_module(parts[0])
    for i, a in enumerate(parts[1:], start=1):
        if hasattr(obj, a):
            obj = getattr(obj, a)
            continue
        try:
            obj = importlib.import_module(".".join(parts[:i + 1]))
        except ImportError:
            return False
    return True


def test_dotted_references_in_the_docs_resolve():
    """Every ``exudyn_ancf_tri.x.y`` named in the package's docstrings, README.md and ARCHITECTURE.md
    exists (a module moved or renamed leaves no dangling pointer behind)."""
    import re
    pattern = re.compile(r"\bexudyn_ancf_tri(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
    files = list(PKG.rglob("*.py")) + [PKG.parent / "README.md", PKG.parent / "ARCHITECTURE.md"]
    bad = sorted({(m.group(0), f.name) for f in files for m in pattern.finditer(f.read_text())
                  if not m.group(0).endswith(".py") and not _resolves(m.group(0))})
    assert not bad, bad


def test_no_module_reads_private_attributes_defined_elsewhere():
    """``other._x`` (not self / cls) is read only in the module that defines ``_x`` (assigns it or
    defines a method of that name): the compiled plans and the results read the kernels' public
    surface (law, csr_pattern, element_vectors, ...), not their private tables."""
    bad = []
    for n, f in MODULES.items():
        tree = ast.parse(f.read_text())
        own = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                own.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                own.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                own.add(node.id)
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Load) and node.attr.startswith("_")
                    and not node.attr.startswith("__") and node.attr not in own
                    and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"))
                    and not (isinstance(node.value, ast.Call) and getattr(node.value.func, "id", "") == "super")):
                bad.append(f"{n}:{node.lineno}: .{node.attr}")
    assert not bad, "\n".join(bad)
