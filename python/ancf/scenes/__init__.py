"""The scene files shipped with ancf, as package data (this folder; ``scenes/`` at the root of the
repository is a link to it, so the README's ``ancf run scenes/<name>.toml`` works in a checkout).

    >>> import ancf
    >>> "pendulum_bricks_curvature" in ancf.scenes.names()
    True
    >>> scene = ancf.Scene.from_file(ancf.scenes.path("cantilever"))

``path`` and ``load`` take the name without ``.toml`` (with it is accepted too).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["names", "path", "load"]

_DIR = Path(__file__).resolve().parent


def names() -> list[str]:
    """The names of the shipped scenes, sorted (``"pendulum_bricks_curvature"``, ...)."""
    return sorted(p.stem for p in _DIR.glob("*.toml"))


def path(name: str) -> Path:
    """The file of the shipped scene ``name``; a :class:`ancf.SceneError` listing the available
    names when there is none of that name."""
    from ..errors import SceneError

    if not isinstance(name, str):
        raise SceneError(f"scene name must be a string, got {type(name).__name__}")
    stem = name[: -len(".toml")] if name.endswith(".toml") else name
    p = _DIR / f"{stem}.toml"
    if "/" in stem or "\\" in stem or not p.is_file():
        raise SceneError(f"no shipped scene {name!r}; available: {', '.join(names())}")
    return p


def load(name: str):
    """The shipped scene ``name`` as an :class:`ancf.Scene`."""
    from .. import Scene

    return Scene.from_file(path(name))
