"""One YAML reader for every file: the caps and the checks hold whichever file they are in.

Each hostile file is written here, in its own library root: an alias bomb in a Drake
directives file, a key given twice there, a pipe, an oversized file, UTF-16 text.
Each must be refused in one located line, never a hang or a traceback.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mosaic_spec.errors import SpecError
from mosaic_spec.spec._yaml_files import read_yaml_file
from mosaic_spec.spec.loader import load_params_file, load_task
from mosaic_spec.validation import ValidationReport, validate_file

from ..conftest import REPO

BASE = REPO / "tests" / "scene" / "broken" / "base.yaml"


def _bomb(levels: int = 7) -> str:
    """``levels`` levels of ten aliases each: 10**levels leaves from a few hundred bytes."""
    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]" for i in range(1, levels + 1)]
    lines.append("directives:\n  - add_frame: {name: f, X_PF: {base_frame: world}}")
    return "\n".join(lines) + "\n"


def _task(root: Path, directives: str) -> Path:
    """A valid task of the corpus's base scene, in its own root, naming ``directives``."""
    (root / ".mosaic-root").write_text("")
    (root / "base.yaml").write_text(BASE.read_text())
    task = root / "task.yaml"
    task.write_text(f"extends: base.yaml\nname: hostile\nscene:\n  directives: {directives}\n")
    return task


def _only(report: ValidationReport) -> str:
    assert len(report.issues) == 1, [str(i) for i in report.issues]
    return str(report.issues[0])


def test_an_alias_bomb_in_a_directives_file_is_one_line_in_that_file(tmp_path: Path):
    (tmp_path / "bomb.dmd.yaml").write_text(_bomb())
    start = time.perf_counter()
    line = _only(validate_file(_task(tmp_path, "bomb.dmd.yaml")))
    assert time.perf_counter() - start < 10
    # The cap stops at l4 (10**5 leaves), the key that holds it.
    assert line.startswith(f"{tmp_path / 'bomb.dmd.yaml'}:5:1: "), line
    assert "alias bomb" in line and "MOSAIC_MAX_YAML_VALUES" in line
    # Named on its own, the file says the same.
    assert _only(validate_file(tmp_path / "bomb.dmd.yaml")) == line


def test_solve_refuses_the_alias_bomb_within_20_s_and_1_gib(tmp_path: Path):
    (tmp_path / "bomb.dmd.yaml").write_text(_bomb())
    task = _task(tmp_path, "bomb.dmd.yaml")

    def cap_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    mosaic = Path(sys.executable).with_name("mosaic")
    done = subprocess.run([str(mosaic), "solve", str(task), "--time-limit", "5", "--out",
                           str(tmp_path / "plan.json"), "--quiet"], capture_output=True,
                          text=True, timeout=20, preexec_fn=cap_memory, cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "alias bomb" in lines[0], done.stderr
    assert lines[0].startswith(f"{tmp_path / 'bomb.dmd.yaml'}:5:1: ")
    assert "Traceback" not in done.stderr + done.stdout


def test_a_small_alias_in_a_directives_file_is_fine(tmp_path: Path):
    (tmp_path / "ok.dmd.yaml").write_text("""\
directives:
  - add_frame: {name: a, X_PF: &up {base_frame: world, translation: [0, 0, 1]}}
  - add_frame: {name: b, X_PF: *up}
""")
    report = validate_file(_task(tmp_path, "ok.dmd.yaml"))
    assert report.ok, [str(i) for i in report.issues]
    # An anchor beside the list is a key Drake refuses: said in the file, at the key.
    (tmp_path / "ok.dmd.yaml").write_text("up: &up {base_frame: world}\ndirectives:\n"
                                          "  - add_frame: {name: a, X_PF: *up}\n")
    line = _only(validate_file(_task(tmp_path, "ok.dmd.yaml")))
    assert line.startswith(f"{tmp_path / 'ok.dmd.yaml'}:1:1: unknown top-level key 'up'"), line


def test_a_key_given_twice_in_a_directives_file_names_both_places(tmp_path: Path):
    (tmp_path / "twice.dmd.yaml").write_text("""\
directives:
  - add_frame:
      name: a
      X_PF: {base_frame: world}
      name: b
""")
    line = _only(validate_file(_task(tmp_path, "twice.dmd.yaml")))
    assert line.startswith(f"{tmp_path / 'twice.dmd.yaml'}:5:7: duplicate key 'name'"), line
    assert "already given on line 3" in line
    assert "Node::Add" not in line  # not Drake's words, at the task's line


@pytest.mark.parametrize(("text", "code", "where"), [
    ("a: 1\na: 2\n", "duplicate_key", "2:1"),
    (_bomb(6).replace("directives:\n  - add_frame: {name: f, X_PF: {base_frame: world}}\n",
                      ""), "alias_bomb", "5:1"),
    ("n: !!python/object/apply:os.system [ls]\n", "forbidden_tag", "1:4"),
    ("n: !Rpy {deg: [0, 0, 0]}\n", "forbidden_tag", "1:4"),  # Drake's tags: directives only
])
def test_a_params_file_goes_through_the_same_reader(tmp_path: Path, text: str, code: str,
                                                    where: str):
    params = tmp_path / "params.yaml"
    params.write_text(text)
    with pytest.raises(SpecError) as caught:
        load_params_file(params)
    [issue] = caught.value.issues
    assert issue.code == code and str(issue).startswith(f"{params}:{where}: "), str(issue)


def test_a_pipe_is_refused_before_it_is_opened(tmp_path: Path):
    (tmp_path / ".mosaic-root").write_text("")
    fifo = tmp_path / "task.yaml"
    os.mkfifo(fifo)
    start = time.perf_counter()
    line = _only(validate_file(fifo))
    assert time.perf_counter() - start < 5
    assert "is not a regular file" in line and line.startswith(str(fifo)), line
    # Named as a directives file too: the task says where it names it.
    (tmp_path / "lib").mkdir()
    os.mkfifo(tmp_path / "lib" / "scene.dmd.yaml")
    line = _only(validate_file(_task(tmp_path / "lib", "scene.dmd.yaml")))
    assert "is not a regular file" in line and line.startswith(str(tmp_path / "lib")), line


def test_a_file_over_the_byte_cap_says_the_cap_and_how_to_raise_it(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    task = _task(tmp_path, "[]")
    monkeypatch.setenv("MOSAIC_MAX_YAML_BYTES", "50")
    line = _only(validate_file(task))
    assert "larger than 50 bytes" in line and "MOSAIC_MAX_YAML_BYTES" in line
    monkeypatch.setenv("MOSAIC_MAX_YAML_BYTES", str(1 << 20))
    assert load_task(task).task.name == "hostile"


def test_utf16_text_is_refused_at_its_first_byte_with_a_hint(tmp_path: Path):
    task = _task(tmp_path, "[]")
    task.write_bytes(task.read_text().encode("utf-16"))
    line = _only(validate_file(task))
    assert line.startswith(f"{task}:1:1: ") and "UTF-16" in line, line


def test_directives_file_scalars_are_yaml_1_2_as_drake_reads_them(tmp_path: Path):
    path = tmp_path / "s.dmd.yaml"
    path.write_text("directives:\n  - add_frame: {name: yes, X_PF: {base_frame: world, "
                    "translation: [1e-3, 0, .5]}}\n")
    data = read_yaml_file(path, what="directives file", tags_below=("directives",)).data
    frame = data["directives"][0]["add_frame"]
    assert frame["name"] == "yes"
    assert frame["X_PF"]["translation"] == [0.001, 0, 0.5]


def test_a_template_whose_loops_write_nothing_stops_at_its_deadline(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    from mosaic_spec.spec import _template

    monkeypatch.setattr(_template, "MAX_RENDER_S", 0.5)
    (tmp_path / ".mosaic-root").write_text("")
    family = tmp_path / "family.yaml.j2"
    family.write_text("name: t\n{% for i in range(100000) %}{% for j in range(100000) %}"
                      "{% endfor %}{% endfor %}\n")
    start = time.perf_counter()
    line = _only(validate_file(family))
    assert time.perf_counter() - start < 5
    assert line.startswith(f"{family}:2:") and "ran longer than 0.5 s" in line, line
    assert sys.gettrace() is None or "coverage" in repr(sys.gettrace())
