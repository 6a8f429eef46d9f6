"""The stub of the compiled module agrees with it (stubtest), and every public class, method and
property of the compiled classes has a docstring (``help(ancf.Mesh.box)`` says something)."""

import importlib.util
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import ancf._ancf as compiled

ALLOWLIST = Path(__file__).parent / "stubtest_allowlist.txt"


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None, reason="mypy is not installed")
def test_stubtest_is_clean():
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "ancf._ancf", "--allowlist", str(ALLOWLIST)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout + run.stderr


def _public_members():
    for cname in compiled.__all__:
        cls = getattr(compiled, cname)
        if not inspect.isclass(cls):
            continue
        yield cname, cls.__doc__
        for name, member in vars(cls).items():
            if name.startswith("_") and name != "__call__":
                continue
            yield f"{cname}.{name}", getattr(member, "__doc__", None)


@pytest.mark.parametrize("name, doc", list(_public_members()), ids=lambda v: str(v)[:40])
def test_every_public_member_has_a_docstring(name, doc):
    assert doc and doc.strip(), f"{name} has no docstring"


def test_help_of_box_names_the_arguments_and_shapes():
    doc = compiled.Mesh.box.__doc__
    assert "cells" in doc and "(nx, ny, nz)" in doc and "MAX_DOFS" in doc
