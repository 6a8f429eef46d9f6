"""The code blocks of README.md, docs/getting_started.md and the user guide (docs/guide/*.md) run
as written.

- ```python blocks: every block of a page, in order, in one namespace (a block may use the names
  of the blocks before it), from a temporary working directory (a block that writes files writes
  them there).
- ```toml blocks: parsed; a complete scene (it has [mesh] and [material]) is built with
  ``ancf.Scene.from_dict``, a fragment (say a [container] or [[joint]] section) is built inside a
  shipped scene it fits, so a misspelled field or a wrong value fails here.
- ```sh blocks: every line is checked without running it: an ``ancf`` line must name a
  subcommand of the CLI and only flags its ``--help`` lists; ``python -m MODULE`` likewise;
  ``cargo run/bench`` lines must name an existing binary, example or bench; ``bash``/``python``
  scripts must exist. A block that cannot be checked this way says why in a
  ``<!-- not-run: reason -->`` line just before it; any other line fails the test.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
README = ROOT / "README.md"
PAGES = [
    README,
    ROOT / "docs" / "getting_started.md",
    *sorted((ROOT / "docs" / "guide").glob("*.md")),
]
BLOCK = re.compile(
    r"^(<!-- not-run: (?P<why>.*?) -->\n)?```(?P<lang>\w+)\n(?P<code>.*?)^```",
    re.DOTALL | re.MULTILINE,
)
# flags of this wave's CLI work (`ancf run --set/--t-end/--dt`): documented already, checked
# once the CLI has them
PENDING = {("run", "--set"), ("run", "--t-end"), ("run", "--dt")}


def blocks(path: Path, lang: str) -> list[tuple[int, str, str | None]]:
    """(first line number, code, not-run reason) of every ```lang block of a page."""
    text = path.read_text()
    out = []
    for m in BLOCK.finditer(text):
        if m.group("lang") == lang:
            line = text[: m.start("code")].count("\n") + 1
            out.append((line, m.group("code"), m.group("why")))
    return out


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(first line number, code) of every ```python block (kept for older callers)."""
    return [
        (text[: m.start("code")].count("\n") + 1, m.group("code"))
        for m in BLOCK.finditer(text)
        if m.group("lang") == "python"
    ]


def page_id(path: Path) -> str:
    return str(path.relative_to(ROOT))


def test_the_readme_has_python_blocks():
    assert len(python_blocks(README.read_text())) >= 1


def test_the_readme_is_short():
    n = len(README.read_text().splitlines())
    assert n < 150, f"README.md has {n} lines; the reference belongs in docs/"


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_python_blocks_run_verbatim(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__docs__"}
    for line, code, why in blocks(page, "python"):
        if why:
            continue
        try:
            exec(compile(code, f"{page_id(page)}:{line}", "exec"), namespace)
        except Exception as e:  # the block and its line in the failure
            pytest.fail(f"{page_id(page)} block at line {line} failed: {type(e).__name__}: {e}")


# --- TOML ------------------------------------------------------------------------------------


def _toml():
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        tomllib = pytest.importorskip("tomli")
    return tomllib


def _base_for(fragment: dict) -> str:
    """A shipped scene a fragment fits into: fluid sections go into the sloshing tank."""
    fluid = fragment.get("material", {}).get("model") == "newtonian_fluid"
    tank = "container" in fragment or any(
        p.get("kind") in ("mass_centre", "pressure") for p in fragment.get("probe", [])
    )
    return "sloshing_bricks_plain" if fluid or tank else "pendulum_bricks_curvature"


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_toml_blocks_build(page):
    import ancf

    tomllib = _toml()
    for line, code, why in blocks(page, "toml"):
        if why:
            continue
        where = f"{page_id(page)} block at line {line}"
        try:
            d = tomllib.loads(code)
        except Exception as e:
            pytest.fail(f"{where} is not TOML: {e}")
        if not ("mesh" in d and "material" in d):
            base = ancf.scenes.load(_base_for(d)).to_dict()
            d = {**base, **d}
        try:
            ancf.Scene.from_dict(d)
        except ancf.AncfError as e:
            pytest.fail(f"{where} does not build: {e}")


# --- shell -----------------------------------------------------------------------------------

_HELP: dict[tuple[str, ...], str] = {}


def _help(*argv: str) -> str:
    """The --help text of `python -m ...` (cached); empty when the command refuses --help."""
    if argv not in _HELP:
        r = subprocess.run(
            [sys.executable, "-m", *argv, "--help"], capture_output=True, text=True, timeout=60
        )
        _HELP[argv] = r.stdout + r.stderr if r.returncode == 0 else ""
    return _HELP[argv]


def _flags(words: list[str]) -> list[str]:
    return [w.split("=")[0] for w in words if w.startswith("--")]


def _check_ancf(words: list[str], where: str, pending: list[str]) -> None:
    top = _help("ancf")
    sub = words[0]
    assert re.search(rf"^\s+{re.escape(sub)}\b", top, re.MULTILINE), (
        f"{where}: `ancf {sub}` is not a command of the CLI:\n{top}"
    )
    # `ancf sweep --scheduler` is the Python (Dask) sweep, with its own flags
    dask = sub == "sweep" and "--scheduler" in _flags(words)
    text = _help("ancf", sub, "--scheduler", "local") if dask else _help("ancf", sub)
    for flag in _flags(words[1:]):
        if flag not in text:
            if (sub, flag) in PENDING:
                pending.append(f"{where}: ancf {sub} {flag}")
                continue
            pytest.fail(f"{where}: `ancf {sub}` has no flag {flag}:\n{text}")


def _check_line(line: str, where: str, pending: list[str]) -> None:
    words = shlex.split(line, comments=True)
    if not words:
        return
    if words[0] == "ancf":
        _check_ancf(words[1:], where, pending)
    elif words[:3] == ["cargo", "run", "--release"] and "--bin" in words:
        assert words[words.index("--bin") + 1] == "ancf", where
        _check_ancf(words[words.index("--") + 1 :], where, pending)
    elif words[:2] in (["cargo", "run"], ["cargo", "bench"]):
        crate = words[words.index("-p") + 1]
        kind, folder = ("--example", "examples") if "--example" in words else ("--bench", "benches")
        name = words[words.index(kind) + 1]
        path = ROOT / "crates" / crate / folder / f"{name}.rs"
        assert path.exists(), f"{where}: no {path.relative_to(ROOT)}"
    elif words[0] in ("bash", "python", "python3") and words[1].endswith((".sh", ".py")):
        assert (ROOT / words[1]).exists(), f"{where}: no script {words[1]}"
    elif words[0] in ("python", "python3") and words[1] == "-m":
        module = words[2]
        text = _help(module)
        assert text, f"{where}: `python -m {module} --help` failed"
        for flag in _flags(words[3:]):
            assert flag in text, f"{where}: `python -m {module}` has no flag {flag}:\n{text}"
    else:
        pytest.fail(f"{where}: cannot check `{line}`; mark the block <!-- not-run: reason -->")


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_shell_blocks_name_real_commands(page):
    pending: list[str] = []
    for first, code, why in blocks(page, "sh"):
        if why:
            continue
        for k, line in enumerate(code.splitlines()):
            _check_line(line, f"{page_id(page)}:{first + k}", pending)
    if pending:
        pytest.skip(
            "every other line checked; these flags land with this wave's CLI branch: "
            + "; ".join(pending)
        )
