"""A property-based fuzzer of the task language: mutations of the shipped and example tasks.

The promise for every input: ``mosaic validate`` (and ``show``) exits 0, or exits 1 with
each problem on one located line; never a traceback, never a hang. The bounded run (a few
hundred examples, well under 60 s) is part of the default suite; ``-m long`` runs the
long one, over the full validate (the compiled scene) too.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

SEEDS = sorted([*(REPO / "tasks").glob("*.yaml"), REPO / "tests/data/drake_table.yaml",
                REPO / "tests/data/drake_table_file.yaml"])
"""The tasks mutated: every shipped one, and the Drake-directive examples."""

runner = CliRunner()

_ODD_VALUES: list[Any] = [
    None, True, "", "x" * 5000, 0, -1, 10**30, 1e308, -1e308, float("nan"), float("inf"),
    [], {}, [[[[[[[[[[1]]]]]]]]]], {"a": {"b": {"c": {"d": None}}}}, "../../../../etc/passwd",
    "/dev/zero", "package://nowhere/x.sdf", "pkg:no-such-dist/x.yaml", "ü\u202e\x85", [1, 2],
    [0.08, 0.05], "bomb.dmd.yaml", "link.yaml",
]
_BOMB = ("l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]\n" for i in range(1, 7)) +
    "directives: []\n")


def _paths(value: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path of a document (mapping keys and list indices)."""
    out = [path]
    if isinstance(value, dict):
        for key, item in value.items():
            out += _paths(item, (*path, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            out += _paths(item, (*path, index))
    return out


def _mutate(data: Any, path: tuple[Any, ...], op: str, value: Any) -> Any:
    if not path:
        return value if op == "retype" else data
    parent = data
    for part in path[:-1]:
        parent = parent[part]
    last = path[-1]
    if op == "delete":
        del parent[last]
    elif op == "retype":
        parent[last] = value
    elif op == "nest":
        parent[last] = {"deep": parent[last]} if isinstance(last, str) else [parent[last]]
    return data


@st.composite
def mutated_tasks(draw: st.DrawFn) -> tuple[Path, str | bytes]:
    seed = draw(st.sampled_from(SEEDS))
    text = seed.read_text(encoding="utf-8")
    kind = draw(st.sampled_from(["value", "value", "value", "text", "duplicate", "encoding"]))
    if kind == "value":
        data = yaml.safe_load(text)
        path = draw(st.sampled_from(_paths(data)))
        op = draw(st.sampled_from(["delete", "retype", "retype", "nest"]))
        value = draw(st.sampled_from(_ODD_VALUES) | st.floats() | st.integers() | st.text(
            max_size=20))
        data = _mutate(data, path, op, value)
        return seed, yaml.safe_dump(data, allow_unicode=True, sort_keys=False)
    lines = text.splitlines(keepends=True)
    at = draw(st.integers(0, len(lines)))
    if kind == "duplicate":
        line = lines[min(at, len(lines) - 1)]
        return seed, "".join([*lines[:at], line, *lines[at:]])
    if kind == "text":
        insert = draw(st.sampled_from([
            "&a ", "*a", "<<: *a\n", "!!python/name:os.system ", "\t", "---\n", "{", "]",
            "\x00", ": :", "? [a]\n: b\n", "\ufeff", "'", "- ", "  " * 60 + "x: 1\n"]))
        return seed, "".join([*lines[:at], insert, *lines[at:]])
    encoding = draw(st.sampled_from(["utf-16", "latin-1", "utf-8-sig", "cut"]))
    if encoding == "cut":
        return seed, text[: draw(st.integers(0, len(text)))]
    return seed, text.replace("plate", "plâte").encode(encoding, errors="replace")


_LOCATED = re.compile(r"^\S.*?(:\d+:\d+)?: \S")


def _check(result: Any, folder: Path) -> None:
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        f"crashed: {result.exception!r}")
    assert result.exit_code in (0, 1), result.output
    assert "Traceback" not in result.output
    if result.exit_code == 1:
        problems = [line for line in result.output.splitlines()
                    if line and not re.fullmatch(r"\d+ valid, \d+ invalid", line)]
        assert problems, result.output
        for line in problems:
            assert _LOCATED.match(line) and line.split(":")[0].startswith(("/", str(folder))), (
                f"not located: {line!r}")


def _write(folder: Path, seed: Path, content: str | bytes) -> Path:
    (folder / ".mosaic-root").write_text("")
    for extra in ("drake_table.dmd.yaml", "drake_cube.dmd.yaml"):
        (folder / extra).write_text((seed.parent / extra).read_text()
                                    if (seed.parent / extra).exists() else "directives: []\n")
    (folder / "bomb.dmd.yaml").write_text(_BOMB)
    link = folder / "link.yaml"
    if not link.exists():
        os.symlink("/etc/hostname", link)  # a symlink that climbs out of the root
    task = folder / "task.yaml"
    if isinstance(content, bytes):
        task.write_bytes(content)
    else:
        task.write_text(content, encoding="utf-8")
    return task


def _fuzz(seed: Path, content: str | bytes, commands: list[list[str]]) -> None:
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        task = _write(folder, seed, content)
        for command in commands:
            _check(runner.invoke(app, [*command, str(task)]), folder)


@settings(max_examples=80, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(mutated_tasks())
def test_validate_never_crashes_on_a_mutated_task(case: tuple[Path, str | bytes]):
    _fuzz(*case, [["validate", "--no-scene"]])


@pytest.mark.long
@settings(max_examples=400, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(mutated_tasks())
def test_validate_and_show_never_crash_on_a_mutated_task_long(case: tuple[Path, str | bytes]):
    _fuzz(*case, [["validate", "--no-scene"], ["validate"], ["show"]])


LIBRARY = REPO / "mosaic_spec/data/skills/tabletop.yaml"
DIRECTIVES = REPO / "tests/data/drake_table.dmd.yaml"
PLAN = REPO / "docs/results/fast-calls/plans/panda_0.plan.json"


@st.composite
def mutated_documents(draw: st.DrawFn, seed: Path) -> str:
    """A value-level mutation of one YAML or JSON document (a library, a directives file,
    a plan): a key deleted, retyped or nested."""
    from mosaic_spec.scene._directive_files import _dump  # keeps Drake's !Rpy tags
    from mosaic_spec.spec._yaml_files import read_yaml_file

    data = read_yaml_file(seed, what="seed", tags_below=("directives",)).data
    path = draw(st.sampled_from(_paths(data)))
    op = draw(st.sampled_from(["delete", "retype", "nest"]))
    value = draw(st.sampled_from(_ODD_VALUES) | st.floats() | st.integers())
    data = _mutate(data, path, op, value)
    if seed.suffix == ".json":
        import json
        return json.dumps(data)
    return _dump(data) if isinstance(data, dict) else yaml.safe_dump(data)


def _fuzz_file(name: str, content: str, command: list[str]) -> None:
    with tempfile.TemporaryDirectory() as folder_name:
        folder = Path(folder_name)
        (folder / ".mosaic-root").write_text("")
        target = folder / name
        target.write_text(content, encoding="utf-8")
        _check(runner.invoke(app, [*command, str(target)]), folder)


@settings(max_examples=15, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(mutated_documents(LIBRARY))
def test_validate_never_crashes_on_a_mutated_library(text: str):
    _fuzz_file("library.yaml", text, ["validate"])


@settings(max_examples=15, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(mutated_documents(DIRECTIVES))
def test_validate_never_crashes_on_a_mutated_directives_file(text: str):
    _fuzz_file("scene.dmd.yaml", text, ["validate"])


@settings(max_examples=15, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(mutated_documents(PLAN))
def test_explain_never_crashes_on_a_mutated_plan(text: str):
    _fuzz_file("plan.json", text, ["explain", "--no-calls"])
