"""mosaic-toppick: an example generator skill written on the face for skill authors alone.

* ``declarations.py``: the ``top_pick`` skill type as a ``SkillDeclaration`` (params with
  their fit test, roles, parameter space, the checkpoint it loads), importable without
  Drake; the ``mosaic_spec.skills`` entry point of ``pyproject.toml`` names it.
* ``grasps.py``: the grasp table, the checkpoint file the skill loads, read and checked
  without Drake.
* ``top_pick.py``: the class, a ``Generator`` that proposes islands and plans the pick as
  a motion table.
* ``skills/toppick.yaml`` with ``skills/grasps.json``, and ``tasks/pack_the_bin.yaml``: a
  library (top_pick with the built-in transport) and a task of three objects, two that
  top_pick fits and one it does not, which others can name as
  ``pkg:mosaic-toppick/tasks/pack_the_bin.yaml``.
"""

__all__: list[str] = []
