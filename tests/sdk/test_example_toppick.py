"""The second example skill written on the face alone, ``examples/mosaic-toppick``: a
generator with islands, a fit test over several objects and a checkpoint file.

As for ``mosaic-slide`` (tests/sdk/test_example_slide.py), the distribution is built from
its source and installed into a folder of its own (``pip install --target``), so that the
``mosaic`` under test finds ``top_pick`` through the ``entry_points.txt`` a user's ``pip
install`` writes and runs the source in this checkout. The skill's own behaviour is
tested on scenes made here, with the class imported from the source path.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from ..conftest import REPO
from ._examples import install_example, mosaic

EXAMPLE = REPO / "examples" / "mosaic-toppick"
PACKAGE = EXAMPLE / "mosaic_toppick"
TASK = PACKAGE / "tasks" / "pack_the_bin.yaml"


@pytest.fixture(scope="module")
def toppick_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The example installed as a user would, from a copy of its source."""
    return install_example(EXAMPLE, tmp_path_factory.mktemp("mosaic-toppick"))



def test_top_pick_is_registered_and_its_task_validates(toppick_site: Path):
    listed = mosaic(toppick_site, "skills", "list", "--format", "json")
    assert listed.returncode == 0, listed.stderr
    row = next(r for r in json.loads(listed.stdout)["skills"] if r["type"] == "top_pick")
    assert row["roles"] == ["generator"], row
    assert "mosaic-toppick 0.1.0" in row["origin"], row
    # The full check: the scene, the goal's service, and the grasp table read as the skill
    # reads it.
    checked = mosaic(toppick_site, "validate", str(TASK))
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_show_explains_which_objects_top_pick_fits(toppick_site: Path):
    shown = mosaic(toppick_site, "show", str(TASK))
    assert shown.returncode == 0, shown.stderr
    block = shown.stdout.split("top_pick     top_pick", 1)[1].split("transport    ", 1)[0]
    assert "acts on: soap, can" in block, block
    assert "does not fit plate: 'plate' is 24 cm across; the open jaws take 7 cm" in block


BAD_TABLES = [
    ('{"format": "top_pick grasps 1", "grasps": {"box": {"below_top_m": 0.02, '
     '"close_s": 0.5}}}', "has no grasp for a cylinder; it needs one for each of box, cylinder"),
    ('{"format": "top_pick grasps 1", "grasps": {"box": {"below_top_m": 0.02, '
     '"close_s": 0.5}, "cylinder": {"below_top_m": -1, "close_s": 0.5}}}',
     "grasps.cylinder.below_top_m is -1; it must be a positive number"),
    ('{"format": "top_pick grasps 1", "grasps": {"box": {"below_top_m": 0.02, '
     '"close_s": true}, "cylinder": {"below_top_m": 0.02, "close_s": 0.5}}}',
     "grasps.box.close_s is True; it must be a positive number"),
    ('{"grasps": {}}', 'its "format" must be "top_pick grasps 1"'),
    ("not json", "is not a JSON grasp table"),
]


@pytest.mark.parametrize(("grasps", "says"), BAD_TABLES)
def test_a_bad_grasp_table_says_what_is_wrong(tmp_path: Path, grasps: str, says: str):
    from mosaic_spec.sdk import CheckpointError

    sys.path.insert(0, str(EXAMPLE))
    try:
        from mosaic_toppick.grasps import check_grasp_table
    finally:
        sys.path.remove(str(EXAMPLE))
    path = tmp_path / "grasps.json"
    path.write_text(grasps)
    with pytest.raises(CheckpointError) as raised:
        check_grasp_table(path)
    assert says in str(raised.value)


def test_validate_refuses_a_bad_grasp_table_at_the_key_naming_it(toppick_site: Path,
                                                                 tmp_path: Path):
    (tmp_path / ".mosaic-root").touch()
    shutil.copytree(PACKAGE / "skills", tmp_path / "skills")
    (tmp_path / "tasks").mkdir()
    shutil.copy(TASK, tmp_path / "tasks" / TASK.name)
    grasps, says = BAD_TABLES[0]
    (tmp_path / "skills" / "grasps.json").write_text(grasps)
    checked = mosaic(toppick_site, "validate", str(tmp_path / "tasks" / TASK.name))
    assert checked.returncode == 1, checked.stdout + checked.stderr
    assert "Traceback" not in checked.stderr
    [line] = [x for x in checked.stderr.splitlines() if says in x]
    library = (tmp_path / "skills" / "toppick.yaml").read_text().splitlines()
    row = next(k for k, text in enumerate(library, 1) if "grasps: grasps.json" in text)
    assert f"toppick.yaml:{row}:" in line, line


@pytest.mark.slow
def test_the_soap_alone_is_packed_and_the_plan_verified(toppick_site: Path, tmp_path: Path):
    # The task with the can left standing (its parts of the goal taken out): one pick and
    # one carry, solved in a fresh process and verified by the solve's own replay.
    (tmp_path / ".mosaic-root").touch()
    shutil.copytree(PACKAGE / "skills", tmp_path / "skills")
    (tmp_path / "tasks").mkdir()
    text = TASK.read_text()
    for part in ("    - object_in_region: {object: can, region: bin_interior}\n",
                 "    - not: {grasped: {object: can}}\n"):
        assert part in text
        text = text.replace(part, "")
    task = tmp_path / "tasks" / "soap_to_bin.yaml"
    task.write_text(text)
    plan = tmp_path / "plan.json"
    solved = mosaic(toppick_site, "solve", "--quiet", "--time-limit", "60", "--out",
                    str(plan), str(task))
    assert solved.returncode == 0, solved.stdout + solved.stderr
    record = json.loads(plan.read_text())
    assert [(s["skill"], s["object"]) for s in record["steps"]] == [
        ("top_pick", "soap"), ("transport", "soap")]
    assert record["verification"]["ok"], record["verification"]


@pytest.mark.long
def test_the_bin_is_packed_and_the_plan_verifies_in_fresh_processes(toppick_site: Path,
                                                                    tmp_path: Path):
    plan = tmp_path / "plan.json"
    solved = mosaic(toppick_site, "solve", "--quiet", "--time-limit", "120", "--out",
                    str(plan), str(TASK))
    assert solved.returncode == 0, solved.stdout + solved.stderr
    steps = [(step["skill"], step["object"]) for step in json.loads(plan.read_text())["steps"]]
    # Each object is picked by its own instance and carried at once by transport's.
    soap = [("top_pick", "soap"), ("transport", "soap")]
    can = [("top_pick", "can"), ("transport", "can")]
    assert steps in (soap + can, can + soap), steps
    verified = mosaic(toppick_site, "verify", str(plan))
    assert verified.returncode == 0, verified.stdout + verified.stderr


# -- the skill on scenes of our own ---------------------------------------------------------

SCENE = """\
mosaic: 1
name: shelf
scene:
  robot:
    model: ur10e_gripper
    base: {{xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal: {{box: [0.2, 0.2, 0.75], pose: {{xyz: [0.0, 0.0, 0.375]}}}}
    table: {{box: [0.8, 1.0, 0.05], pose: {{xyz: [0.75, 0.0, 0.725]}}, friction: 0.4}}
{fixtures}
  objects:
    juice:
      box: [0.06, 0.04, 0.1]
      mass: 0.2
      pose: {{xyz: [0.7, 0.1, 0.8], rpy_deg: [0, 0, -50]}}
      friction: 0.6
{objects}
  regions:
    tray: {{center: [0.5, -0.3, 0.8], size: [0.15, 0.15, 0.1]}}
goal:
  object_in_region: {{object: juice, region: tray}}
skills: skills/toppick.yaml
"""
MUG = """\
    mug:
      cylinder: {radius: 0.04, length: 0.09}
      pose: {xyz: [0.7, 0.16, 0.795]}
"""
POST = """\
    post: {box: [0.03, 0.03, 0.2], pose: {xyz: [0.64, 0.1, 0.85]}}
"""


def own_scene(tmp_path: Path, *, objects: str = "", fixtures: str = ""):
    """top_pick built on a scene of our own: a juice carton turned by 50 degrees, not the
    example's soap, with the example's library and grasp table beside it."""
    from mosaic_spec.sdk import SkillContext, load_task

    sys.path.insert(0, str(EXAMPLE))
    try:
        from mosaic_toppick.declarations import TopPickParams
        from mosaic_toppick.top_pick import TopPick
    finally:
        sys.path.remove(str(EXAMPLE))
    (tmp_path / ".mosaic-root").touch()
    if not (tmp_path / "skills").exists():
        shutil.copytree(PACKAGE / "skills", tmp_path / "skills")
    path = tmp_path / "shelf.yaml"
    path.write_text(SCENE.format(objects=objects, fixtures=fixtures))
    context = SkillContext.for_task(load_task(path))
    return TopPick("top_pick", context, TopPickParams(), ("generator",)), context


@pytest.mark.slow
def test_a_turned_carton_is_picked_across_its_narrow_side(tmp_path: Path):
    from mosaic_spec.sdk import Reason

    skill, context = own_scene(tmp_path)
    assert (skill.obj, skill.fixture) == ("juice", "table")
    # Nothing stands in the jaws' way: the island is the task's start itself.
    island = skill.island({"side": 0, "u": 0.5, "v": 0.5}, np.random.default_rng(0))
    assert not isinstance(island, str)
    assert all(np.array_equal(island.X_WO[n], x) for n, x in context.start_state().X_WO.items())
    result = skill.generate(None, {"side": 0, "u": 0.5, "v": 0.5}, np.random.default_rng(0))
    assert result.ok, (result.reason, result.message)
    assert result.end is not None and result.end.grasped == "juice"
    assert result.end.position("juice")[2] > 0.8 + 0.05
    # The jaws closed across the 4 cm side: the carton's y axis, turned by -50 degrees,
    # is the jaws' closing axis (the tool's y), whichever way round.
    X_WT = context.tool_pose(result.end).rotation().matrix()
    carton_y = np.array([np.sin(np.radians(50.0)), np.cos(np.radians(50.0)), 0.0])
    assert abs(X_WT[:, 1] @ carton_y) > 0.95, X_WT[:, 1]
    # From a state that already holds it: refused, with the reason.
    held = skill.generate(result.end, {"side": 0}, np.random.default_rng(0))
    assert held.reason is Reason.NOT_APPLICABLE and "the gripper holds 'juice'" in held.message


def test_islands_move_a_mug_clear_of_the_jaws_and_refuse_a_post(tmp_path: Path):
    from mosaic_spec.sdk import Reason

    skill, context = own_scene(tmp_path, objects=MUG)
    start = context.start_state()
    # The mug stands 2 cm from the carton: the pick from the start is refused, and an
    # island moves the mug clear, leaving the carton where it is.
    refused = skill.refusal(start)
    assert refused is not None and "'mug' stands" in refused
    island = skill.island({"side": 0, "u": 0.2, "v": 0.8}, np.random.default_rng(0))
    assert not isinstance(island, str), island
    assert np.array_equal(island.X_WO["juice"], start.X_WO["juice"])
    assert np.linalg.norm(island.position("mug")[:2] - start.position("mug")[:2]) > 0.05
    assert skill.refusal(island) is None
    # A welded post where the jaws come down cannot be moved: no island.
    posted, _ = own_scene(tmp_path, fixtures=POST)
    result = posted.generate(None, {"side": 0, "u": 0.5, "v": 0.5}, np.random.default_rng(0))
    assert result.reason is Reason.NOT_APPLICABLE
    assert "'post' stands where the jaws come down on 'juice'" in result.message
    assert result.trajectory is None
