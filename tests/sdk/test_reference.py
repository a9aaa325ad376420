"""docs/sdk-reference.md is the face as it is: rendered again, it is the committed page."""

from __future__ import annotations

from pathlib import Path

from mosaic_spec.sdk._reference import render_sdk_reference

PAGE = Path(__file__).resolve().parents[2] / "docs" / "sdk-reference.md"


def test_the_committed_sdk_reference_is_current():
    assert PAGE.read_text(encoding="utf-8") == render_sdk_reference(), (
        "docs/sdk-reference.md lags the code: python -m mosaic_spec.sdk._reference "
        "docs/sdk-reference.md")


def test_every_exported_name_has_a_section_with_words():
    import mosaic_spec.sdk as sdk

    page = render_sdk_reference()
    for name in sdk.__all__:
        assert f"### `{name}`" in page, name
    # The units a newcomer asked for: Grip's opening, a jaw's fields, SceneRef's values.
    assert "Every jaw to `opening_m` (metres from the centre)" in page
