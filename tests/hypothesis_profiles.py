"""The hypothesis profiles of ``tests/test_hypothesis_*.py``: ``ci`` (the default: few examples,
derandomized, a few seconds in all) and ``dev`` (``ANCF_HYPOTHESIS=dev``: many more, random)."""

import os

from hypothesis import HealthCheck, settings

_QUIET = [HealthCheck.too_slow, HealthCheck.data_too_large]


def load(ci_examples: int) -> None:
    """Register the profiles (``ci_examples`` examples per test in CI) and load the chosen one."""
    settings.register_profile(
        "ci",
        max_examples=ci_examples,
        deadline=None,
        derandomize=True,
        suppress_health_check=_QUIET,
    )
    settings.register_profile(
        "dev", max_examples=40 * ci_examples, deadline=None, suppress_health_check=_QUIET
    )
    settings.load_profile(os.environ.get("ANCF_HYPOTHESIS", "ci"))
