"""Shared fixtures: the shipped scenario (a), compiled once per test session."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TASKS = REPO / "tasks"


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
