"""``ancf`` on the command line: ``python -m ancf run scenes/pendulum_bricks_curvature.toml``, and
the console script ``ancf`` of the wheel. Both run the Rust CLI compiled into ``ancf._ancf``
(``crates/ancf-cli``, the same code as the ``ancf`` binary built with cargo); ``ancf --help``
lists the commands. The shipped scenes are in :mod:`ancf.scenes`.

Two commands are Python's (they need matplotlib / dask, not the Rust core): ``ancf report
[--fast] --out DIR [--scheduler ADDRESS]`` (:mod:`ancf.report`), and ``ancf sweep ...
--scheduler ADDRESS|local [--workers N]``, the sweep's runs as Dask tasks (:mod:`ancf.dask_sweep`;
without ``--scheduler`` the sweep is the Rust one, unchanged).
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Run the CLI with ``argv`` (the arguments after the program name; default
    ``sys.argv[1:]``) and return its exit code (0 ok, 1 a failed run, 2 a usage error, 130 / 143
    a run stopped by SIGINT / SIGTERM)."""
    from ancf._ancf import _cli_main

    args = sys.argv[1:] if argv is None else list(argv)
    if args[:1] == ["report"]:
        from ancf import report

        return report.main(args[1:])
    if args[:1] == ["sweep"] and any(
        a == "--scheduler" or a.startswith("--scheduler=") for a in args
    ):
        from ancf import dask_sweep

        return dask_sweep.main(args[1:])
    try:
        code = _cli_main(["ancf", *args])
        if args in (["--help"], ["-h"], ["help"]):
            print(
                "Python commands of the wheel's ancf:\n"
                "  report  Run the figure groups into one HTML page (ancf report --help)\n"
                "  sweep ... --scheduler ADDRESS|local  The sweep's runs as Dask tasks"
            )
        return code
    except KeyboardInterrupt:
        # the CLI finished the current step and wrote summary.json; Python's own handler saw
        # the same SIGINT and raises once the call returns: keep the CLI's exit code
        return 130


if __name__ == "__main__":
    sys.exit(main())
