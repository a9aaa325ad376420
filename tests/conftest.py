"""Shared fixtures: the shipped scenario (a), compiled once per test session; and the order
in which the default run hands its files to its workers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TASKS = REPO / "tasks"
FILE_SECONDS = Path(__file__).with_name("file_seconds.json")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The longest files first (seconds from tests/file_seconds.json; an unlisted file
    counts as 1 s), each file's tests in their own order. With `-n 2 --dist loadfile
    --no-loadscope-reorder` the two workers take files in this order, so the short files
    even out the end: in file order, or xdist's own (most tests first), one of the
    longest files could start last while the other worker sat idle."""
    if not FILE_SECONDS.exists():
        return
    seconds = json.loads(FILE_SECONDS.read_text())

    def weight(item: pytest.Item) -> float:
        name = item.path.relative_to(REPO).as_posix() if item.path.is_relative_to(REPO) \
            else str(item.path)
        return -float(seconds.get(name, 1.0))

    # Stable: files of equal weight keep their order, and each file's tests stay together.
    items.sort(key=weight)


@pytest.fixture(scope="session")
def plate_task():
    """Scenario (a), loaded."""
    from mosaic_spec.spec.loader import load_task

    return load_task(TASKS / "plate_transport.yaml")


@pytest.fixture(scope="session")
def plate_scene(plate_task):
    """Scenario (a), compiled into a Drake diagram."""
    from mosaic_spec.scene.compiler import compile_scene

    return compile_scene(plate_task)


@pytest.fixture(scope="session")
def skill_context(plate_task, plate_scene):
    """Scenario (a) compiled into a Drake scene, with the simulation and motion services
    every skill is built with."""
    from mosaic_spec.sdk import SkillContext

    return SkillContext.for_scene(plate_task, plate_scene)
