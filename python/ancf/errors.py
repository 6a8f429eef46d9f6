"""Exceptions raised by ancf. Each derives from :class:`AncfError` and the matching builtin,
so ``except ValueError`` works as well as ``except ancf.InputError``."""

__all__ = [
    "AncfError",
    "InputError",
    "MeshError",
    "MaterialError",
    "SceneError",
    "ConvergenceError",
    "LinearSolverError",
    "RunInterrupted",
]


class AncfError(Exception):
    """Base class of every ancf error."""


class InputError(AncfError, ValueError):
    """An argument has the wrong shape, size or value."""


class MeshError(AncfError, ValueError):
    """A malformed mesh: bad index, unused or duplicate node, inverted or degenerate element."""


class MaterialError(AncfError, ValueError):
    """Material constants out of range (E <= 0, nu outside (-1, 0.5), density <= 0)."""


class SceneError(AncfError, ValueError):
    """A scene file that cannot be read or has a wrong field."""


class ConvergenceError(AncfError, RuntimeError):
    """Newton (or another iteration) did not converge; the message gives iterations and residual."""


class LinearSolverError(AncfError, RuntimeError):
    """A singular or non-finite linear system."""


class RunInterrupted(AncfError, KeyboardInterrupt):
    """A run stopped on request (Ctrl-C): a ``KeyboardInterrupt`` that is also an ``AncfError``."""
