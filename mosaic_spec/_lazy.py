"""Lazy package exports: a package names its public API without importing its submodules.

Several packages (``scene``, ``motion``, ``bench``, ...) export names whose modules
import pydrake, torch or matplotlib. Importing those eagerly would make ``mosaic
--help`` and ``mosaic validate --no-scene`` pay for Drake, so a package instead
declares where each name lives and imports it on first use.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_getattr"]


def lazy_getattr(package: str, home_of: Mapping[str, str]) -> Callable[[str], Any]:
    """A module-level ``__getattr__`` that imports each exported name from its home.

    Args:
        package: The package's ``__name__``, for the error message.
        home_of: Exported name -> the module that defines it.
    """

    def __getattr__(name: str) -> Any:
        if name not in home_of:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(home_of[name]), name)

    return __getattr__
