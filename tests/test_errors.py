"""The error hierarchy: every class has a stable code, and a location where there is one."""

from __future__ import annotations

import pickle

import pytest

from mosaic_spec import errors
from mosaic_spec.errors import (
    CheckpointError,
    ConfigError,
    Issue,
    Location,
    MosaicError,
    PlanFileError,
    PluginError,
    SceneError,
    SolveStopped,
    SpecError,
)

CLASSES = [MosaicError, SpecError, SceneError, ConfigError, PluginError, CheckpointError,
           PlanFileError, SolveStopped]


def test_every_class_is_drawn_in_the_docstring_with_its_code() -> None:
    doc = errors.__doc__ or ""
    exported = {getattr(errors, n) for n in errors.__all__}
    subclasses = {c for c in exported if isinstance(c, type) and issubclass(c, MosaicError)}
    assert subclasses == set(CLASSES)
    for cls in CLASSES:
        assert f"{cls.__name__} " in doc and f" {cls.code}" in doc, cls
    assert len({cls.code for cls in CLASSES}) == len(CLASSES)


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_the_code_is_the_class_code_unless_the_raise_names_one(cls: type[MosaicError]) -> None:
    assert cls("what went wrong").code == cls.code
    assert cls("what went wrong", code="specific").code == "specific"
    assert cls("what went wrong").location is None


def test_a_location_goes_in_front_of_the_message() -> None:
    where = Location("task.yaml", 3, 7)
    error = SceneError("Drake rejected it", code="directives_rejected", location=where)
    assert str(error) == "task.yaml:3:7: Drake rejected it"
    assert error.message == "Drake rejected it"
    assert error.location == where


def test_a_spec_error_takes_the_code_and_place_of_its_issues() -> None:
    where = Location("task.yaml", 2, 1)
    one = SpecError.single("unknown_key", "unknown key 'x'", where)
    assert (one.code, one.location) == ("unknown_key", where)
    assert str(one) == "task.yaml:2:1: unknown key 'x'"
    two = SpecError(issues=[Issue("a", "first"), Issue("b", "second", where)])
    assert (two.code, two.location) == ("invalid_spec", where)
    assert str(two) == "first\ntask.yaml:2:1: second"


def test_a_checkpoint_error_is_a_plugin_error() -> None:
    assert issubclass(CheckpointError, PluginError)


def test_errors_survive_pickling_to_a_worker_and_back() -> None:
    error = ConfigError("push needs a cylinder object", code="needs_cylinder",
                        location=Location("lib.yaml", 4, 5))
    back = pickle.loads(pickle.dumps(error))
    assert (type(back), str(back), back.code, back.location, back.message) == (
        ConfigError, str(error), "needs_cylinder", error.location, error.message)
