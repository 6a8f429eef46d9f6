"""The names of a run's series, in one place: the core's list, read from the compiled module."""

from __future__ import annotations

from . import _ancf

#: The recorded values after the probes on every row of a run (the core's
#: ``scene::TRAILING_COLUMNS``): the series of ``Model.simulate`` after ``t``.
TRAILING_COLUMNS: tuple[str, ...] = tuple(_ancf.TRAILING_COLUMNS)

#: Entries of a run's result dict that are not probe columns.
NOT_PROBES = frozenset(
    {"t", "summary", "status", "state", "states", "states_t", "strain", "e", *TRAILING_COLUMNS}
)
