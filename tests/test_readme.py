"""The README's Python code blocks run as written: every ```python block of README.md, in
order, in one namespace (a block may use the names of the blocks before it), from a temporary
working directory (a block that writes files writes them there)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).parents[1] / "README.md"


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(first line number, code) of every ```python block."""
    blocks = []
    for m in re.finditer(r"^```python\n(.*?)^```", text, re.DOTALL | re.MULTILINE):
        blocks.append((text[: m.start()].count("\n") + 2, m.group(1)))
    return blocks


def test_the_readme_has_python_blocks():
    assert len(python_blocks(README.read_text())) >= 2


def test_readme_python_blocks_run_verbatim(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__readme__"}
    for line, code in python_blocks(README.read_text()):
        try:
            exec(compile(code, f"README.md:{line}", "exec"), namespace)
        except Exception as e:  # the block and its line in the failure
            pytest.fail(f"README.md block at line {line} failed: {type(e).__name__}: {e}")
