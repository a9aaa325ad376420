"""Template variables from files, and a family's rendered text (``--params``, ``template``).

A ``--params`` file is a YAML mapping; each value reaches the template as the YAML it
spells, exactly as a ``--set`` value does, so lists and mappings survive the trip.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

from mosaic_spec.errors import Issue, Location, SpecError

__all__ = ["load_params_file", "render_task_template"]


def load_params_file(path: Path) -> dict[str, str]:
    """Reads a ``--params`` file: a YAML mapping of template variables.

    Args:
        path: The file.

    Returns:
        ``name -> value``, each value spelled as YAML (JSON text), as ``--set`` gives them; so
        a list or a mapping in the file reaches the template as one.

    Raises:
        SpecError: ``bad_params_file`` (unreadable, not a mapping, or a name a template cannot
            use), located at ``file:line:col``.
    """
    from mosaic_spec.spec._yaml_files import read_yaml_file

    file = str(path)
    read = read_yaml_file(Path(path), what="params file", code="bad_params_file")
    data, values, keys = read.data, read.values, read.keys
    if not isinstance(data, dict):
        raise SpecError.single("bad_params_file", "a params file is a mapping of template "
                               "variables, e.g. 'n_obstacles: 4'", values.get(()) or
                               Location(file, 1, 1))
    bad = [Issue("bad_params_file", f"'{name}' is no template variable name; use letters, "
                 "digits and '_', not starting with a digit", keys.get((name,)))
           for name in data if not (isinstance(name, str) and name.isidentifier())]
    if bad:
        raise SpecError(issues=bad)
    return {name: json.dumps(value) for name, value in data.items()}


def render_task_template(path: Path, variables: Mapping[str, str]) -> str:
    """The text a task family renders to, as ``load_task`` would parse it.

    Args:
        path: The ``.yaml.j2`` file (a plain ``.yaml`` comes back as it is).
        variables: ``--set`` and ``--params`` values; names left out take the template's
            defaults (``{{ n | default(3) }}``).

    Raises:
        SpecError: The file cannot be read, or the template fails (located).
    """
    from mosaic_spec.spec._template import render_template
    from mosaic_spec.spec._yaml_files import read_text

    text = read_text(Path(path), what="task family")
    if not Path(path).name.endswith(".j2"):
        return text
    return render_template(text, str(path), variables)[0]
