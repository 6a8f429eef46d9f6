"""Every shipped scene (``scenes/*.toml``) run to its end as shipped, through the CLI (``ancf
run SCENE --out DIR``, the new user's command): a table of scene, status, steps, the run's own
wall time (summary.json's ``wall_time_s``) and the command's (with the mesh, the frames and the
start-up).

    python scripts/run_shipped_scenes.py                        # all of them (hex8: long)
    python scripts/run_shipped_scenes.py --skip sloshing_hex8   # the short ones
    python scripts/run_shipped_scenes.py --only cantilever --ancf target/release/ancf

The CLI is ``ancf`` on the PATH (the wheel's) or ``--ancf PATH`` (default: the checkout's
``target/release/ancf`` when it exists). The run's output folders go under ``--out``
(default ``out/shipped``). Exit code 1 when a scene did not finish. Timings are only
meaningful on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
#: What summary.json says for a run that reached its end ("ok" before the status words
#: became finished / stopped / interrupted / failed).
FINISHED = ("finished", "ok", "completed")


def default_cli() -> str:
    built = ROOT / "target" / "release" / "ancf"
    if built.exists():
        return str(built)
    return shutil.which("ancf") or "ancf"


def run(cli: str, scene: Path, out: Path) -> dict:
    """One ``ancf run``: status, steps, the run's and the command's wall time."""
    folder = out / scene.stem
    shutil.rmtree(folder, ignore_errors=True)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [cli, "run", str(scene), "--out", str(folder)], capture_output=True, text=True
    )
    wall = time.perf_counter() - t0
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        summary = {"status": "failed", "error": proc.stderr.strip() or "no summary.json"}
    return {
        "scene": scene.stem,
        "status": summary.get("status", "?"),
        "steps": summary.get("steps", summary.get("load_steps", "")),
        "run_s": summary.get("wall_time_s"),
        "command_s": wall,
        "exit": proc.returncode,
        "error": summary.get("error", ""),
    }


def table(rows: list[dict]) -> str:
    head = f"{'scene':32} {'status':10} {'steps':>6} {'run (s)':>9} {'command (s)':>11}"
    lines = [head, "-" * len(head)]
    for r in rows:
        run_s = "" if r["run_s"] is None else f"{r['run_s']:.2f}"
        lines.append(
            f"{r['scene']:32} {r['status']:10} {r['steps']!s:>6} {run_s:>9} {r['command_s']:11.2f}"
        )
        if r["error"]:
            lines.append(f"    {r['error']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--ancf", default=None, help="the CLI (default: target/release/ancf or PATH)")
    p.add_argument("--only", nargs="+", default=None, help="only these scenes (names)")
    p.add_argument("--skip", nargs="+", default=[], help="leave these scenes out")
    p.add_argument("--out", type=Path, default=Path("out/shipped"), help="output folders")
    a = p.parse_args(argv)
    scenes = sorted(SCENES.glob("*.toml"))
    names = {s.stem for s in scenes}
    for n in (a.only or []) + a.skip:
        if n not in names:
            p.error(f"no shipped scene {n!r}; scenes: {', '.join(sorted(names))}")
    scenes = [s for s in scenes if (a.only is None or s.stem in a.only) and s.stem not in a.skip]
    cli = a.ancf or default_cli()
    rows = []
    for s in scenes:
        print(f"running {s.stem} ...", file=sys.stderr, flush=True)
        rows.append(run(cli, s, a.out))
    print(table(rows))
    return 0 if all(r["status"] in FINISHED for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
