"""mosaic-tabletop-extras: an example of a third-party mosaic-spec library.

* ``declarations.py``: the ``side_pick`` skill type as a ``SkillDeclaration`` (its
  params, roles and where its class lives), importable without Drake; the
  ``mosaic_spec.skills`` entry point of ``pyproject.toml`` names it.
* the class is the built-in edge pick (``builtin_skill("edge_pick").implementation``).
* ``skills/extras.yaml``, ``tasks/side_pick.yaml``: a library and a task, which other
  libraries can name as ``pkg:mosaic-tabletop-extras/skills/extras.yaml``.
"""

__all__: list[str] = []
