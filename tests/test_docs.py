"""The project's notes in docs/ are what the code cites, and every citation resolves.

A citation is ``docs/<page>.md`` (optionally followed by ``§n``, or a range ``§n–§m``), anywhere in
the repository's sources, tests and docs; the page must exist and the section must be one of its
``## n.`` headings. No file may cite files a user of the repository does not have, nor issue
numbers of the project's tracker.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
SUFFIXES = {".rs", ".py", ".pyi", ".md", ".toml", ".json", ".sh", ".txt"}
SKIP_DIRS = {".git", ".venv", "target", "__pycache__", "node_modules", ".mypy_cache", ".pytest_cache"}
CITATION = re.compile(r"docs/([A-Za-z0-9_-]+\.md)((?:\s*§\s*\d+(?:\s*[–-]\s*§?\s*\d+)?)?)")
SECTION = re.compile(r"\d+")
# written in pieces so that this file does not itself contain what it forbids
FORBIDDEN = [
    re.compile("REFERENCE" + "-NOTES"),
    re.compile("SENSOR" + "-MODEL"),
    re.compile("shared" + "/(reference|fixtures)"),
    re.compile(r"\b[Ii]ssues? #?\d+\b"),
]


def _text_files() -> list[Path]:
    out = []
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS and not d.startswith("antipodal-example"))
        out += [Path(dirpath) / f for f in sorted(filenames) if Path(f).suffix in SUFFIXES]
    return out


def _sections(page: Path) -> set[int]:
    return {int(m.group(1)) for m in re.finditer(r"^##\s+(\d+)\.", page.read_text(encoding="utf-8"), re.M)}


def test_the_pages_exist() -> None:
    names = {p.name for p in DOCS.glob("*.md")}
    for name in ("README.md", "conventions.md", "force-closure.md", "critical-points.md", "example1.md",
                 "speed-figures.md", "tactile-model.md", "numerics.md"):
        assert name in names, name


def test_the_index_lists_every_page() -> None:
    index = (DOCS / "README.md").read_text(encoding="utf-8")
    for page in DOCS.glob("*.md"):
        if page.name != "README.md":
            assert f"({page.name})" in index, f"docs/README.md does not link {page.name}"


def test_the_tactile_page_keeps_its_section_numbers() -> None:
    # code cites these sections by number: 1 geometry ... 7 evaluation
    assert _sections(DOCS / "tactile-model.md") == set(range(1, 8))


def test_every_citation_resolves() -> None:
    bad = []
    count = 0
    for path in _text_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for m in CITATION.finditer(text):
            count += 1
            page = DOCS / m.group(1)
            where = f"{path.relative_to(ROOT)}: {m.group(0).strip()}"
            if not page.is_file():
                bad.append(f"{where} (no such page)")
                continue
            wanted = {int(s) for s in SECTION.findall(m.group(2))}
            missing = wanted - _sections(page)
            if missing:
                bad.append(f"{where} (no section {sorted(missing)})")
    assert count >= 20, f"only {count} citations found: is the pattern right?"
    assert not bad, "unresolved citations:\n" + "\n".join(bad)


def test_markdown_links_between_pages_resolve() -> None:
    for page in [*DOCS.glob("*.md"), ROOT / "README.md"]:
        for target in re.findall(r"\]\(([^)#:]+\.md)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            assert (page.parent / target).is_file(), f"{page.relative_to(ROOT)} links {target}"


@pytest.mark.parametrize("pattern", FORBIDDEN, ids=lambda p: p.pattern)
def test_no_citation_of_what_users_do_not_have(pattern: re.Pattern[str]) -> None:
    hits = []
    for path in _text_files():
        rel = path.relative_to(ROOT).as_posix()
        for k, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if pattern.search(line):
                hits.append(f"{rel}:{k}: {line.strip()}")
    assert not hits, "\n".join(hits)
