"""Every Python code block of the README runs as written, each on its own (a reader pastes one
block into a fresh interpreter), in an empty directory.

A block's top-level expression whose trailing comment is a Python value (``[('max', 4, 'D21')]``)
or, for a tuple, values separated by spaces (``True 1``) is also checked: the expression must
equal it (a string ending in ``...`` is a prefix). No block is skipped: the test fails if the README has fewer blocks than it checks.
"""

from __future__ import annotations

import ast
import io
import os
import re
import shlex
import subprocess
import sys
import textwrap
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.M | re.S)


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(line number of the block's first code line, code) of every ```python block."""
    return [(text.count("\n", 0, m.start(1)) + 1, m.group(1)) for m in BLOCK.finditer(text)]


def _trailing_comments(code: str) -> dict[int, str]:
    out = {}
    for tok in tokenize.generate_tokens(io.StringIO(code).readline):
        if tok.type == tokenize.COMMENT:
            out[tok.start[0]] = tok.string[1:].strip()
    return out


def _expected(comment: str, expr: ast.expr) -> tuple[bool, object]:
    """The value a comment states: a Python literal, or for a tuple expression its elements
    separated by spaces (quoted strings kept whole)."""
    try:
        return True, ast.literal_eval(comment)
    except (ValueError, SyntaxError):
        pass
    if isinstance(expr, ast.Tuple):
        try:
            parts = shlex.split(comment, posix=False)
            if len(parts) == len(expr.elts):
                return True, tuple(ast.literal_eval(p) for p in parts)
        except (ValueError, SyntaxError):
            pass
    return False, None


def instrument(code: str) -> tuple[str, int]:
    """The block with each checkable expression statement turned into an assertion, and how
    many there are."""
    tree = ast.parse(code)
    comments = _trailing_comments(code)
    lines = code.splitlines()
    checks = 0
    for node in tree.body:
        if not isinstance(node, ast.Expr) or isinstance(node.value, ast.Call) or node.lineno != node.end_lineno:
            continue
        comment = comments.get(node.lineno)
        if comment is None:
            continue
        ok, value = _expected(comment, node.value)
        if not ok:
            continue
        src = ast.get_source_segment(code, node.value)
        lines[node.lineno - 1] = f"__check(({src}), {value!r}, {node.lineno - 1}, {src!r})"
        checks += 1
    return CHECK + "\n".join(lines) + "\n", checks


# prepended to an instrumented block; `__line` is the block's first line in the README
CHECK = """\
def __same(got, expected):
    if isinstance(expected, str) and expected.endswith("..."):  # '...' at the end: a prefix
        return isinstance(got, str) and got.startswith(expected[:-3])
    if isinstance(expected, (tuple, list)):
        return (isinstance(got, (tuple, list)) and len(got) == len(expected)
                and all(__same(g, e) for g, e in zip(got, expected)))
    return got == expected


def __check(got, expected, offset, src):
    assert __same(got, expected), f"README line {__line + offset}: {src} is {got!r}, the comment says {expected!r}"


"""


BLOCKS = python_blocks(README.read_text(encoding="utf-8"))


def test_the_readme_has_its_blocks() -> None:
    # quick start, 3-D objects, grasp planning, tactile skin
    assert len(BLOCKS) >= 4, BLOCKS


def test_the_instrumentation_checks_values() -> None:
    code, checks = instrument(textwrap.dedent("""\
        x = (1, 2)
        x[0], x[1]             # 1 2
        [x[0]]                 # [1]
        x[0], "certified by"   # 1 'certified ...'
        x[0] + 1               # the next one
        print(x)               # (1, 2)
        """))
    assert checks == 3
    exec(compile(code, "<test>", "exec"), {"__line": 0})
    bad, _ = instrument("x = 3\nx  # 4\n")
    with pytest.raises(AssertionError, match="the comment says 4"):
        exec(compile(bad, "<test>", "exec"), {"__line": 0})


@pytest.mark.parametrize("line, code", BLOCKS, ids=[f"README line {line}" for line, _ in BLOCKS])
def test_readme_block_runs_standalone(line: int, code: str, tmp_path: Path) -> None:
    program, _ = instrument(code)
    script = tmp_path / "block.py"
    script.write_text(f"__line = {line}\n" + program, encoding="utf-8")
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, f"README block at line {line} failed:\n{proc.stderr[-3000:]}"
