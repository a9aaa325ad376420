"""The planner boundary's values (mosaic_spec/results.py): a skill's id."""

from __future__ import annotations

import pytest

from mosaic_spec.results import SkillId


@pytest.mark.parametrize(("skill_id", "spelt"), [
    (SkillId("transport", "can"), "transport[can]"),
    (SkillId("pick"), "pick"),
])
def test_an_id_is_spelt_as_plan_files_spell_it_and_read_back(skill_id: SkillId, spelt: str):
    assert str(skill_id) == spelt and f"{skill_id:<16}|" == f"{spelt:<16}|"
    assert SkillId.parse(spelt) == skill_id and hash(SkillId.parse(spelt)) == hash(skill_id)


def test_ids_are_values_ordered_as_their_spelling():
    ids = [SkillId("transport", "plate"), SkillId("pick"), SkillId("transport", "can"),
           SkillId("transport")]
    assert [str(i) for i in sorted(ids)] == sorted(str(i) for i in ids)
    assert SkillId("transport", "can") != SkillId("transport") and len(set(ids)) == 4
    with pytest.raises(AttributeError):
        ids[0].object = "can"  # type: ignore[misc]


def test_a_crash_is_located_at_the_skills_own_line_not_inside_a_library():
    from pydantic import BaseModel

    from mosaic_spec.results import SkillCrash

    class Params(BaseModel):
        width_m: float

    def skill_code() -> None:
        Params(width_m="wide")  # type: ignore[arg-type]  (the skill's bug)

    try:
        skill_code()
    except ValueError as exc:
        crash = SkillCrash.of(exc)
    own = f"{__file__}:{skill_code.__code__.co_firstlineno + 1}"
    assert crash.where.startswith(own + " (raised in "), crash.where
    assert "pydantic" in crash.where
    try:
        {}["missing"]
    except KeyError as exc:
        crash, line = SkillCrash.of(exc), exc.__traceback__.tb_lineno  # type: ignore[union-attr]
    assert crash.where == f"{__file__}:{line}"
