"""Bad push checkpoints: missing, garbage, poisoned, another format, mismatched weights.

Each is answered by every command that loads one with one line: where it is named
(``file:line:col`` of the ``checkpoint:`` key, or the file for ``eval push``), what
is wrong, and ``mosaic train push`` to make a good one; exit 1, no traceback, and
never torch's advice to turn ``weights_only`` off. The poisoned pickle's payload
would create a file; that file must never appear.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

runner = CliRunner()

LIBRARY = """\
library: bad_checkpoint
extends: pkg:mosaic-spec/data/skills/tabletop.yaml
skills:
  push:
    params:
      checkpoint: policy.pt
"""


class _Payload:
    """A pickle that runs a shell command when unpickled by an unsafe loader."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[object, tuple[str]]:
        return (os.system, (f"touch {self.marker}",))


def _write(kind: str, path: Path, marker: Path) -> None:
    if kind == "garbage":
        path.write_bytes(bytes(range(256)) * 3)
    elif kind == "poisoned":
        path.write_bytes(pickle.dumps(_Payload(marker), protocol=2))
    elif kind == "poisoned_zip":
        torch.save({"format": 1, "config": {}, "state_dict": {}, "x": _Payload(marker)}, path)
    elif kind == "other_format":
        torch.save({"format": 7}, path)
    elif kind == "mismatch":
        good = torch.load(REPO / "mosaic_spec/data/skills/push_policy.pt", weights_only=True)
        good["config"] = {**good["config"], "hidden": 64}
        torch.save(good, path)


EXPECTED = {
    "missing": "no checkpoint file there",
    "garbage": "torch cannot read it as a checkpoint",
    "poisoned": "asks for posix.system",
    "poisoned_zip": "asks for posix.system",
    "other_format": "not a push-policy checkpoint of format 1 (found 7)",
    "mismatch": "weights do not match the policy its config describes",
}


@pytest.fixture
def library(tmp_path: Path) -> Path:
    root = tmp_path / "lib"
    (root / "skills").mkdir(parents=True)
    (root / ".mosaic-root").write_text("")
    (root / "skills" / "lib.yaml").write_text(LIBRARY)
    task = (REPO / "tests" / "data" / "plate_at_edge.yaml").read_text()
    task = task.replace("extends: ../../tasks/plate_transport.yaml",
                        f"extends: {REPO / 'tasks' / 'plate_transport.yaml'}")
    head, _, _ = task.partition("skills:\n  library: edge_and_bin")
    (root / "task.yaml").write_text(head + "skills: skills/lib.yaml\n")
    return root


def run(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mosaic_spec.cli", *args], cwd=root,
                          capture_output=True, text=True, env={**os.environ, "NO_COLOR": "1"},
                          timeout=300)


def _one_line(result: subprocess.CompletedProcess[str], expected: str) -> str:
    lines = [ln for ln in result.stderr.splitlines() if ln and not ln.endswith(" invalid")]
    assert result.returncode == 1, result.stdout + result.stderr
    assert len(lines) == 1, result.stderr
    assert expected in lines[0] and "mosaic train push" in lines[0], lines[0]
    assert "Traceback" not in result.stderr and "weights_only" not in result.stderr
    return lines[0]


@pytest.mark.parametrize("kind", sorted(EXPECTED))
def test_validate_refuses_a_bad_checkpoint_at_its_key(library: Path, kind: str):
    marker = library / "PAYLOAD_RAN"
    if kind != "missing":
        _write(kind, library / "skills" / "policy.pt", marker)
    # In this process (Drake is imported once for all kinds).
    result = runner.invoke(app, ["validate", "--allow-outside", str(library / "task.yaml")])
    done = subprocess.CompletedProcess([], result.exit_code, result.stdout, result.stderr)
    line = _one_line(done, EXPECTED[kind])
    assert line.startswith(f"{library / 'skills' / 'lib.yaml'}:6:19: ")
    assert not marker.exists()


def in_process(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """The command in this process, from ``root`` (Drake and torch are imported once)."""
    cwd = Path.cwd()
    os.chdir(root)
    try:
        result = runner.invoke(app, list(args))
    finally:
        os.chdir(cwd)
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception)
    return subprocess.CompletedProcess(list(args), result.exit_code, result.stdout,
                                       result.stderr)


def test_solve_stops_at_once_and_eval_answers_in_one_line(library: Path):
    marker = library / "PAYLOAD_RAN"
    _write("poisoned", library / "skills" / "policy.pt", marker)
    solved = in_process(library, "solve", "--allow-outside", "--quiet", "--out", "out/p.json",
                        "task.yaml")
    assert _one_line(solved, EXPECTED["poisoned"]).startswith(str(library / "skills"))
    assert not (library / "out").exists() and not marker.exists()
    evaluated = in_process(library, "eval", "push", "--checkpoint", "skills/policy.pt",
                           "--pairs", "1", "--task", str(REPO / "tasks" / "plate_transport.yaml"))
    assert _one_line(evaluated, EXPECTED["poisoned"]).startswith("skills/policy.pt: ")
    assert not marker.exists()


def test_validate_without_the_scene_checks_that_the_checkpoint_exists(library: Path):
    line = _one_line(run(library, "validate", "--no-scene", "--allow-outside", "task.yaml"),
                     "not found")
    assert "lib.yaml:6:19" in line


def test_the_shipped_checkpoint_loads():
    from mosaic_spec.learning.push.policy import check_checkpoint

    check_checkpoint(REPO / "mosaic_spec" / "data" / "skills" / "push_policy.pt")


@pytest.mark.parametrize("command", [
    ["skills", "bench", "--samples", "1"],
    ["bench", "--planners", "mosaic", "--trials", "1", "--time-limit", "5"],
])
def test_skills_bench_and_bench_refuse_a_bad_checkpoint_before_any_call(library: Path,
                                                                       command: list[str]):
    _write("garbage", library / "skills" / "policy.pt", library / "PAYLOAD_RAN")
    out = library / "out"
    args = [*command, "--allow-outside", str(library / "task.yaml")]
    if command[0] == "bench":
        args[-1:-1] = ["--out", str(out)]
    result = runner.invoke(app, args)
    done = subprocess.CompletedProcess([], result.exit_code, result.stdout, result.stderr)
    line = _one_line(done, EXPECTED["garbage"])
    assert line.startswith(f"{library / 'skills' / 'lib.yaml'}:6:19: ")
    assert not (out / "raw.jsonl").exists()
