#!/usr/bin/env python3
"""Structure check: module import circles of the Rust crates, the largest files (every tracked
Rust and Python file), the largest Rust functions, the citations of the numerical design and
paths outside the repository.

    python3 scripts/check_structure.py [--max-file-lines N] [--max-fn-lines N] [--report-only]

A module is a source file (``src/a/b.rs`` and ``src/a/b/mod.rs`` are ``a::b``). An edge ``A -> B``
is any ``crate::b::...`` path in A's code (comments and strings are left out), resolved to the
longest module prefix that exists. Edges between a module and its own ancestors or descendants
are not counted (a child using its parent's items is how Rust modules are meant to be used). The
strongly connected components of the rest with more than one module are the import circles.

Citations: every ``docs/design.md §n`` (or ``§n-m``) in a tracked source or documentation file
must name a section ``## §n`` of docs/design.md, and nothing may cite ``DESIGN §n`` (a document
that is not in the repository). Paths: no tracked source or documentation file may name a path
outside the repository (an absolute path of the development machine's work folder, or the
shared folder beside the checkout).

It exits 1 when there is a circle, a file over ``--max-file-lines`` (default 800), a function
over ``--max-fn-lines`` (default 150), a dangling design citation or a path outside the
repository; with ``--report-only`` it prints the same and exits 0. (``--strict``, the former
switch for failing, is accepted and changes nothing.)
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def strip_comments_and_strings(src: str) -> str:
    """Blank out comments and string literals, keeping newlines (line numbers stay right)."""
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * src.count("\n", i, j))
            i = j
        elif c == "r" and re.match(r'r#*"', src[i:]) and (i == 0 or not src[i - 1].isalnum()):
            m = re.match(r'r(#*)"', src[i:])
            end = '"' + m.group(1)
            j = src.find(end, i + len(m.group(0)))
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * src.count("\n", i, j))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and src[j] != '"':
                j += 2 if src[j] == "\\" else 1
            out.append('""' + "\n" * src.count("\n", i, j))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", src[i:]):
            m = re.match(r"'(\\.|[^\\'])'", src[i:])
            out.append("' '")
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def module_of(src_dir: Path, path: Path) -> tuple[str, ...]:
    rel = path.relative_to(src_dir).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def functions(code: str) -> list[tuple[str, int, int]]:
    """(name, first line, length in lines) of every fn with a body."""
    found = []
    for m in re.finditer(r"\bfn\s+([A-Za-z_][A-Za-z0-9_]*)", code):
        j = m.end()
        depth_paren = 0
        while j < len(code):
            ch = code[j]
            if ch in "([<":
                depth_paren += 1
            elif ch in ")]>":
                depth_paren -= 1
            elif ch == ";" and depth_paren <= 0:
                j = -1
                break
            elif ch == "{" and depth_paren <= 0:
                break
            j += 1
        if j < 0 or j >= len(code):
            continue
        depth, k = 0, j
        while k < len(code):
            if code[k] == "{":
                depth += 1
            elif code[k] == "}":
                depth -= 1
                if depth == 0:
                    break
            k += 1
        first = code.count("\n", 0, m.start()) + 1
        last = code.count("\n", 0, k) + 1
        found.append((m.group(1), first, last - first + 1))
    return found


def tarjan(graph: dict) -> list[list]:
    index, low, stack, on, comps = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            comps.append(comp)

    sys.setrecursionlimit(10000)
    for v in graph:
        if v not in index:
            visit(v)
    return [c for c in comps if len(c) > 1]


def git_files(*patterns: str) -> list[str]:
    """The tracked files matching the patterns (git pathspecs), relative to the repository."""
    out = subprocess.run(
        ["git", "ls-files", *patterns], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    return out.split()


#: The files whose text is checked for citations and paths: source and documentation.
TEXT_FILES = ("*.rs", "*.py", "*.pyi", "*.md", "*.toml", "*.sh", "*.txt", "*.rst")

#: A citation of the design: ``docs/design.md §4``, ``docs/design.md §5-6``; group 1 the first
#: section, group 2 the last of a range.
DESIGN_CITATION = re.compile(r"docs/design\.md\s*§\s*(\d+)(?:\s*[-\u2013]\s*§?\s*(\d+))?")
#: The old citation of a document outside the repository.
OUTSIDE_CITATION = re.compile(r"\bDESIGN\s*§\s*\d+")
#: The development machine's folders outside the checkout (its work root and the shared folder
#: beside it), spelled in parts so that this file does not name them itself.
_ROOT, _SHARED = "work", "shared"
#: A path outside the repository: the absolute work root (not ``fuzz/<root>/``) or ``../<shared>``.
OUTSIDE_PATH = re.compile(rf"(?<![\w.\-/])/{_ROOT}/|\.\./{_SHARED}\b")


def design_sections() -> set[int]:
    """The section numbers of docs/design.md (its ``## §n Title`` headings)."""
    path = ROOT / "docs" / "design.md"
    if not path.is_file():
        return set()
    return {int(m.group(1)) for m in re.finditer(r"^##\s*§(\d+)\b", path.read_text(), re.M)}


def citation_problems() -> list[str]:
    """Dangling design citations and paths outside the repository, as ``file:line: what``."""
    sections = design_sections()
    problems = []
    this = Path(__file__).resolve().relative_to(ROOT).as_posix()
    for name in git_files(*TEXT_FILES):
        path = ROOT / name
        if name == this or not path.is_file():  # (this file spells the patterns out)
            continue
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        for no, line in enumerate(text.splitlines(), 1):
            for m in OUTSIDE_CITATION.finditer(line):
                problems.append(f"{name}:{no}: cites {m.group(0)!r}: cite docs/design.md §n")
            for m in DESIGN_CITATION.finditer(line):
                first = int(m.group(1))
                last = int(m.group(2) or first)
                missing = [n for n in range(first, last + 1) if n not in sections]
                if missing or last < first:
                    problems.append(
                        f"{name}:{no}: cites {m.group(0)!r}: docs/design.md has no section "
                        + ", ".join(f"§{n}" for n in missing or [first])
                    )
            if OUTSIDE_PATH.search(line):
                problems.append(f"{name}:{no}: names a path outside the repository: {line.strip()}")
    return problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-file-lines", type=int, default=800)
    ap.add_argument("--max-fn-lines", type=int, default=150)
    ap.add_argument("--report-only", action="store_true", help="print, but exit 0")
    ap.add_argument("--strict", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--top", type=int, default=5)
    args = ap.parse_args()

    bad = False
    all_files, all_fns = [], []
    for src_dir in sorted((ROOT / "crates").glob("*/src")):
        crate = src_dir.parent.name
        files = sorted(src_dir.rglob("*.rs"))
        mods = {module_of(src_dir, f): f for f in files}
        graph: dict[tuple, set] = {m: set() for m in mods}
        for mod, f in mods.items():
            text = f.read_text()
            code = strip_comments_and_strings(text)
            all_files.append((text.count("\n"), f.relative_to(ROOT)))
            for name, line, length in functions(code):
                all_fns.append((length, f"{f.relative_to(ROOT)}:{line} {name}"))
            for m in re.finditer(r"\bcrate((?:::[A-Za-z_][A-Za-z0-9_]*)+)", code):
                path = tuple(m.group(1).split("::")[1:])
                target = None
                for k in range(len(path), 0, -1):
                    if path[:k] in mods:
                        target = path[:k]
                        break
                if target is None or target == mod:
                    continue
                if target[: len(mod)] == mod or mod[: len(target)] == target:
                    continue  # ancestor / descendant
                graph[mod].add(target)
        for comp in tarjan(graph):
            bad = True
            names = sorted("::".join(c) or "crate" for c in comp)
            print(f"circle in {crate}: " + " <-> ".join(names))
    tracked = git_files("*.rs", "*.py")
    seen = {str(f) for _, f in all_files}
    for name in tracked:
        if name not in seen and (ROOT / name).is_file():
            all_files.append(((ROOT / name).read_text().count("\n"), Path(name)))
    all_files.sort(reverse=True)
    all_fns.sort(reverse=True)
    print("largest files:")
    for lines, f in all_files[: args.top]:
        print(f"  {lines:5d} {f}")
    print("largest functions:")
    for lines, f in all_fns[: args.top]:
        print(f"  {lines:5d} {f}")
    over_f = [f for lines, f in all_files if lines > args.max_file_lines]
    over_fn = [f for lines, f in all_fns if lines > args.max_fn_lines]
    if over_f:
        bad = True
        print(f"files over {args.max_file_lines} lines: {len(over_f)}")
    if over_fn:
        bad = True
        print(f"functions over {args.max_fn_lines} lines: {len(over_fn)}")
    problems = citation_problems()
    for p in problems:
        print(p)
    if problems:
        bad = True
        print(f"dangling design citations or paths outside the repository: {len(problems)}")
    if not bad:
        print(
            "no circle, no file or function over the limits, every design citation resolves, "
            "no path outside the repository"
        )
    return 1 if (bad and not args.report_only) else 0


if __name__ == "__main__":
    sys.exit(main())
