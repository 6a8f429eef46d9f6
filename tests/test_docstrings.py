"""Every public Python item has a docstring: each name of ``ancf.__all__``, the public methods and
properties of its classes, and the public functions of the package's submodules. The API
reference of the documentation site is generated from these docstrings (docs/conf.py), so a
missing one is a hole in the site."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import ancf

# the submodules whose public functions are the package's API
SUBMODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(ancf.__path__, "ancf.")
    if not any(part.startswith("_") for part in m.name.split("."))
)


def _doc(obj) -> str:
    return (getattr(obj, "__doc__", None) or "").strip()


def _own_members(cls):
    """Public attributes the class defines itself (not those every object or exception has)."""
    base = BaseException if issubclass(cls, BaseException) else object
    for name, value in vars(cls).items():
        if name.startswith("_") or hasattr(base, name):
            continue
        yield name, value


def missing_docstrings() -> list[str]:
    missing = []
    for name in ancf.__all__:
        obj = getattr(ancf, name)
        if isinstance(obj, str):  # __version__
            continue
        if not _doc(obj):
            missing.append(f"ancf.{name}")
        if inspect.isclass(obj):
            for member, value in _own_members(obj):
                if isinstance(value, (staticmethod, classmethod)):
                    value = value.__func__
                if not (callable(value) or inspect.isdatadescriptor(value)):
                    continue  # a dataclass field's default value
                if not _doc(value):
                    missing.append(f"ancf.{name}.{member}")
    for modname in SUBMODULES:
        mod = importlib.import_module(modname)
        if not _doc(mod):
            missing.append(modname)
        for fname, f in vars(mod).items():
            if fname.startswith("_") or not inspect.isfunction(f) or f.__module__ != modname:
                continue
            if not _doc(f):
                missing.append(f"{modname}.{fname}")
    return missing


def test_the_check_sees_the_package():
    assert "ancf.io" in SUBMODULES and "Model" in ancf.__all__


def test_every_public_item_has_a_docstring():
    missing = missing_docstrings()
    assert not missing, "public items without a docstring:\n  " + "\n  ".join(missing)


def test_the_check_finds_a_missing_docstring(monkeypatch):
    def undocumented():
        pass

    monkeypatch.setattr(ancf.io, "undocumented", undocumented, raising=False)
    undocumented.__module__ = "ancf.io"
    assert "ancf.io.undocumented" in missing_docstrings()
