"""``python -m ancf.figures [GROUP ...] [--fast] [--out DIR] [--docs]``: run figure groups and
write ``DIR/<group>.png`` and ``DIR/<group>.json`` (the headline numbers). ``--docs`` regenerates
the README's figures (full mode) in ``docs/`` of the current folder (the checkout's root)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from . import DOCS, GROUPS, group, unavailable


def headline(result: dict) -> dict:
    """The scalar numbers and tables of a result (the series left out), JSON-ready."""
    out = {}
    for k, v in result.items():
        if k == "series":
            continue
        if isinstance(v, (int, float, str, bool)) or v is None:
            out[k] = v
        elif isinstance(v, list) and all(isinstance(x, dict) for x in v):
            out[k] = v
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m ancf.figures", description=__doc__)
    p.add_argument("groups", nargs="*", help=f"groups (default all): {', '.join(GROUPS)}")
    p.add_argument("--fast", action="store_true", help="the short runs of the CI smoke test")
    p.add_argument("--out", type=Path, default=Path("figures"))
    p.add_argument("--docs", action="store_true", help=f"write {', '.join(DOCS)} into docs/")
    a = p.parse_args(argv)
    names = list(a.groups) or (list(DOCS) if a.docs else list(GROUPS))
    out = Path("docs") if a.docs else a.out
    status = 0
    for name in names:
        if name not in GROUPS:
            p.error(f"no figure group {name!r}; groups: {', '.join(GROUPS)}")
        why = unavailable(name)
        if why:
            print(f"{name}: not run ({why})")
            continue
        t0 = time.perf_counter()
        mod = group(name)
        try:
            res = mod.run(a.fast)
            mod.plot(res, out / f"{name}.png")
        except Exception as exc:  # one group failing does not stop the others
            print(f"{name}: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            status = 1
            continue
        if not a.docs:
            (out / f"{name}.json").write_text(json.dumps(headline(res), indent=1) + "\n")
        print(f"{name}: {out / (name + '.png')} ({time.perf_counter() - t0:.1f} s)")
    return status


if __name__ == "__main__":
    sys.exit(main())
