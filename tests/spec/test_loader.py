"""Tests of the task loader: positions, includes, templates, confinement and error messages."""

from __future__ import annotations

import os
import re
import textwrap
import time
import tracemalloc
from pathlib import Path

import pytest

from mosaic_spec.errors import SpecError
from mosaic_spec.spec.loader import (
    LoadedTask,
    find_root,
    load_library,
    load_task,
    parse_set_options,
)
from mosaic_spec.spec.models import SkillLibrary

BROKEN = Path(__file__).parent / "broken"
_EXPECT = re.compile(r"# expect: (\w+) (\d+):(\d+)")

LIBRARY = """\
library: test
skills:
  pick: {type: edge_pick, roles: [generator]}
"""

TASK = """\
name: plate_transport
scene:
  fixtures:
    table:
      box: [1.2, 0.8, 0.05]
      pose: {xyz: [0.75, 0, 0.725]}
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
  regions:
    table_top: {on: table}
goal:
  object_in_region: {object: plate, region: table_top}
skills: lib.yaml
"""


def write(directory: Path, name: str, text: str) -> Path:
    path = directory / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture
def root(tmp_path: Path) -> Path:
    """A library root holding the minimal skill library."""
    (tmp_path / ".mosaic-root").touch()
    write(tmp_path, "lib.yaml", LIBRARY)
    return tmp_path


def load_error(path: Path, **kwargs: object) -> SpecError:
    with pytest.raises(SpecError) as caught:
        load_task(path, **kwargs)  # type: ignore[arg-type]
    return caught.value


def corpus() -> list[Path]:
    return sorted(
        p
        for p in BROKEN.iterdir()
        if p.name.endswith((".yaml", ".yaml.j2")) and p.name != "lib.yaml"
    )


@pytest.mark.parametrize("path", corpus(), ids=lambda p: p.name)
def test_broken_corpus(path: Path) -> None:
    expect = _EXPECT.fullmatch(path.read_text().splitlines()[0])
    assert expect, f"{path.name} must start with '# expect: <code> <line>:<col>'"
    code, line, column = expect.group(1), int(expect.group(2)), int(expect.group(3))

    error = load_error(path)

    first = error.issues[0]
    assert first.code == code, str(error)
    assert first.location is not None
    assert Path(first.location.file).name == path.name
    assert (first.location.line, first.location.column) == (line, column), str(error)
    text = str(error)
    assert len(text.splitlines()) == len(error.issues)
    assert "Traceback" not in text
    assert all(str(issue.location) in text for issue in error.issues)


def test_corpus_has_every_required_case() -> None:
    codes = {_EXPECT.match(p.read_text()).group(1) for p in corpus()}  # type: ignore[union-attr]
    assert {
        "wrong_type",
        "unknown_key",
        "missing_field",
        "invalid_value",
        "duplicate_key",
        "path_outside_root",
        "template_unsafe",
        "forbidden_tag",
        "alias_bomb",
        "unknown_condition",
        "yaml_syntax",
    } <= codes
    assert (BROKEN / ".mosaic-root").exists()
    assert find_root(BROKEN / "wrong_type.yaml") == BROKEN


def test_valid_task_loads_with_positions(root: Path) -> None:
    loaded = load_task(write(root, "task.yaml", TASK))

    assert isinstance(loaded, LoadedTask)
    assert isinstance(loaded.task.skills, SkillLibrary)
    assert loaded.task.scene.objects["plate"].mass == 0.3
    assert loaded.root == root.resolve()
    assert loaded.library_source == (root / "lib.yaml").resolve()
    mass = loaded.source_map.locate(("scene", "objects", "plate", "mass"))
    assert mass is not None
    assert (Path(mass.file).name, mass.line, mass.column) == ("task.yaml", 10, 13)
    # A path below a known prefix falls back to the prefix.
    plate = loaded.source_map.locate(("scene", "objects", "plate", "nothing", 3))
    assert plate is not None and plate.line == 9
    key = loaded.source_map.locate_key(("scene", "objects", "plate"))
    assert key is not None and (key.line, key.column) == (8, 5)
    # Paths below skills lead into the library file.
    roles = loaded.locate(("skills", "skills", "pick", "roles"))
    assert roles is not None
    assert (Path(roles.file).name, roles.line) == ("lib.yaml", 3)
    assert loaded.library_map is not None


def test_yaml_core_schema_and_merge_keys(root: Path) -> None:
    loaded = load_task(
        write(
            root,
            "task.yaml",
            TASK
            + """\
description: no
planner:
  time_limit_s: 2e2
  options: {base: &base {steps: 3, on: yes}, copy: {<<: *base, steps: 4}}
""",
        )
    )
    task = loaded.task
    assert task.description == "no"
    assert task.planner.time_limit_s == 200.0
    assert task.planner.options["copy"] == {"steps": 4, "on": "yes"}
    region = task.scene.regions["table_top"]
    assert getattr(region, "on", None) == "table"


def test_all_problems_are_reported_at_once(root: Path) -> None:
    error = load_error(
        write(
            root,
            "task.yaml",
            """\
            name: many
            start: later
            scene:
              objects:
                plate: {cylinder: {radius: 0.1, lenght: 0.02}, mass: -1}
            goal: {not: {grasped: {objec: plate}}}
            skills: {library: x, skills: {pick: {type: edge_pick, roles: [generater]}}}
            """,
        )
    )
    messages = [issue.message for issue in error.issues]
    assert [issue.code for issue in error.issues] == [
        "wrong_type",
        "missing_field",
        "unknown_key",
        "invalid_value",
        "missing_field",
        "unknown_key",
        "wrong_type",
    ]
    assert "start: expected 'scene' or a mapping, got 'later'" in messages[0]
    assert "did you mean 'length'?" in messages[2]
    assert "must be greater than 0" in messages[3]
    assert "unknown key 'objec' in goal.not.grasped; did you mean 'object'?" in messages[5]
    assert "did you mean 'generator'?" in messages[6]
    assert len(str(error).splitlines()) == 7


def test_extends_merges_mappings_and_replaces_lists(root: Path) -> None:
    write(
        root,
        "base/base.yaml",
        """\
        name: base
        scene:
          fixtures:
            table: {box: [1, 1, 0.1], friction: 0.4}
          objects:
            plate:
              cylinder: {radius: 0.1, length: 0.02}
              color: [1, 0, 0, 1]
        goal: {grasped: {object: plate}}
        skills: ../lib.yaml
        """,
    )
    child = write(
        root,
        "child.yaml",
        """\
        extends: base/base.yaml
        name: child
        scene:
          objects:
            plate: {mass: 0.5, color: [0, 1, 0, 1]}
        """,
    )
    loaded = load_task(child)

    plate = loaded.task.scene.objects["plate"]
    assert loaded.task.name == "child"
    assert plate.mass == 0.5 and plate.cylinder is not None
    assert plate.color == (0, 1, 0, 1)
    assert loaded.task.scene.fixtures["table"].friction == 0.4
    cylinder = loaded.locate(("scene", "objects", "plate", "cylinder"))
    mass = loaded.locate(("scene", "objects", "plate", "mass"))
    assert cylinder is not None and Path(cylinder.file).name == "base.yaml"
    assert mass is not None and Path(mass.file).name == "child.yaml"
    assert ("extends",) not in loaded.source_map.keys


def test_error_in_inherited_value_points_into_the_base_file(root: Path) -> None:
    write(root, "base.yaml", TASK.replace("mass: 0.3", "mass: heavy"))
    error = load_error(write(root, "child.yaml", "extends: base.yaml\nname: child\n"))
    location = error.issues[0].location
    assert location is not None
    assert (Path(location.file).name, location.line) == ("base.yaml", 10)


def test_extends_cycle_is_an_error(root: Path) -> None:
    write(root, "a.yaml", "extends: b.yaml\nname: a\n")
    write(root, "b.yaml", "extends: a.yaml\nname: b\n")
    error = load_error(root / "a.yaml")
    assert error.issues[0].code == "extends_cycle"
    assert "a.yaml -> b.yaml -> a.yaml" in error.issues[0].message


def test_library_from_path_with_its_own_extends(root: Path) -> None:
    write(
        root,
        "skills/base.yaml",
        """\
        library: base
        skills:
          pick: {type: edge_pick, roles: [generator], params: {overhang_m: [0.04, 0.08]}}
          push: {type: push, roles: [generator, connector]}
        """,
    )
    write(
        root,
        "skills/tabletop.yaml",
        """\
        extends: base.yaml
        library: tabletop
        skills:
          push: {params: {checkpoint: push.pt}}
        """,
    )
    (root / "skills" / "push.pt").touch()
    loaded = load_task(
        write(root, "tasks/task.yaml", TASK.replace("lib.yaml", "../skills/tabletop.yaml"))
    )

    library = loaded.task.library()
    assert library.library == "tabletop"
    assert library.skills["push"].roles == ["generator", "connector"]
    assert library.skills["push"].params == {"checkpoint": "push.pt"}
    overhang = loaded.locate(("skills", "skills", "pick", "params", "overhang_m"))
    assert overhang is not None and Path(overhang.file).name == "base.yaml"
    checkpoint_path = ("skills", "skills", "push", "params", "checkpoint")
    assert (
        loaded.resolve("push.pt", key_path=checkpoint_path) == (root / "skills/push.pt").resolve()
    )

    library_alone, source_map = load_library(root / "skills" / "tabletop.yaml")
    assert library_alone == library
    assert source_map.locate(("skills", "push")) is not None


def test_library_errors_point_into_the_library_file(root: Path) -> None:
    write(root, "lib.yaml", LIBRARY.replace("roles: [generator]", "rols: [generator]"))
    error = load_error(write(root, "task.yaml", TASK))
    issue = next(i for i in error.issues if i.code == "unknown_key")
    assert issue.location is not None and Path(issue.location.file).name == "lib.yaml"
    assert "unknown key 'rols' in skills.pick; did you mean 'roles'?" in issue.message


def test_template_renders_with_variables(root: Path) -> None:
    family = write(
        root,
        "clutter.yaml.j2",
        """\
        name: clutter_{{ n }}
        scene:
          objects:
        {% for i in range(n) %}
            box_{{ i }}: {box: [0.05, 0.05, 0.05], mass: {{ mass }}}
        {% endfor %}
        goal: {grasped: {object: box_0}}
        skills: lib.yaml
        planner: {seed: {{ n * 2 }}}
        """,
    )
    loaded = load_task(family, variables=parse_set_options(["n=3", "mass=0.25"]))

    assert loaded.source == family.absolute()
    assert loaded.task.name == "clutter_3"
    assert sorted(loaded.task.scene.objects) == ["box_0", "box_1", "box_2"]
    assert loaded.task.scene.objects["box_2"].mass == 0.25
    assert loaded.task.planner.seed == 6


def test_template_errors_say_they_refer_to_rendered_lines(root: Path) -> None:
    family = write(
        root,
        "family.yaml.j2",
        """\
        name: t
        scene: {objects: {plate: {sphere: {radius: 0.1}}}}
        {% if true %}
        goal: {grasped: {object: plate}}
        {% endif %}
        skills: lib.yaml
        planner: {seed: nope}
        """,
    )
    error = load_error(family)
    assert error.issues[0].message.endswith("(line numbers refer to the rendered template)")


def test_undefined_template_variable(root: Path) -> None:
    family = write(root, "family.yaml.j2", "name: t\ndescription: '{{ n_obstacles }}'\n")
    error = load_error(family, variables={"n_obstacle": "4"})
    issue = error.issues[0]
    assert issue.code == "template_error"
    assert issue.location is not None and issue.location.line == 2
    assert "undefined template variable 'n_obstacles'" in issue.message
    assert "pass --set n_obstacles=value" in issue.message
    assert "n_obstacle" in issue.message.split(";")[1]


@pytest.mark.parametrize(
    "expression",
    [
        "{{ ''.__class__.__mro__[1].__subclasses__() }}",
        "{{ cycler.__init__.__globals__ }}",
        "{{ '' | attr('__cla' ~ 'ss__') }}",
        "{{ 'a' * 10 ** 9 }}",
    ],
)
def test_template_cannot_reach_python_internals(root: Path, expression: str) -> None:
    family = write(root, "evil.yaml.j2", f'name: t\ndescription: "{expression}"\n')
    error = load_error(family)
    assert error.issues[0].code == "template_unsafe"
    assert error.issues[0].location is not None and error.issues[0].location.line == 2


def test_variables_for_a_plain_yaml_task_are_an_error(root: Path) -> None:
    error = load_error(write(root, "task.yaml", TASK), variables={"n": "3"})
    assert [i.code for i in error.issues] == ["unused_variables"]


def test_alias_bomb_fails_fast_with_bounded_memory() -> None:
    started = time.perf_counter()
    error = load_error(BROKEN / "alias_bomb.yaml")
    elapsed = time.perf_counter() - started
    assert error.issues[0].code == "alias_bomb"
    assert "more than 100000 values" in error.issues[0].message
    # A bomb that expanded would take minutes and gigabytes; the bound only has to tell that
    # apart on a loaded machine (1 s failed once at 1.01 s with a test suite beside it).
    assert elapsed < 20.0

    tracemalloc.start()
    try:
        load_error(BROKEN / "alias_bomb.yaml")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # The fully expanded document would hold 9**9 (387 million) strings.
    assert peak < 100 * 2**20


def test_recursive_alias_is_an_error(root: Path) -> None:
    error = load_error(write(root, "task.yaml", "name: &a [*a]\n"))
    assert error.issues[0].code == "recursive_alias"


def test_allow_outside(tmp_path: Path) -> None:
    outside = tmp_path / "shared"
    write(outside, "lib.yaml", LIBRARY)
    inside = tmp_path / "project"
    (inside / ".mosaic-root").parent.mkdir()
    (inside / ".mosaic-root").touch()
    task = write(inside, "task.yaml", TASK.replace("lib.yaml", "../shared/lib.yaml"))

    error = load_error(task)
    assert error.issues[0].code == "path_outside_root"
    assert "--allow-outside" in error.issues[0].message
    loaded = load_task(task, allow_outside=True)
    assert loaded.library_source == (outside / "lib.yaml").resolve()
    assert load_task(task, root=tmp_path).library_source == loaded.library_source


def test_symlink_out_of_the_root_is_caught(tmp_path: Path) -> None:
    write(tmp_path, "elsewhere/lib.yaml", LIBRARY)
    project = tmp_path / "project"
    project.mkdir()
    (project / ".mosaic-root").touch()
    os.symlink(tmp_path / "elsewhere" / "lib.yaml", project / "lib.yaml")
    error = load_error(write(project, "task.yaml", TASK))
    assert error.issues[0].code == "path_outside_root"


def test_missing_files_suggest_a_sibling(root: Path) -> None:
    (root / "plate.obj").touch()
    text = TASK.replace("lib.yaml", "lib.yml").replace(
        "cylinder: {radius: 0.12, length: 0.02}", "mesh: {file: plate.ob}"
    )
    error = load_error(write(root, "task.yaml", text))
    messages = {i.key_path: i.message for i in error.issues if i.code == "file_not_found"}
    assert "did you mean 'lib.yaml'?" in messages[("skills",)]
    assert "did you mean 'plate.obj'?" in messages[("scene", "objects", "plate", "mesh", "file")]


def test_resolve_confines_and_locates(root: Path) -> None:
    (root / "policy.pt").touch()
    loaded = load_task(write(root, "task.yaml", TASK))
    assert loaded.resolve("policy.pt") == (root / "policy.pt").resolve()
    key_path = ("scene", "objects", "plate", "mass")
    with pytest.raises(SpecError) as caught:
        loaded.resolve("../../etc/passwd", key_path=key_path)
    issue = caught.value.issues[0]
    assert issue.code == "path_outside_root"
    assert issue.location == loaded.locate(key_path)
    assert "outside the library root" in issue.message
    with pytest.raises(SpecError) as caught:
        loaded.resolve("/etc/passwd")
    assert caught.value.issues[0].code == "path_outside_root"


def test_parse_set_options() -> None:
    assert parse_set_options(["n=3", "name=a=b", "n=4"]) == {"n": "4", "name": "a=b"}
    with pytest.raises(SpecError) as caught:
        parse_set_options(["n", "=3", "1x=2", "ok=1"])
    assert [i.code for i in caught.value.issues] == ["bad_set_option"] * 3


def test_find_root(tmp_path: Path) -> None:
    nested = tmp_path / "a" / "b"
    nested.mkdir(parents=True)
    file = nested / "task.yaml"
    markers = ("pyproject.toml", ".git", ".mosaic-root")
    # No marker up to tmp_path: the file's own folder, unless a folder above tmp_path (which
    # the test does not control) holds one.
    above = [p for p in tmp_path.parents if any((p / m).exists() for m in markers)]
    assert find_root(file) == (above[0] if above else nested)
    (tmp_path / "a" / "pyproject.toml").touch()
    assert find_root(file) == tmp_path / "a"
    (nested / ".mosaic-root").touch()
    assert find_root(file) == nested


def test_empty_and_missing_task_files(root: Path) -> None:
    assert load_error(write(root, "empty.yaml", "# nothing\n")).issues[0].code == "empty_document"
    error = load_error(root / "tsk.yaml")
    assert error.issues[0].code == "file_not_found"
