"""The command line, end to end through Typer's CliRunner: validate, schema, show."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO, TASKS

BROKEN = sorted(
    p for d in (REPO / "tests" / "spec" / "broken", REPO / "tests" / "scene" / "broken")
    for p in d.iterdir()
    if p.name.endswith((".yaml", ".yaml.j2")) and p.read_text().startswith("# expect:")
)

runner = CliRunner()
SCHEMAS = REPO / "mosaic_spec" / "data" / "schemas"
HEADER_SCHEMA = "../mosaic_spec/data/schemas/task.schema.json"


def _expectation(path: Path) -> tuple[str, int, int]:
    code, where = path.read_text().splitlines()[0].removeprefix("# expect:").split()
    line, col = where.split(":")
    return code, int(line), int(col)


def test_the_corpus_covers_every_required_kind_of_breakage():
    codes = {_expectation(p)[0] for p in BROKEN}
    required = {"wrong_type", "unknown_key", "missing_field", "invalid_value", "duplicate_key",
                "object_not_at_rest", "start_in_collision", "home_out_of_limits",
                "path_outside_root", "template_unsafe", "forbidden_tag", "alias_bomb"}
    assert required <= codes, required - codes
    assert len(BROKEN) >= 12


@pytest.mark.parametrize("path", BROKEN, ids=lambda p: p.name)
def test_validate_reports_one_located_line_and_exits_1(path: Path):
    code, line, col = _expectation(path)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    issues = [ln for ln in result.output.splitlines() if not re.match(r"^\d+ valid", ln)]
    assert issues, result.output
    for issue in issues:
        assert re.match(rf"^{re.escape(str(path))}:\d+:\d+: \S", issue), issue
    as_json = runner.invoke(app, ["validate", "--format", "json", str(path)])
    assert as_json.exit_code == 1
    first = json.loads(as_json.stdout)["files"][0]["issues"][0]
    assert (first["code"], first["line"], first["column"]) == (code, line, col), first


def test_the_shipped_tasks_and_libraries_are_valid():
    result = runner.invoke(app, ["validate", str(TASKS), str(SCHEMAS.parent / "skills")])
    assert result.exit_code == 0, result.output


def test_usage_errors_exit_2(tmp_path: Path):
    assert runner.invoke(app, ["validate", str(tmp_path / "missing.yaml")]).exit_code == 2
    assert runner.invoke(app, ["validate", "--format", "xml", str(TASKS)]).exit_code == 2


def test_committed_schemas_are_in_sync():
    result = runner.invoke(app, ["schema", "--check", "--out", str(SCHEMAS),
                                 "--reference", str(REPO / "docs" / "spec-reference.md")])
    assert result.exit_code == 0, result.output


def test_shipped_tasks_name_their_schema():
    for task in TASKS.glob("*.yaml"):
        first = task.read_text().splitlines()[0]
        assert first == f"# yaml-language-server: $schema={HEADER_SCHEMA}", task


def test_show_prints_the_compiled_scene_and_its_timing():
    result = runner.invoke(app, ["show", "--timing", str(TASKS / "plate_transport.yaml")])
    assert result.exit_code == 0, result.output
    assert "joint elbow_joint" in result.output and "bin_interior" in result.output
    assert re.search(r"compile \d+\.\d+ s", result.output)


def test_check_jsonschema_accepts_the_shipped_tasks():
    tasks = sorted(str(p) for p in TASKS.glob("*.yaml"))
    cmd = [sys.executable, "-m", "check_jsonschema", "--schemafile",
           str(SCHEMAS / "task.schema.json"), *tasks]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def _check_jsonschema(schema: Path, *files: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "check_jsonschema", "--schemafile",
                           str(schema), *map(str, files)], capture_output=True, text=True)


def test_the_library_schema_types_every_builtin_param_by_the_skills_type(tmp_path: Path):
    from mosaic_spec.skills.declarations import BUILTIN_SKILLS

    schema = json.loads((SCHEMAS / "skill_library.schema.json").read_text())
    defs = schema["$defs"]
    for name, declaration in BUILTIN_SKILLS.items():
        typed = defs[f"params_of_{name}"]
        assert set(typed["properties"]) == set(declaration.params.model_fields), name
        assert typed["additionalProperties"] is False
        for field, prop in typed["properties"].items():
            assert prop.get("description"), (name, field)
            assert "type" in prop or "anyOf" in prop or "enum" in prop, (name, field)
    overhang = defs["params_of_edge_pick"]["properties"]["overhang_m"]
    assert overhang["type"] == "array" and "metres" in overhang["description"]
    shipped = SCHEMAS.parent / "skills" / "tabletop.yaml"
    assert _check_jsonschema(SCHEMAS / "skill_library.schema.json", shipped).returncode == 0
    bad = tmp_path / "bad.yaml"
    bad.write_text("library: bad\nskills:\n  pick:\n    type: edge_pick\n    roles: [generator]\n"
                   "    params: {overhang_m: 0.07, lift_m: high}\n")
    done = _check_jsonschema(SCHEMAS / "skill_library.schema.json", bad)
    assert done.returncode == 1, done.stdout
    assert "overhang_m" in done.stdout and "lift_m" in done.stdout
    # A type the schema does not know (a plug-in installed later) keeps free params.
    bad.write_text("library: other\nskills:\n  s:\n    type: not_known_yet\n"
                   "    roles: [generator]\n    params: {anything: 1}\n")
    assert _check_jsonschema(SCHEMAS / "skill_library.schema.json", bad).returncode == 0


def test_mosaic_schema_types_installed_plugins_params_but_not_in_the_shipped_folder(
        tmp_path: Path):
    from mosaic_spec.registry import SKILLS, SkillDeclaration
    from mosaic_spec.sdk import SkillParams

    class SuctionParams(SkillParams):
        vacuum_kpa: float = 60.0
        """Suction, kilopascals."""

    declared = SkillDeclaration("nowhere:Suction", SuctionParams, ("generator",))
    with SKILLS.registered("test_suction", declared, "test-suction 1.0 (entry point)"):
        assert runner.invoke(app, ["schema", "--out", str(tmp_path)]).exit_code == 0
        written = json.loads((tmp_path / "skill_library.schema.json").read_text())
        assert "vacuum_kpa" in written["$defs"]["params_of_test_suction"]["properties"]
        assert runner.invoke(app, ["schema", "--no-plugins", "--out", str(tmp_path)]
                             ).exit_code == 0
        written = json.loads((tmp_path / "skill_library.schema.json").read_text())
        assert "params_of_test_suction" not in written["$defs"]
        # The shipped folder holds the built-ins only, whatever is installed.
        checked = runner.invoke(app, ["schema", "--check", "--out", str(SCHEMAS)])
        assert checked.exit_code == 0, checked.output
