"""The built-in skills, written on the face for skill authors (:mod:`mosaic_spec.sdk`).

``pick`` (``edge_pick``), ``transport``, ``rearrange`` and ``push`` (``push.skill``),
each declared in ``declarations`` (params, roles, parameter spaces, without Drake);
``checkpoints`` checks the files a task's skills load. A skill is registered by its
declaration only. Importing this package imports none of them, nor pydrake or torch;
the base classes and types a skill is written against are in :mod:`mosaic_spec.sdk`.
"""

__all__: list[str] = []
