"""mosaic-slide: an example skill written on the face for skill authors alone.

* ``declarations.py``: the ``slide`` skill type as a ``SkillDeclaration`` (params, roles,
  parameter space), importable without Drake; the ``mosaic_spec.skills`` entry point of
  ``pyproject.toml`` names it.
* ``slide.py``: the class, a ``Connector`` that plans each leg as a motion table
  (``compose``) and simulates it (``context.rollout``).
* ``skills/slide.yaml``, ``tasks/tray_to_corner.yaml``: a library and a task that the
  built-in skills cannot solve, which others can name as
  ``pkg:mosaic-slide/tasks/tray_to_corner.yaml``.
"""

__all__: list[str] = []
