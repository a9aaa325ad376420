"""What CI sees: JSON that is never coloured, GitHub annotations, --version, templates
with --params and list or mapping --set values, mixed folders, ``mosaic init`` and the
pre-commit hook's entry."""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO, TASKS

runner = CliRunner()
FAMILY = """\
{% set sizes = sizes | default([0.1, 0.2]) %}
{% set at = at | default({}) %}
mosaic: 1
name: family
description: {{ note | default("a family") }}
extends: plate_transport.yaml
scene:
  objects:
{% for size in sizes %}
    box_{{ loop.index }}:
      box: [{{ size }}, {{ size }}, {{ size }}]
      mass: 0.5
      pose: {xyz: [{{ at.x | default(0.5) }}, {{ 0.3 + loop.index * 0.01 }}, {{ 0.75 + size / 2 }}]}
{% endfor %}
"""


def cli(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "mosaic_spec.cli", *args], cwd=REPO,
                          capture_output=True, text=True, env={**os.environ, **(env or {})},
                          timeout=600)


def test_json_parses_even_when_colour_is_forced():
    # One task is enough to see colour codes; tasks/ would compile every shipped scene.
    result = cli("validate", "--format", "json", "tasks/plate_transport.yaml",
                 env={"FORCE_COLOR": "1"})
    assert "\x1b[" not in result.stdout
    report = json.loads(result.stdout)
    assert report["ok"], result.stdout
    assert {Path(f["path"]).name for f in report["files"]} >= {"plate_transport.yaml"}
    listed = cli("skills", "list", "--format", "json", env={"FORCE_COLOR": "1"})
    assert "\x1b[" not in listed.stdout and json.loads(listed.stdout)["skills"]


def test_github_format_prints_one_annotation_per_issue(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    (tmp_path / ".mosaic-root").write_text("")
    bad.write_text("mosaic: 1\nname: bad\nscene: {robot: {model: ur10e_gripper}}\n"
                   "goal: {grasped: {object: plate}}\nskills: lib.yaml\nplaner: {}\n")
    result = runner.invoke(app, ["validate", "--no-scene", "--format", "github", str(bad)])
    assert result.exit_code == 1
    annotations = [ln for ln in result.output.splitlines() if ln.startswith("::")]
    assert annotations, result.output
    pattern = re.compile(r"::error file=[^,]+,line=\d+,col=\d+::\S.*")
    assert all(pattern.fullmatch(a) for a in annotations), annotations
    assert any("line=6,col=1::" in a and "planer" in a for a in annotations), annotations


def test_version():
    from importlib.metadata import version

    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.output.strip() == f"mosaic-spec {version('mosaic-spec')}"


def test_template_defaults_params_and_list_and_mapping_values(tmp_path: Path):
    (tmp_path / ".mosaic-root").write_text("")
    (tmp_path / "plate_transport.yaml").write_text((TASKS / "plate_transport.yaml").read_text())
    family = tmp_path / "family.yaml.j2"
    family.write_text(FAMILY)
    defaults = runner.invoke(app, ["template", str(family)])
    assert defaults.exit_code == 0, defaults.output
    assert set(yaml.safe_load(defaults.output)["scene"]["objects"]) == {"box_1", "box_2"}

    params = tmp_path / "params.yaml"
    params.write_text("sizes: [0.05, 0.06, 0.07]\nnote: from a file\n")
    rendered = runner.invoke(app, ["template", str(family), "--params", str(params),
                                   "--set", "at={x: 0.6}", "--set", "note='007'"])
    assert rendered.exit_code == 0, rendered.output
    data = yaml.safe_load(rendered.output)
    # '007' stays the string 007 (as YAML would read it quoted), not the number 7.
    assert len(data["scene"]["objects"]) == 3 and "description: 007\n" in rendered.output
    assert data["scene"]["objects"]["box_1"]["pose"]["xyz"][0] == 0.6

    listed = runner.invoke(app, ["validate", "--no-scene", str(family),
                                 "--set", "sizes=[0.05]"])
    assert listed.exit_code == 0, listed.output


def test_a_mixed_folder_validates_in_one_run(tmp_path: Path):
    folder = tmp_path / "tasks"
    folder.mkdir()
    (tmp_path / ".mosaic-root").write_text("")
    plain = (TASKS / "plate_transport.yaml").read_text()
    (folder / "plain.yaml").write_text(plain)
    (folder / "family.yaml.j2").write_text(FAMILY.replace("plate_transport.yaml",
                                                          "plain.yaml"))
    result = runner.invoke(app, ["validate", "--no-scene", str(folder), "--set", "sizes=[0.1]"])
    assert result.exit_code == 0, result.output
    assert "2 valid, 0 invalid" in result.output


def test_a_bad_params_file_is_one_located_line(tmp_path: Path):
    params = tmp_path / "p.yaml"
    params.write_text("- not\n- a mapping\n")
    result = runner.invoke(app, ["template", str(TASKS / "plate_transport.yaml"),
                                 "--params", str(params)])
    assert result.exit_code == 1
    assert result.output.strip() == (f"{params}:1:1: a params file is a mapping of template "
                                     "variables, e.g. 'n_obstacles: 4'")


def test_init_scaffolds_a_library_that_validates(tmp_path: Path):
    target = tmp_path / "my-tasks"
    result = runner.invoke(app, ["init", str(target)])
    assert result.exit_code == 0, result.output
    for rel in ("pyproject.toml", ".pre-commit-config.yaml", ".github/workflows/mosaic.yml",
                "my_tasks/tasks/example.yaml", "my_tasks/skills/library.yaml"):
        assert (target / rel).is_file(), rel
    hooks = yaml.safe_load((target / ".pre-commit-config.yaml").read_text())
    assert hooks["repos"][0]["hooks"][0]["id"] == "mosaic-validate"
    workflow = (target / ".github/workflows/mosaic.yml").read_text()
    assert "mosaic validate --format github" in workflow
    checked = cli("validate", str(target))  # the full check, scene included
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "2 valid, 0 invalid" in checked.stderr + checked.stdout
    again = runner.invoke(app, ["init", str(target)])
    assert again.exit_code == 1 and "never replaces files" in again.output


def test_the_pre_commit_hook_entry_passes_on_this_repository():
    hooks = {h["id"]: h for h in yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text())}
    hook = hooks["mosaic-validate"]
    files = sorted(str(p.relative_to(REPO)) for p in TASKS.glob("*.yaml"))
    assert files and all(re.search(hook["files"], f) for f in files)
    entry = shlex.split(hook["entry"])
    assert entry[0] == "mosaic"
    result = cli(*entry[1:], *files)
    assert result.returncode == 0, result.stdout + result.stderr


def test_init_names_the_hook_repository_it_is_given_and_else_runs_the_installed_mosaic(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    given = runner.invoke(app, ["init", str(tmp_path / "a"), "--hook-repo",
                                "https://git.example.org/mosaic-spec.git"])
    assert given.exit_code == 0, given.output
    repos = yaml.safe_load((tmp_path / "a" / ".pre-commit-config.yaml").read_text())["repos"]
    assert repos[0]["repo"] == "https://git.example.org/mosaic-spec.git"
    assert repos[0]["hooks"][0]["id"] == "mosaic-validate"

    import mosaic_spec.scaffold as scaffold

    def init_without_a_hook_repo(folder: str) -> dict:
        assert runner.invoke(app, ["init", str(tmp_path / folder)]).exit_code == 0
        config = (tmp_path / folder / ".pre-commit-config.yaml").read_text()
        (repo,) = yaml.safe_load(config)["repos"]
        return repo

    # An installation whose metadata names no repository: a local hook, the installed mosaic.
    monkeypatch.setattr(scaffold, "hook_repository", lambda: None)
    repo = init_without_a_hook_repo("b")
    assert repo["repo"] == "local"
    (hook,) = repo["hooks"]
    assert hook["language"] == "system" and hook["entry"] == "mosaic validate --no-scene"
    assert re.search(hook["files"], "my_tasks/tasks/example.yaml")
    # One whose metadata names it: that repository's hook.
    monkeypatch.setattr(scaffold, "hook_repository", lambda: "https://git.example.org/meta.git")
    repo = init_without_a_hook_repo("c")
    assert repo["repo"] == "https://git.example.org/meta.git"
    assert repo["hooks"][0]["id"] == "mosaic-validate"


class _Metadata:
    def __init__(self, urls: list[str]) -> None:
        self.urls = urls

    def get_all(self, key: str) -> list[str]:
        assert key == "Project-URL"
        return self.urls


def test_the_hook_repository_is_read_from_the_project_urls(monkeypatch: pytest.MonkeyPatch):
    import importlib.metadata

    from mosaic_spec.scaffold import hook_repository

    for urls, expected in [
        (["Documentation, https://docs.example.org", "Source Code, https://git.example.org/s"],
         "https://git.example.org/s"),
        (["Homepage, https://example.org", "Repository,  https://git.example.org/r "],
         "https://git.example.org/r"),
        (["Documentation, https://docs.example.org"], None),
        ([], None),
    ]:
        monkeypatch.setattr(importlib.metadata, "metadata", lambda name, u=urls: _Metadata(u))
        assert hook_repository() == expected, urls
