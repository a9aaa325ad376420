"""The package's structure: imports flow one way, modules stay small, the docs name real files.

Imports are read from the source (``ast``), so a lazy import inside a function counts
as much as one at the top of a module; imports under ``if TYPE_CHECKING:`` do not,
since they never run.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / "mosaic_spec"

# The data flow, upstream first. A module may import its own layer and the layers
# before it, never one after it. Shared value types (errors, reasons, state,
# trajectory, geometry, verification), the cache folder and the registry come first: skills and
# planners register into the registry, which imports them only by name when asked.
# `results` (the planner boundary's values) sits below skills and planners; `sdk` (the
# face for skill authors) below the built-in skills and the learning pipelines, which
# share a layer: the push skill loads its controllers from `learning`, whose pipeline
# drives the skill's executor. `_api` (the Python API that the package's top exports) joins
# the runtime, the bench and the viewers, and the command line is a shell over it.
LAYERS = [
    {"_lazy", "errors", "reasons", "geometry", "state", "trajectory", "verification",
     "registry", "profiling", "deadline", "cache"},
    {"spec"},
    {"results"},
    {"scene"},
    {"sim"},
    {"motion"},
    {"sdk"},
    {"skills", "learning"},
    {"planners"},
    {"validation", "runtime", "scaffold"},
    {"bench", "viz"},
    {"_api"},
    {"cli"},
]
MAX_MODULE_LINES = 450


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(REPO).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST) -> Iterator[str]:
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.If) and _is_type_checking(node):
            yield from (name for child in node.orelse for name in _imports(child))
            continue
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
            yield from (f"{node.module}.{alias.name}" for alias in node.names)
        yield from _imports(node)


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        targets = set()
        for imported in _imports(ast.parse(path.read_text(encoding="utf-8"))):
            if imported in modules and imported != name:
                targets.add(imported)
        graph[name] = targets
    return graph


def _layer(module: str) -> int:
    top = module.split(".")[1] if "." in module else ""
    for index, layer in enumerate(LAYERS):
        if top in layer:
            return index
    raise AssertionError(f"{module} is in no layer of tests/test_structure.py")


def test_imports_never_flow_upstream():
    upward = [f"{source} -> {target}" for source, targets in _graph().items()
              if source != "mosaic_spec" for target in targets
              if target != "mosaic_spec" and _layer(target) > _layer(source)]
    assert not upward, "imports against the data flow:\n" + "\n".join(sorted(upward))


def test_the_package_has_no_import_cycle():
    graph = _graph()
    # A package imports its own modules (its __init__ re-exports them); such edges are
    # not cycles of meaning, so an __init__ counts only for the modules outside it.
    def edges(source: str) -> set[str]:
        return {t for t in graph[source] if not t.startswith(source + ".")}

    state: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for target in sorted(edges(node)):
            if state.get(target) == 1:
                cycles.append([*stack[stack.index(target):], target])
            elif target not in state:
                visit(target)
        stack.pop()
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module)
    assert not cycles, "import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)


@pytest.mark.parametrize("module", sorted(_modules()))
def test_modules_stay_small(module):
    lines = len(_modules()[module].read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_MODULE_LINES, f"{module} has {lines} lines"


def test_every_subpackage_declares_its_public_names():
    missing = [str(init.relative_to(REPO)) for init in PACKAGE.rglob("__init__.py")
               if "__all__" not in init.read_text(encoding="utf-8")
               and init.parent != PACKAGE]
    assert not missing, f"no __all__ in {missing}"


def test_architecture_doc_names_only_modules_that_exist():
    text = (REPO / "docs" / "architecture.md").read_text(encoding="utf-8")
    named = set(re.findall(r"`(mosaic_spec/[\w/]+(?:\.py)?)`", text))
    named |= {f"mosaic_spec/{m}" for m in re.findall(r"`((?:spec|scene|sim|motion|skills|"
                                                     r"planners|runtime|bench|viz|cli)/"
                                                     r"[\w/]+\.py)`", text)}
    assert len(named) >= 20, f"docs/architecture.md names too few modules: {sorted(named)}"
    missing = [n for n in sorted(named) if not (REPO / n).exists()]
    assert not missing, f"docs/architecture.md names modules that do not exist: {missing}"


def _imported_by(module_path: Path) -> set[str]:
    return set(_imports(ast.parse(module_path.read_text(encoding="utf-8"))))


def test_no_file_of_the_learning_pipeline_is_under_skills():
    # The learning pipeline is what imports torch or the expert's QP solver, and what
    # makes or reads demonstrations; a skill loads a trained controller from `learning`.
    heavy = ("torch", "cvxpy")
    offenders = [str(path.relative_to(REPO)) for path in sorted((PACKAGE / "skills").rglob("*.py"))
                 if any(name.split(".")[0] in heavy for name in _imported_by(path))]
    assert not offenders, f"learning code under mosaic_spec/skills/: {offenders}"
    pipeline = {p.stem for p in (PACKAGE / "learning" / "push").glob("*.py")}
    assert {"dataset", "expert", "train", "evaluate", "policy"} <= pipeline


def test_torch_is_imported_only_by_the_learning_pipeline():
    users = [str(path.relative_to(REPO)) for path in sorted(PACKAGE.rglob("*.py"))
             if any(name.split(".")[0] == "torch" for name in _imported_by(path))]
    assert users and all(u.startswith("mosaic_spec/learning/") for u in users), users


def test_the_builtin_skills_import_mosaic_spec_through_the_face_and_their_own_helpers():
    # A built-in may use its own package (helpers, declarations) and the face; the value
    # modules below everything (geometry, errors) are allowed too. Drake-level modules
    # (sim, motion, scene) are reached through the face's services only.
    forbidden = ("mosaic_spec.sim", "mosaic_spec.motion", "mosaic_spec.scene",
                 "mosaic_spec.results", "mosaic_spec.skills.base")
    offenders = sorted(f"{path.relative_to(REPO)}: {name}"
                       for path in sorted((PACKAGE / "skills").rglob("*.py"))
                       for name in _imported_by(path) if name.startswith(forbidden))
    assert not offenders, "\n".join(offenders)


EXAMPLES = REPO / "examples"


def _example_sources() -> list[Path]:
    """The examples' own files: not what pip's in-tree builds leave under build/."""
    return [p for p in sorted(EXAMPLES.rglob("*.py"))
            if "build" not in p.relative_to(EXAMPLES).parts]


def test_every_example_plugin_imports_mosaic_spec_through_the_face_alone():
    imported = {f"{path.relative_to(REPO)}: {name}"
                for path in _example_sources()
                for name in _imported_by(path)
                if name.split(".")[0] == "mosaic_spec" and name != "mosaic_spec.sdk"
                and not name.startswith("mosaic_spec.sdk.")}
    assert not imported, "examples import mosaic_spec besides mosaic_spec.sdk:\n" + "\n".join(
        sorted(imported))
    # and only its public names
    private = {f"{path.relative_to(REPO)}: {name}" for path in _example_sources()
               for name in _imported_by(path) if name.startswith("mosaic_spec.sdk._")}
    assert not private, sorted(private)
