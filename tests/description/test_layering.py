"""The description layer's import rules, read from the source with ``ast`` (nothing is imported):
from ikgen a description module uses only ``ikgen.errors``, ``ikgen._text`` and
``ikgen.description.*``, never a private (underscore) name of another module, and the layer's
modules import one another without a cycle."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tests.helpers import ROOT

LAYER = Path(ROOT) / "ikgen" / "description"
ALLOWED = ("ikgen.errors", "ikgen._text")
MAX_LINES = 400


def _resolve(node, module):
    """Absolute module name of an ImportFrom (relative imports resolved against ``module``)."""
    if not node.level:
        return node.module or ""
    package = module.rsplit(".", node.level)[0]
    return f"{package}.{node.module}" if node.module else package


def _allowed(target):
    return (not (target == "ikgen" or target.startswith("ikgen."))
            or target in ALLOWED or target == "ikgen.description" or target.startswith("ikgen.description."))


def import_problems(source: str, module: str) -> list[str]:
    """Every break of the layer's import rules in ``source``, the text of module ``module``."""
    problems = []
    module_aliases = set()  # local names bound to another ikgen module
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if not _allowed(alias.name):
                    problems.append(f"line {node.lineno}: import {alias.name}")
                if alias.name.startswith("ikgen") and alias.name != module:
                    module_aliases.add(alias.asname or alias.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(node, module)
            for alias in node.names:
                # 'from ikgen import errors' and 'from ikgen.description import expr' name modules
                full = f"{target}.{alias.name}" if target in ("ikgen", "ikgen.description") else target
                if not _allowed(full):
                    problems.append(f"line {node.lineno}: from {target} import {alias.name}")
                elif alias.name.startswith("_") and full != module and target.startswith("ikgen"):
                    problems.append(f"line {node.lineno}: private name {alias.name} from {target}")
                if target in ("ikgen", "ikgen.description"):
                    module_aliases.add(alias.asname or alias.name)
    for node in ast.walk(ast.parse(source)):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and node.value.id in module_aliases and node.attr.startswith("_")
                and not node.attr.startswith("__")):
            problems.append(f"line {node.lineno}: private name {node.value.id}.{node.attr}")
    return problems


def layer_imports(source: str, module: str) -> set[str]:
    """The ikgen.description modules that ``source`` (module ``module``) imports."""
    out = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("ikgen.description.")}
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(node, module)
            if target == "ikgen.description":
                out |= {f"{target}.{a.name}" for a in node.names}
            elif target.startswith("ikgen.description."):
                out.add(target)
    return out - {module}


def cycle(graph: dict) -> list:
    """One import cycle of ``graph`` ({module: imported modules}) as a list of modules, or []."""
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for other in sorted(graph.get(node, ())):
            if state.get(other) == "open":
                return stack[stack.index(other):] + [other]
            if other not in state:
                found = visit(other)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return []

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return []


def _modules():
    return sorted(LAYER.glob("*.py"))


def _name(path):
    return "ikgen.description" if path.stem == "__init__" else f"ikgen.description.{path.stem}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: p.name)
def test_module_imports_only_the_bottom_and_its_own_layer(path):
    assert import_problems(path.read_text(encoding="utf-8"), _name(path)) == []


@pytest.mark.parametrize("path", _modules(), ids=lambda p: p.name)
def test_module_stays_short(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= MAX_LINES


@pytest.mark.parametrize("source, expected", [
    ("from ikgen.api import read_spec", "from ikgen.api import read_spec"),
    ("import ikgen.codegen.render", "import ikgen.codegen.render"),
    ("from ikgen import cli", "from ikgen import cli"),
    ("def f():\n    from ikgen.runtime import loop\n", "from ikgen.runtime import loop"),
    ("from ..symbolic import model", "from ikgen.symbolic import model"),
    ("from ikgen.description.safe_yaml import _convert", "private name _convert from ikgen.description.safe_yaml"),
    ("from .safe_yaml import _tag", "private name _tag from ikgen.description.safe_yaml"),
    ("from ikgen.description import expr\nexpr._walk(1)", "private name expr._walk"),
    ("import ikgen.description.expr as e\ne._snippet(1)", "private name e._snippet"),
])
def test_the_check_catches_each_kind_of_break(source, expected):
    problems = import_problems(source, "ikgen.description.read")
    assert len(problems) == 1 and problems[0].endswith(expected), problems


def test_the_check_accepts_the_allowed_imports():
    source = ("import math\nimport yaml\nfrom ikgen._text import clip\nfrom ikgen.errors import DescriptionError\n"
              "from ikgen import errors\nfrom ikgen.description import expr as expr_mod\n"
              "from ikgen.description.spec import RobotSpec\nfrom .rules import MAX_NAME\n"
              "expr_mod.evaluate('1')\nexpr_mod.__name__\n")
    assert import_problems(source, "ikgen.description.read") == []


def test_layer_has_no_import_cycle():
    graph = {_name(p): layer_imports(p.read_text(encoding="utf-8"), _name(p)) for p in _modules()}
    assert cycle(graph) == []


def test_the_cycle_check_finds_a_cycle():
    graph = {"a": layer_imports("from ikgen.description import b", "a"),
             "ikgen.description.b": layer_imports("from .c import x", "ikgen.description.b"),
             "ikgen.description.c": layer_imports("import ikgen.description.b", "ikgen.description.c")}
    assert cycle(graph) == ["ikgen.description.b", "ikgen.description.c", "ikgen.description.b"]
