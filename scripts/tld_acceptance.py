"""Issue 20, acceptance 3: the tuned liquid damper against its two-degree-of-freedom equivalent
(:func:`ancf.figures.tuned_liquid_damper.acceptance`: a rigid-tank run for the sloshing
frequency and mass, two frozen runs for the tower mode's frequency and modal mass, the coupled
run's two frequencies; ``tests/test_tld.py`` asserts the same).

    python scripts/tld_acceptance.py [--json FILE]

Prints the numbers as JSON; exit code 1 when an acceptance fails.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from ancf.figures.tuned_liquid_damper import acceptance


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default=None, help="also write the numbers to this file")
    args = ap.parse_args()
    t0 = time.perf_counter()
    res = acceptance()
    res["wall_time_s"] = time.perf_counter() - t0
    text = json.dumps(res, indent=2)
    print(text)
    if args.json:
        pathlib.Path(args.json).write_text(text)
    return 0 if res["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
