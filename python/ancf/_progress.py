"""The ``progress=True`` bar of long runs: a tqdm bar over simulated time, fed by the run's
per-step callback. tqdm is an optional dependency (``pip install tqdm`` or the ``progress``
extra); without it the run goes on without a bar and says so once on stderr."""

from __future__ import annotations

import sys


def wrap(callback, t_end: float, desc: str = "ancf"):
    """``(on_step, close)``: a callback that advances a bar to ``info["t"]`` and then calls
    ``callback`` (if any; its return value stops the run as before), and the function that closes
    the bar. Without tqdm: ``(callback, no-op)``."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        sys.stderr.write(
            "ancf: progress=True needs tqdm (pip install tqdm); running without a bar\n"
        )
        return callback, lambda: None
    total = float(t_end) if t_end and t_end > 0 else None
    bar = tqdm(
        total=total,
        desc=desc,
        unit="s",
        unit_scale=False,
        bar_format=(
            "{desc}: {percentage:3.0f}%|{bar}| t = {n:.4g} / {total:.4g} s "
            "[{elapsed}<{remaining}]{postfix}"
        ),
    )

    def on_step(info):
        t = float(info["t"])
        if total is not None:
            t = min(t, total)
        bar.update(t - bar.n)
        bar.set_postfix(newton=info.get("newton"), refresh=False)
        return callback(info) if callback is not None else None

    return on_step, bar.close
