"""docs/writing-a-skill.md shows the example distributions as they are: every code block
marked ``file=PATH`` is a piece of that file, the pieces of a file are the whole file in
order, and every file of ``examples/mosaic-slide`` (part 1, a connector) and of
``examples/mosaic-toppick`` (part 2, a generator with a checkpoint) is shown."""

from __future__ import annotations

import re
from collections import defaultdict

from ..conftest import REPO

DOC = REPO / "docs" / "writing-a-skill.md"
EXAMPLES = (REPO / "examples" / "mosaic-slide", REPO / "examples" / "mosaic-toppick")
BLOCK = re.compile(r"^```(\w+) file=(\S+)\n(.*?)^```", re.S | re.M)


def _blank_runs_collapsed(text: str) -> str:
    """Text with runs of blank lines as one: the page splits a file at blank lines, and
    its blocks are joined with one."""
    return re.sub(r"\n(?:[ \t]*\n)+", "\n\n", text.strip("\n"))


def test_the_tutorial_code_is_the_example_files():
    pieces: dict[str, list[str]] = defaultdict(list)
    for _kind, path, body in BLOCK.findall(DOC.read_text(encoding="utf-8")):
        pieces[path].append(body)
    shown = set(pieces)
    for example in EXAMPLES:
        example_files = {str(p.relative_to(REPO)) for p in example.rglob("*")
                         if p.suffix in {".py", ".toml", ".yaml", ".json"}
                         and "build" not in p.relative_to(example).parts}
        assert example_files and example_files <= shown, sorted(example_files - shown)
    for path, bodies in pieces.items():
        text = (REPO / path).read_text(encoding="utf-8")
        page = "\n\n".join(body.strip("\n") for body in bodies)
        assert _blank_runs_collapsed(page) == _blank_runs_collapsed(text), (
            f"docs/writing-a-skill.md shows {path} differently from the file")


def test_the_tutorial_is_linked_from_the_guides():
    for guide in ("README.md", "DEVELOPERS.md", "docs/sharing-libraries.md"):
        assert "writing-a-skill.md" in (REPO / guide).read_text(encoding="utf-8"), guide
