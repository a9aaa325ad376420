"""Mistakes in Drake directives are reported where the user wrote them, with what is valid.

Drake's own reader would refuse each of these with a trace of C++ types placed in a
rewritten copy; the checks say which key or frame is wrong, in the user's file.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from mosaic_spec.scene._directive_shape import check_directives, explain_drake_error
from mosaic_spec.spec._drake_tags import TaggedMapping
from mosaic_spec.validation import validate_file

from .test_directives import _task

TABLE = "package://drake/examples/kuka_iiwa_arm/models/objects/folding_table.urdf"


def _messages(directives: list) -> list[str]:
    return [i.message for i in check_directives(directives, lambda path: None).issues]


def test_keys_are_checked_against_the_installed_drakes_structs():
    assert _messages([{"add_model": {"name": "t", "file": TABLE}},
                      {"add_weld": {"parent": "world", "child": "t::table_top",
                                    "X_PC": {"translation": [0, 0, 0.5],
                                             "rotation": TaggedMapping("!Rpy", deg=[0, 0, 9])}}},
                      {"add_frame": {"name": "f", "X_PF": {"base_frame": "world"}}}]) == []
    [unknown] = _messages([{"add_modle": {"name": "t", "file": TABLE}}])
    assert "did you mean 'add_model'?" in unknown and "add_directives" in unknown
    assert _messages([{"add_weld": {"parent": "world"}}]) == ["add_weld needs 'child'"]
    [untagged] = _messages([{"add_frame": {"name": "f", "X_PF": {
        "base_frame": "world", "rotation": {"deg": [0, 0, 90]}}}}])
    assert "!Rpy {deg: [roll, pitch, yaw]}" in untagged
    [short] = _messages([{"add_frame": {"name": "f", "X_PF": {
        "base_frame": "world", "translation": [0, 1]}}}])
    assert "three numbers" in short
    [joints] = _messages([{"add_model": {"name": "t", "file": TABLE,
                                         "default_joint_positions": {"j": "up"}}}])
    assert "list of numbers" in joints


def test_a_explain_drake_error_keeps_the_valid_names_of_the_model_it_was_scoped_to():
    drake = ("GetFrameByName(): There is no Frame named 'lnk' anywhere in the model (valid "
             "names in model instance 'robot' are: base, tool; valid names in model instance "
             "'table' are: __model__, link, top_center)")
    from mosaic_spec.errors import Location
    where = Location("scene.dmd.yaml", 7, 5)
    names = {"world": Location("x"), "table::lnk": where}
    message, at = explain_drake_error(drake, names) or ("", None)
    assert at == where
    assert message == "no 'lnk' in model 'table'; did you mean 'link'? valid: link, top_center"
    assert explain_drake_error("some other failure", {"table::lnk": where}) is None


@pytest.mark.parametrize(("text", "where", "expected"), [
    (f"directives:\n  - add_modle: {{name: t, file: {TABLE}}}\n", "2:5",
     "unknown directive 'add_modle'; did you mean 'add_model'?"),
    (f"directives:\n  - add_model: {{name: t, file: {TABLE}}}\n"
     "  - add_weld:\n      parent: world\n      child: t::no_such_link\n", "5:7",
     "no 'no_such_link' in model 't'; valid: table_surface_center, table_top"),
    (f"directives:\n  - add_model: {{name: t, file: {TABLE}\n", "3:1",
     "YAML syntax error: expected ',' or '}'"),
    (f"directives:\n  - add_model: {{name: t, file: {TABLE}}}\n  - add_weld:\n      parent: world\n"
     "      child: t::table_surface_center\n      X_PC:\n"
     "        rotation: !Rpy {degs: [0, 0, 0]}\n", "7:25",
     "unknown key 'degs' in add_weld.X_PC.rotation (!Rpy); did you mean 'deg'?"),
])
def test_a_directives_files_mistake_is_one_line_at_its_place_in_that_file(
        tmp_path: Path, text: str, where: str, expected: str):
    (tmp_path / "scene.dmd.yaml").write_text(text)
    report = validate_file(_task(tmp_path, "scene.dmd.yaml"), allow_outside=False)
    [issue] = report.issues
    assert str(issue).startswith(f"{tmp_path / 'scene.dmd.yaml'}:{where}: "), str(issue)
    assert expected in issue.message, issue.message
    assert "visiting" not in issue.message  # none of Drake's C++ trace


def test_a_mistake_in_inline_directives_is_placed_in_the_task(tmp_path: Path):
    task = _task(tmp_path, f"[{{add_model: {{name: t, file: {TABLE}}}}}, "
                           "{add_weld: {parnt: world, child: t::table_top}}]")
    messages = [str(i) for i in validate_file(task, allow_outside=False).issues]
    assert any(m.startswith(f"{task}:") and "unknown key 'parnt' in add_weld; did you mean "
               "'parent'?" in m for m in messages), messages


def test_a_directives_file_named_on_its_own_is_checked_as_one(tmp_path: Path):
    good, bad = tmp_path / "good.dmd.yaml", tmp_path / "bad.dmd.yaml"
    good.write_text(f"directives:\n  - add_model: {{name: t, file: {TABLE}}}\n")
    bad.write_text(f"directives:\n  - add_model: {{name: t, fiel: {TABLE}}}\n")
    assert validate_file(good).ok and validate_file(good).kind == "directives"
    [issue] = validate_file(bad).issues
    assert str(issue).startswith(f"{bad}:2:26: unknown key 'fiel' in add_model; did you mean "
                                 "'file'?"), str(issue)


def test_a_directives_file_reads_scalars_as_drake_does(tmp_path: Path):
    # YAML 1.2, as Drake: 1e-3 is a number and yes is a name.
    scene = tmp_path / "scene.dmd.yaml"
    scene.write_text("directives:\n  - add_frame:\n      name: f\n      X_PF:\n"
                     "        base_frame: world\n        translation: [0, 0, 1e-3]\n"
                     f"  - add_model: {{name: yes, file: {TABLE}}}\n")
    assert validate_file(scene).ok, [str(i) for i in validate_file(scene).issues]


@pytest.mark.parametrize(("body", "expected"), [
    ("default_free_body_pose: [1]", "default_free_body_pose maps body names to poses"),
    ("default_free_body_pose: base_link", "default_free_body_pose maps body names to poses"),
    ("default_joint_positions: 3", "default_joint_positions maps joint names"),
    ("default_joint_positions: [{a: 1}]", "default_joint_positions maps joint names"),
])
def test_a_misshapen_default_is_one_line_not_a_traceback(tmp_path: Path, body: str,
                                                        expected: str):
    scene = tmp_path / "scene.dmd.yaml"
    scene.write_text(f"directives:\n  - add_model:\n      name: t\n      file: {TABLE}\n"
                     f"      {body}\n")
    [issue] = validate_file(scene).issues
    assert str(issue).startswith(f"{scene}:5:7: {expected}"), str(issue)


def test_drakes_error_is_placed_at_the_directive_of_the_model_it_names():
    from mosaic_spec.errors import Location

    first, second = Location("s.dmd.yaml", 8, 29), Location("s.dmd.yaml", 9, 29)
    names = {"world": Location("s.dmd.yaml", 8, 17), "a::base_link": first,
             "b::base_link": second}
    drake = ("GetFrameByName(): There is no Frame named 'base_link' in the model instance "
             "named 'b', but one does exist in other model instances (a)")
    assert explain_drake_error(drake, names)[1] == second  # type: ignore[index]
    static = ("AddJoint(): This LinkJointGraph already has joint "
              "'sdformat_model_static_world_welds_to_link' (model instance 3)")
    names = {"table::link": first, "big_table::link": second}
    message, at = explain_drake_error(static, names, ["w", "d", "table", "big_table"]) or ("", None)
    assert at == second and message.startswith("'big_table::link' is <static>")
