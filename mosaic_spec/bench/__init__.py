"""Benchmarks: skill statistics (``skills``), planner sweeps (``sweep``), their report
(``report``) and the Ray executor (``ray_executor``). Import the submodules; this package
imports nothing, so that ``mosaic --help`` stays fast."""

__all__: list[str] = []
