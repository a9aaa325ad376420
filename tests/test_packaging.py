"""Libraries from packages: ``pkg:`` references, the wheel, and the example library.

The wheel test builds mosaic-spec's wheel, installs it (not editable) into a fresh
venv and solves a task whose skill library is ``pkg:mosaic-spec/...`` inside that
install. Torch and Drake are too big to install again, so the fresh venv sees this
venv's site-packages through a ``.pth`` file; its own site-packages come first, so
``mosaic_spec`` is imported from the wheel (asserted), and this venv's editable
install of the repository, whose finder hook only runs from its own ``.pth``, is
never active there.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from .conftest import REPO

pytestmark = pytest.mark.slow
runner = CliRunner()
EXAMPLE = REPO / "examples" / "mosaic-tabletop-extras"


def _task_text(skills: str) -> str:
    """The task ``mosaic init`` writes (a plate at the bin-side edge), with another library."""
    from mosaic_spec import scaffold

    task = scaffold._TASK.replace("{{", "{").replace("}}", "}")
    return task.replace("skills: ../skills/library.yaml", f"skills: {skills}")


@pytest.mark.parametrize(("reference", "expected"), [
    ("pkg:no-such-distribution/skills/x.yaml",
     "no installed Python distribution is named 'no-such-distribution'"),
    ("pkg:mosaic-spek/data/skills/tabletop.yaml", "did you mean 'pkg:mosaic-spec/...'?"),
    ("pkg:mosaic-spec/data/skills/tabeltop.yaml",
     "did you mean 'pkg:mosaic-spec/data/skills/tabletop.yaml'?"),
    ("pkg:mosaic-spec/../tasks/plate_transport.yaml", "outside the distribution 'mosaic-spec'"),
    ("extpkg:skills/x.yaml", "did you mean 'pkg:extpkg/skills/x.yaml'?"),
])
def test_a_bad_pkg_reference_is_one_located_line(tmp_path: Path, reference: str, expected: str):
    (tmp_path / ".mosaic-root").write_text("")
    task = tmp_path / "task.yaml"
    task.write_text(_task_text(reference))
    line = _task_text(reference).splitlines().index(f"skills: {reference}") + 1
    result = runner.invoke(app, ["validate", "--no-scene", str(task)])
    assert result.exit_code == 1
    problems = [ln for ln in result.output.splitlines() if not ln.endswith(" invalid")]
    assert len(problems) == 1 and problems[0].startswith(f"{task}:{line}:9: "), result.output
    assert expected in problems[0] and "Traceback" not in result.output


def test_extends_and_skills_resolve_inside_a_distribution(tmp_path: Path):
    (tmp_path / ".mosaic-root").write_text("")
    (tmp_path / "lib.yaml").write_text("library: mine\n"
                                       "extends: pkg:mosaic-spec/data/skills/tabletop.yaml\n")
    (tmp_path / "task.yaml").write_text(_task_text("lib.yaml"))
    from mosaic_spec.spec.loader import load_task

    loaded = load_task(tmp_path / "task.yaml")
    assert set(loaded.task.library().skills) >= {"push", "pick", "transport"}
    # The checkpoint named inside the packaged library resolves beside it, in the package.
    checkpoint = loaded.resolve("push_policy.pt", key_path=("skills", "skills", "push",
                                                             "params", "checkpoint"))
    assert checkpoint == REPO / "mosaic_spec" / "data" / "skills" / "push_policy.pt"


def _build_wheel(tmp_path: Path) -> Path:
    """The wheel of this source tree, built from a copy (pip would write build/ here)."""
    source = tmp_path / "src"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, source / name)
    shutil.copytree(REPO / "mosaic_spec", source / "mosaic_spec",
                    ignore=shutil.ignore_patterns("__pycache__"))
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "-w", str(tmp_path / "dist"),
                           str(source)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return next((tmp_path / "dist").glob("mosaic_spec-*.whl"))


# Long (22 s): the wheel is built and installed again; the default run keeps the example
# library's install and solve below.
@pytest.mark.long
def test_the_wheel_installs_and_solves_a_task_naming_its_library(tmp_path: Path):
    wheel = _build_wheel(tmp_path)
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"mosaic_spec/data/skills/tabletop.yaml", "mosaic_spec/data/skills/push_policy.pt",
            "mosaic_spec/data/schemas/task.schema.json"} <= names

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = subprocess.run([str(python), "-c", "import sysconfig; "
                              "print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    (Path(purelib) / "_heavy_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--no-deps", "--no-index",
                    str(wheel)], check=True)

    work = tmp_path / "work"
    work.mkdir()
    (work / ".mosaic-root").write_text("")
    (work / "task.yaml").write_text(_task_text("pkg:mosaic-spec/data/skills/tabletop.yaml"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = subprocess.run([str(python), "-c", "import mosaic_spec; print(mosaic_spec.__file__)"],
                           capture_output=True, text=True, cwd=work, env=env, check=True)
    assert Path(where.stdout.strip()).is_relative_to(Path(purelib)), where.stdout
    solved = subprocess.run([str(venv / "bin" / "mosaic"), "solve", "task.yaml", "--quiet",
                             "--out", "plan.json"], capture_output=True, text=True, cwd=work,
                            env=env, timeout=600)
    assert solved.returncode == 0, solved.stdout + solved.stderr
    assert "solved" in solved.stdout + solved.stderr and (work / "plan.json").is_file()


def test_the_example_library_is_listed_and_its_task_solves(tmp_path: Path):
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        distribution("mosaic-tabletop-extras")
    except PackageNotFoundError:
        pytest.fail("the example library is not installed; `make setup` installs it "
                    f"(pip install --no-deps {EXAMPLE})")
    listed = runner.invoke(app, ["skills", "list", "--format", "json"])
    assert listed.exit_code == 0, listed.output
    assert "side_pick" in listed.output and "mosaic-tabletop-extras 0.1.0" in listed.output
    plan = tmp_path / "plan.json"
    # The task as installed (not the source in examples/): its library is found beside it.
    solved = runner.invoke(app, ["solve", str(_installed_example_task()), "--quiet",
                                 "--out", str(plan)])
    assert solved.exit_code == 0, solved.output
    assert '"skill": "pick"' in plan.read_text()


def _installed_example_task() -> Path:
    from mosaic_spec.spec._paths import resolve_pkg_reference

    return resolve_pkg_reference("pkg:mosaic-tabletop-extras/tasks/side_pick.yaml")


def test_the_command_line_takes_a_task_by_its_pkg_name():
    named = "pkg:mosaic-spec/data/skills/tabletop.yaml"
    checked = runner.invoke(app, ["validate", named])
    assert checked.exit_code == 0, checked.output
    assert "tabletop.yaml (library)" in checked.output
    wrong = runner.invoke(app, ["validate", "pkg:mosaic-spek/data/skills/tabletop.yaml"])
    assert wrong.exit_code == 2 and "did you mean 'pkg:mosaic-spec/...'?" in wrong.output
