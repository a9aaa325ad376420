"""``mosaic init``: a new task-library repository that validates as it is.

The layout keeps tasks and skill libraries inside the import package, so the
same relative names work in the repository, in an editable install and in the
installed wheel, and other libraries name its files as ``pkg:DIST/tasks/...``::

    DIR/
    ├── pyproject.toml                  the package, its data, a commented entry point
    ├── README.md
    ├── .pre-commit-config.yaml         mosaic-spec's mosaic-validate hook
    ├── .github/workflows/mosaic.yml    mosaic validate --format github on every push
    └── NAME/
        ├── __init__.py                 where skill types of your own go
        ├── skills/library.yaml         extends the shipped tabletop library (pkg:)
        └── tasks/example.yaml          a plate to put into a bin
"""

from __future__ import annotations

import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from mosaic_spec.errors import SpecError

__all__ = ["hook_repository", "scaffold_library"]

# Project-URL labels that name where the source (and so `.pre-commit-hooks.yaml`) lives.
_SOURCE_LABELS = ("repository", "source", "source code", "code", "homepage")


def _version() -> str:
    try:
        return version("mosaic-spec")
    except PackageNotFoundError:  # a source tree that was never installed
        return "0.1.0"


_PYPROJECT = '''\
[build-system]
requires = ["setuptools>=68"]
build-backend = "setuptools.build_meta"

[project]
name = "{dist}"
version = "0.1.0"
description = "A mosaic-spec task library."
requires-python = ">=3.11"
dependencies = ["mosaic-spec>={version}"]

# Skill types of your own: declare each one (a SkillDeclaration, importable without Drake;
# see mosaic_spec/skills/declarations.py) and name it here. `mosaic skills list` shows it.
# [project.entry-points."mosaic_spec.skills"]
# my_skill = "{package}.declarations:MY_SKILL"

[tool.setuptools.packages.find]
include = ["{package}*"]

# The YAML travels in the wheel, so that others can name it as pkg:{dist}/tasks/....
[tool.setuptools.package-data]
{package} = ["tasks/*.yaml", "tasks/*.yaml.j2", "skills/*.yaml", "skills/*.pt"]
'''

_PRE_COMMIT = '''\
# Validates every task and skill library on commit (`pre-commit install` once).
repos:
  - repo: {hook_repository}
    rev: v{version}
    hooks:
      - id: mosaic-validate
'''

# Without a repository URL: the same check, run by the mosaic of the environment that
# pre-commit runs in (`pip install -e .` installs it with this library).
_PRE_COMMIT_LOCAL = '''\
# Validates every task and skill library on commit (`pre-commit install` once), with the
# mosaic-spec this environment has installed. `mosaic init --hook-repo URL` writes the
# hook of mosaic-spec's repository instead.
repos:
  - repo: local
    hooks:
      - id: mosaic-validate
        name: Validate mosaic-spec tasks and skill libraries
        entry: mosaic validate --no-scene
        language: system
        files: '(^|/)(tasks|skills)/.*\\.(ya?ml|yaml\\.j2)$'
        require_serial: true
'''

_WORKFLOW = '''\
# Every push and pull request: validate the tasks and libraries; problems show up as
# annotations on the lines they are about.
name: mosaic
on: [push, pull_request]
jobs:
  validate:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - run: pip install .
      - run: mosaic validate --format github {package}/
'''

_INIT = '''\
"""{dist}: a mosaic-spec task library.

Tasks are in ``tasks/``, skill libraries in ``skills/``; `mosaic validate {package}/`
checks them. Skill types of your own go in this package and are registered through
the ``mosaic_spec.skills`` entry point of ``pyproject.toml``.
"""
'''

_LIBRARY = '''\
# The shipped tabletop library (push, edge_pick, transport, rearrange), from the installed
# mosaic-spec; override params here, or add skills of your own.
library: {package}
extends: pkg:mosaic-spec/data/skills/tabletop.yaml
description: The tabletop skills of mosaic-spec, for the tasks of {dist}.
'''

_TASK = '''\
mosaic: 1
name: example
description: A plate that overhangs the table edge beside the bin; put it into the bin.
scene:
  robot:
    model: ur10e_gripper
    base: {{xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.75]
      pose: {{xyz: [0.0, 0.0, 0.375]}}
    table:
      box: [0.8, 1.0, 0.05]
      pose: {{xyz: [0.75, 0.0, 0.725]}}
      friction: 0.4
    bin_stand:
      box: [0.44, 0.44, 0.4]
      pose: {{xyz: [0.3, -0.8, 0.2]}}
    bin:
      open_box: {{size: [0.44, 0.44, 0.2], wall: 0.01}}
      pose: {{xyz: [0.3, -0.8, 0.4]}}
  objects:
    plate:
      cylinder: {{radius: 0.12, length: 0.02}}
      mass: 0.3
      pose: {{xyz: [0.8, -0.45, 0.76]}}
      friction: 0.4
  regions:
    bin_interior: {{center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}}
goal:
  all:
    - object_in_region: {{object: plate, region: bin_interior}}
    - not: {{grasped: {{object: plate}}}}
skills: ../skills/library.yaml
planner:
  time_limit_s: 120
  seed: 0
'''

_README = '''\
# {dist}

A [mosaic-spec](https://pypi.org/project/mosaic-spec/) task library.

    pip install -e .
    mosaic validate {package}/
    mosaic solve {package}/tasks/example.yaml

Others refer to these files once the package is installed:
`skills: pkg:{dist}/skills/library.yaml`, `extends: pkg:{dist}/tasks/example.yaml`.
'''


def hook_repository() -> str | None:
    """Where mosaic-spec's source lives, from the installed package's metadata
    (``Project-URL: Repository, ...``), or None when it names none."""
    try:
        from importlib.metadata import metadata

        urls = metadata("mosaic-spec").get_all("Project-URL") or []
    except PackageNotFoundError:
        return None
    by_label = {}
    for entry in urls:
        label, _, url = entry.partition(",")
        by_label[label.strip().lower()] = url.strip()
    return next((by_label[label] for label in _SOURCE_LABELS if by_label.get(label)), None)


def scaffold_library(directory: Path, name: str | None = None, *,
                     hook_repo: str | None = None) -> list[Path]:
    """Write a new task-library repository into ``directory``.

    Args:
        directory: The folder to create or fill; files already there are never replaced.
        name: The distribution name; the folder's name when omitted. The import package is
            the same name with ``_`` for ``-``.
        hook_repo: The git repository whose ``mosaic-validate`` hook the pre-commit
            configuration uses; the installed mosaic-spec's repository URL when omitted, and
            without one a local hook that runs the installed ``mosaic``.

    Returns:
        The files written, in order.

    Raises:
        SpecError: ``bad_name`` for a name that is no distribution name, ``file_exists`` when
            a file to write is already there.
    """
    dist = name or directory.resolve().name
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9._-]*", dist):
        raise SpecError.single("bad_name", f"'{dist}' is not a distribution name; use letters, "
                               "digits, '-', '_' and '.', starting with a letter (pass --name)")
    package = re.sub(r"[-.]+", "_", dist).lower()
    repository = hook_repo or hook_repository()
    values = {"dist": dist, "package": package, "version": _version(),
              "hook_repository": repository or ""}
    files = {
        "pyproject.toml": _PYPROJECT, "README.md": _README,
        ".pre-commit-config.yaml": _PRE_COMMIT if repository else _PRE_COMMIT_LOCAL,
        ".github/workflows/mosaic.yml": _WORKFLOW,
        f"{package}/__init__.py": _INIT, f"{package}/skills/library.yaml": _LIBRARY,
        f"{package}/tasks/example.yaml": _TASK,
    }
    existing = [rel for rel in files if (directory / rel).exists()]
    if existing:
        raise SpecError.single("file_exists", f"{directory} already has {', '.join(existing)}; "
                               "mosaic init never replaces files, so pick an empty folder")
    written = []
    for rel, text in files.items():
        path = directory / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text.format(**values), encoding="utf-8")
        written.append(path)
    return written
