"""A sweep row's task path reads the same in every clone, and the row names its code."""

from __future__ import annotations

import subprocess
from pathlib import Path

from mosaic_spec.bench.provenance import code_commit, task_location


def test_a_task_in_a_repository_is_named_from_its_root(tmp_path: Path) -> None:
    repo = tmp_path / "my-tasks"
    (repo / "scenes").mkdir(parents=True)
    task = repo / "scenes" / "two_cans.yaml"
    task.write_text("mosaic: 1\n")
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    assert task_location(task) == "scenes/two_cans.yaml"


def test_a_task_outside_any_repository_keeps_its_absolute_path(tmp_path: Path) -> None:
    task = tmp_path / "loose.yaml"
    task.write_text("mosaic: 1\n")
    assert task_location(task) == str(task.resolve())


def test_the_row_names_the_commit_of_this_checkout() -> None:
    package = Path(__file__).resolve().parents[2]
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=package,
                          capture_output=True, text=True).stdout.strip()
    commit = code_commit()
    assert commit.startswith(head) if head else commit.startswith("mosaic-spec")
