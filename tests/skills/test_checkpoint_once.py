"""A checkpoint that passed its check is not checked again while its content is the same
(so validate need not import torch every run); a changed file is checked again."""

from __future__ import annotations

from pathlib import Path

import pytest

from mosaic_spec.errors import CheckpointError
from mosaic_spec.skills import checkpoints


def test_a_passing_checkpoint_is_checked_once_per_content(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("MOSAIC_SPEC_CACHE_DIR", str(tmp_path / "cache"))
    calls: list[bytes] = []

    def check(path: Path) -> None:
        calls.append(path.read_bytes())
        if path.read_bytes() != b"good":
            raise CheckpointError("not a checkpoint", code="bad_checkpoint")

    monkeypatch.setattr(checkpoints, "_checker", lambda reference: check)
    file = tmp_path / "policy.pt"
    file.write_bytes(b"good")
    checkpoints._check_once("pkg:check", file)
    checkpoints._check_once("pkg:check", file)
    assert calls == [b"good"]
    file.write_bytes(b"bad!")
    for _ in range(2):  # a failure is not remembered
        with pytest.raises(CheckpointError):
            checkpoints._check_once("pkg:check", file)
    assert calls == [b"good", b"bad!", b"bad!"]
    file.write_bytes(b"good")  # the same content again, under another checker: checked
    checkpoints._check_once("pkg:other_check", file)
    assert len(calls) == 4
