"""The README's Python example runs as written and names only the API's exports, and the
notebook tutorial (docs/tutorial.ipynb) executes and has its outputs committed."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

import mosaic_spec as ms

from ..conftest import REPO

TUTORIAL = REPO / "docs" / "tutorial.ipynb"


def _readme_example() -> str:
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Python", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    return block


def _names_used_on(module_alias: str, source: str) -> set[str]:
    return {node.attr for node in ast.walk(ast.parse(source))
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
            and node.value.id == module_alias}


def test_the_readme_example_names_only_exports_and_shows_the_core_of_the_api():
    example = _readme_example()
    used = _names_used_on("ms", example)
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    prose = set(re.findall(r"`ms\.(\w+)`", readme)) - {"__all__"}
    assert (used | prose) <= set(ms.__all__), sorted((used | prose) - set(ms.__all__))
    assert {"load_task", "solve", "bench"} <= used
    methods = {"issues", "explain", "save", "trajectory", "show", "to_csv"}
    assert methods <= {n.attr for n in ast.walk(ast.parse(example))
                       if isinstance(n, ast.Attribute)}


@pytest.mark.slow
def test_the_readme_example_runs_as_written(tmp_path: Path):
    # From the repository's folder, as the README's commands run; the plan goes to out/,
    # which git ignores.
    done = subprocess.run([sys.executable, "-c", _readme_example()], cwd=REPO,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "<Plan plate_at_edge: solved" in done.stdout, done.stdout
    assert done.stdout.count("plate_at_edge,mosaic,0,") == 1, done.stdout
    assert done.stdout.count("plate_at_edge,incremental_roadmap,0,") == 1, done.stdout
    assert "Traceback" not in done.stderr


def _outputs(notebook: dict) -> list[dict]:
    return [o for cell in notebook["cells"] if cell["cell_type"] == "code"
            for o in cell["outputs"]]


def test_the_tutorial_is_committed_with_its_outputs_and_plots():
    import nbformat

    notebook = nbformat.read(TUTORIAL, as_version=4)
    code = [c for c in notebook.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), "run every cell before commit"
    assert not [o for o in _outputs(notebook) if o["output_type"] == "error"]
    pictures = [o for o in _outputs(notebook) if "image/png" in o.get("data", {})]
    assert len(pictures) >= 2
    used = set().union(*(_names_used_on("ms", c.source) for c in code))
    assert used <= set(ms.__all__), sorted(used - set(ms.__all__))


# Executing the notebook is a whole kernel and five solves (about 45 s). The default run
# checks it statically above (outputs committed, no error, only exported names), runs
# the README's example, which goes through the same calls (load_task, solve, explain,
# trajectory, save, show, bench, to_csv), and tests/api/test_api.py each call on tasks of
# its own; this re-execution is for make test-all.
@pytest.mark.long
def test_the_tutorial_executes(tmp_path: Path):
    import nbformat
    from nbclient import NotebookClient

    notebook = nbformat.read(TUTORIAL, as_version=4)
    NotebookClient(notebook, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = _outputs(notebook)
    assert not [o for o in outputs if o["output_type"] == "error"]
    text = "".join(o.get("text", "") for o in outputs if o["output_type"] == "stream")
    assert "unknown key 'mas'" in text and "object_not_at_rest" in text
    assert "<Plan plate_off_the_edge: solved" in text
    assert "goal holds after the replay: True" in text
    assert len([o for o in outputs if "image/png" in o.get("data", {})]) >= 2
