"""The one reader of every YAML file: tasks, libraries, params files, robot descriptions,
Drake directives files (nested ones too).

::

    read_yaml_file(path, what=...)
    ├── a regular file only (not a pipe, a device or a folder), at most MOSAIC_MAX_YAML_BYTES
    ├── UTF-8 (a BOM is allowed); a byte that is not UTF-8 is located at its line
    └── parse_yaml: one alias cap, one value cap, duplicate keys refused with both places,
        YAML 1.2 core scalars (``1e-3`` a number, ``yes`` a string), Drake's local tags
        (``!Rpy``) only where Drake reads them

A file read here can neither hang a command (a FIFO is refused before it is opened,
``/dev/zero`` is read no further than the cap) nor exhaust its memory (an alias bomb
stops at the value cap, whatever file it is in). Plan files are JSON and are read by
:mod:`mosaic_spec.runtime.plan_file` under the same byte cap (:func:`read_capped`).
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mosaic_spec.errors import Location, SpecError
from mosaic_spec.spec._yaml import KeyPath, parse_yaml

__all__ = ["BYTES_ENV", "MAX_BYTES", "YamlFile", "decode_text", "max_bytes", "read_capped",
           "read_text", "read_yaml_file"]

MAX_BYTES = 256 << 10
"""Largest YAML file read by default, bytes (256 KiB): the largest shipped task is 3 kB, a
generated 50-object clutter task 20 kB. Measured: PyYAML (pure Python) composes 1.1 MB of
small mappings in 18 s on this machine, so 256 KiB stays under 5 s."""

BYTES_ENV = "MOSAIC_MAX_YAML_BYTES"
"""The environment variable that raises :data:`MAX_BYTES`."""


def max_bytes(default: int = MAX_BYTES, env: str = BYTES_ENV) -> int:
    """The byte cap: ``env`` if it is set to a positive whole number, else ``default``."""
    text = os.environ.get(env, "").strip()
    return int(text) if text.isdigit() and int(text) > 0 else default


@dataclass(frozen=True)
class YamlFile:
    """One YAML file read: its values, and where each value and key starts.

    Attributes:
        data: The document's value (None for an empty file).
        values: The start of every value by key path (the empty path: the document).
        keys: The start of every mapping key by key path.
    """

    data: Any
    values: dict[KeyPath, Location]
    keys: dict[KeyPath, Location]


def read_capped(path: Path, *, what: str, cap: int | None = None, env: str = BYTES_ENV,
                code: str = "file_not_found") -> bytes:
    """The bytes of a regular file of at most ``cap`` bytes (:func:`max_bytes` by default).

    Args:
        path: The file.
        what: What it is, for messages (``task``, ``directives file``).
        cap: The most bytes read; None for :func:`max_bytes` of ``env``.
        env: The environment variable that raises the cap, named in the message.
        code: The issue code for a file that cannot be read at all.

    Raises:
        SpecError: ``code`` for a missing or unreadable file, ``not_a_file`` for a folder, a
            pipe or a device, ``file_too_large`` for one over the cap; located at the file.
    """
    limit = max_bytes(env=env) if cap is None else cap
    where = Location(str(path))
    try:
        info = os.stat(path)
    except OSError as error:
        raise SpecError.single(code, f"cannot read the {what} {path}: {error.strerror}; "
                               "check that it is a readable file", where) from error
    if not stat.S_ISREG(info.st_mode):
        raise SpecError.single("not_a_file", f"the {what} {path} is not a regular file (a "
                               "folder, a pipe or a device); name a file", where)
    if info.st_size > limit:
        raise SpecError.single("file_too_large", _too_large(what, info.st_size, limit, env),
                               where)
    try:
        # Opened without blocking, in case the file was swapped for a pipe since the stat.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as stream:
            data = stream.read(limit + 1)
    except OSError as error:
        raise SpecError.single(code, f"cannot read the {what} {path}: {error.strerror}; "
                               "check that it is a readable file", where) from error
    if len(data) > limit:
        raise SpecError.single("file_too_large", _too_large(what, len(data), limit, env), where)
    return data


def _too_large(what: str, size: int, limit: int, env: str) -> str:
    return (f"the {what} is larger than {limit} bytes (at least {size}); a spec needs far "
            f"less, so check that this is the file meant (set {env} to raise the cap)")


def decode_text(data: bytes, file: str) -> str:
    """UTF-8 text (a BOM dropped), or a ``bad_encoding`` error at the first bad byte's line."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        hint = (" (it looks like UTF-16: save it as UTF-8)"
                if data[:2] in (b"\xff\xfe", b"\xfe\xff") else "")
        raise SpecError.single(
            "bad_encoding", f"byte {data[error.start]:#04x} is not UTF-8{hint}; save the "
            "file as UTF-8 text", Location(file, line, column)) from error


def read_text(path: Path, *, what: str, code: str = "file_not_found") -> str:
    """A spec file's text, capped and decoded as :func:`read_yaml_file` reads it."""
    return decode_text(read_capped(Path(path), what=what, code=code), str(path))


def read_yaml_file(path: Path, *, what: str, tags_below: KeyPath | None = None,
                   code: str = "file_not_found") -> YamlFile:
    """Reads one YAML file under every cap, with the positions of its values and keys.

    Args:
        path: The file.
        what: What it is, for messages.
        tags_below: Where Drake reads the values (``("directives",)`` for a ``.dmd.yaml``
            file), so that its mappings may carry Drake's tags; None: nowhere.
        code: The issue code for a file that cannot be read.

    Raises:
        SpecError: The file cannot be read, is too large, is not UTF-8, or is not safe,
            well-formed YAML within the caps; every problem located.
    """
    text = read_text(path, what=what, code=code)
    data, values, keys = parse_yaml(text, str(path), tags_below=tags_below)
    return YamlFile(data, values, keys)
