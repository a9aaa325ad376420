"""Plug-ins through real installed distributions: broken, clashing, good, and light.

Each fake distribution is a small project built and installed by pip into a folder of
its own (``pip install --target``), which the ``mosaic`` under test sees on
``PYTHONPATH``: the same ``*.dist-info/entry_points.txt`` a user's ``pip install``
writes. Commands run in subprocesses, so every test starts with a fresh registry.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from mosaic_spec.errors import PluginError
from mosaic_spec.registry import Registry

from .conftest import REPO

TASK = REPO / "tasks" / "plate_transport.yaml"


def install_fake(tmp_path: Path, name: str, entry_points: dict[str, str],
                 modules: dict[str, str]) -> Path:
    """Build and install a distribution ``name`` whose package holds ``modules``."""
    project = tmp_path / f"{name}-src"
    package = name.replace("-", "_")
    (project / package).mkdir(parents=True)
    (project / package / "__init__.py").write_text("")
    for module, source in modules.items():
        (project / package / f"{module}.py").write_text(textwrap.dedent(source))
    points = "\n".join(f'{k} = "{v}"' for k, v in entry_points.items())
    (project / "pyproject.toml").write_text(textwrap.dedent(f"""\
        [build-system]
        requires = ["setuptools>=68"]
        build-backend = "setuptools.build_meta"
        [project]
        name = "{name}"
        version = "1.0"
        [project.entry-points."mosaic_spec.skills"]
        """) + points + "\n")
    target = tmp_path / f"{name}-site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "--target", str(target),
                           str(project)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return target


def _task_naming(tmp_path: Path, nudge: str) -> Path:
    """A library root whose task.yaml is scenario (a) with a library of one skill, ``nudge``
    (its YAML mapping); the skill's line is line 51 of the task."""
    root = tmp_path / "lib"
    root.mkdir()
    (root / ".mosaic-root").write_text("")
    task = TASK.read_text().replace("skills: pkg:mosaic-spec/data/skills/tabletop.yaml",
                                    f"skills:\n  library: nudges\n  skills:\n    nudge: {nudge}")
    (root / "task.yaml").write_text(task)
    return root


def mosaic(site: Path, *args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    """Run the CLI with the fake distribution installed; ``sys.modules`` is reported last."""
    code = ("import sys\nfrom mosaic_spec.cli import main\nsys.argv = ['mosaic', *sys.argv[1:]]\n"
            "try:\n    main()\nfinally:\n"
            "    print('HEAVY', 'pydrake' in sys.modules, 'torch' in sys.modules, file=sys.stderr)")
    # The checkout under test first, so that an installed mosaic-spec is not the one run.
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(REPO)]),
           "NO_COLOR": "1", "COLUMNS": "200"}
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                          env=env, cwd=cwd)


def problem_lines(stderr: str) -> list[str]:
    """The problems a run printed: not the summary, nor the imported-modules report."""
    return [line for line in stderr.splitlines()
            if line and not line.startswith(("HEAVY", "0 valid", "1 valid"))]


def test_a_broken_plugin_is_named_in_one_line_and_the_builtins_keep_working(tmp_path):
    site = install_fake(tmp_path, "broken-suction", {"suction": "broken_suction.skill:SUCTION"},
                        {"skill": "import no_such_module_anywhere\n"})
    result = mosaic(site, "validate", "--no-scene", str(TASK))
    assert result.returncode == 1
    lines = problem_lines(result.stderr)
    assert len(lines) == 1, result.stderr
    assert "broken-suction 1.0 (entry point suction = broken_suction.skill:SUCTION)" in lines[0]
    assert "ModuleNotFoundError" in lines[0] and "uninstall broken-suction" in lines[0]
    assert "entry_points.txt:" in lines[0]  # located where the plug-in is declared
    assert "unknown skill type" not in result.stderr and "Traceback" not in result.stderr

    listed = mosaic(site, "skills", "list", "--format", "json")
    assert listed.returncode == 1
    assert "push" in listed.stdout and "broken-suction" in listed.stdout


def test_a_plugin_reusing_a_builtin_name_is_rejected_naming_both(tmp_path):
    site = install_fake(tmp_path, "push-again", {"push": "push_again.skill:PUSH"}, {"skill": """\
        from mosaic_spec.sdk import SkillDeclaration, SkillParams

        PUSH = SkillDeclaration("push_again.impl:Push", SkillParams, ("connector",),
                                "Another push.")
        """})
    result = mosaic(site, "validate", "--no-scene", str(TASK))
    assert result.returncode == 1
    lines = problem_lines(result.stderr)
    assert len(lines) == 1, result.stderr
    assert "'push' is registered twice" in lines[0]
    assert "mosaic_spec.skills.push.skill (built-in)" in lines[0]
    assert "push-again 1.0 (entry point push = push_again.skill:PUSH)" in lines[0]
    assert "Traceback" not in result.stderr


def test_a_declared_plugin_is_listed_and_validated_without_drake_or_torch(tmp_path):
    site = install_fake(tmp_path, "light-skill", {"nudge": "light_skill.declare:NUDGE"}, {
        "declare": """\
            from mosaic_spec.sdk import SkillDeclaration, SkillParams

            class NudgeParams(SkillParams):
                distance_m: float = 0.05

            NUDGE = SkillDeclaration("light_skill.impl:Nudge", NudgeParams, ("connector",),
                                     "Nudge a plate.")
            """,
        "impl": "import pydrake.all  # the heavy part, never imported by listing\n"})
    listed = mosaic(site, "skills", "list", "--format", "json")
    assert listed.returncode == 0, listed.stderr
    assert '"nudge"' in listed.stdout and "light-skill 1.0" in listed.stdout
    assert "HEAVY False False" in listed.stderr

    root = _task_naming(tmp_path, "{type: nudge, roles: [connector], "
                              "params: {distance_m: -1, far: 2}}")
    checked = mosaic(site, "validate", "--no-scene", "task.yaml", cwd=root)
    assert checked.returncode == 1
    assert "HEAVY False False" in checked.stderr
    # Checked against the plug-in's own params model, at the line of the bad key.
    assert "task.yaml:51:" in checked.stderr and "'far'" in checked.stderr
    assert "distance_m" in checked.stderr


def test_the_registry_retries_a_builtin_that_failed_to_import(tmp_path, monkeypatch):
    registry: Registry[object, object] = Registry("gadget", "mosaic_spec.no_such_group",
                                                  ("late_gadgets",))
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ModuleNotFoundError):
        registry.names()
    (tmp_path / "late_gadgets.py").write_text("")
    try:
        assert registry.names() == []  # loaded now: the failure was not remembered
        registry.add("lever", object(), "a test")
        with pytest.raises(PluginError, match="registered twice: by a test and by another"):
            registry.add("lever", object(), "another")
        with pytest.raises(PluginError, match="unknown gadget type 'levr' \\(did you mean 'lever'"):
            registry.get("levr")
    finally:
        sys.modules.pop("late_gadgets", None)


def test_a_skill_class_is_not_a_registration_only_its_declaration_is(tmp_path):
    site = install_fake(tmp_path, "bare-class", {"nudge": "bare_class.skill:Nudge"}, {
        "skill": """\
            from mosaic_spec.sdk import Connector, SkillParams

            class Nudge(Connector[SkillParams]):
                '''Nudge a plate.'''
            """})
    result = mosaic(site, "skills", "list", "--format", "json")
    assert result.returncode == 1
    assert "not a SkillDeclaration" in result.stdout + result.stderr
    assert "skill type 'nudge'" in result.stdout + result.stderr


def test_a_class_that_disagrees_with_its_declaration_is_refused_when_built():
    from mosaic_spec.registry import SkillDeclaration
    from mosaic_spec.runtime.task import check_skill_class
    from mosaic_spec.sdk import Connector, Generator, SkillParams

    class OtherParams(SkillParams):
        gap_m: float = 0.1

    class OnlyConnects(Connector[SkillParams]):
        """Connects only."""

    class WrittenForOther(Generator[OtherParams]):
        """Written for other params."""

    as_generator = SkillDeclaration("x:OnlyConnects", SkillParams, ("generator",))
    with pytest.raises(PluginError, match="declared as a generator but does not subclass"):
        check_skill_class("only_connects", OnlyConnects, as_generator)
    mismatched = SkillDeclaration("x:WrittenForOther", SkillParams, ("generator",))
    with pytest.raises(PluginError, match="written for params OtherParams"):
        check_skill_class("other", WrittenForOther, mismatched)
    check_skill_class("fine", WrittenForOther,
                      SkillDeclaration("x:WrittenForOther", OtherParams, ("generator",)))


def test_the_full_validate_imports_each_skill_class_as_a_solve_would(tmp_path):
    # Declared as a generator, written as a connector: `--no-scene` cannot know (it reads
    # declarations only); the full check imports the class, as the first solve would.
    site = install_fake(tmp_path, "wrong-role", {"nudge": "wrong_role.declare:NUDGE"}, {
        "declare": """\
            from mosaic_spec.sdk import SkillDeclaration, SkillParams

            NUDGE = SkillDeclaration("wrong_role.impl:Nudge", SkillParams, ("generator",),
                                     "Nudge a plate.")
            """,
        "impl": """\
            from mosaic_spec.sdk import Connector, SkillParams

            class Nudge(Connector[SkillParams]):
                def connect(self, start, target, theta, rng):
                    raise NotImplementedError
            """})
    root = _task_naming(tmp_path, "{type: nudge, roles: [generator]}")
    assert mosaic(site, "validate", "--no-scene", "task.yaml", cwd=root).returncode == 0
    checked = mosaic(site, "validate", "task.yaml", cwd=root)
    assert checked.returncode == 1, checked.stderr
    assert "task.yaml:51:" in checked.stderr
    assert "is declared as a generator but does not subclass Generator" in checked.stderr
