"""The push skill: ``skill.Push`` (the skill), ``executor.PushExecutor`` (pusher positions
to arm commands, in closed loop) and ``_private`` (what the skill, the executor and the
learning pipeline share).

The learning pipeline (the expert, demonstrations, the diffusion policy, training and
evaluation) lives in :mod:`mosaic_spec.learning.push`. Importing this package imports
nothing: the skill is imported when a task builds it.
"""

__all__: list[str] = []
