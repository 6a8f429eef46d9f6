"""Sphinx configuration of the ancf documentation site.

Build: ``sphinx-build -W --keep-going -b html docs docs/_build/html`` (``scripts/test.sh`` does it
after ``maturin develop``; the API reference and the gallery import the compiled package).
``ANCF_DOCS_FAST=1`` runs the gallery in its fast mode (shorter runs, coarser meshes).

The scene file reference is generated: ``docs/scene_reference.py OUT.md`` (it reads the JSON
schema, ``ancf.scene_schema()``) writes ``docs/reference/scene_file.md`` before the build; while
that script is absent a placeholder page is written instead.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent

project = "ancf"
author = "the ancf authors"
copyright = "ancf authors, MIT OR Apache-2.0"
try:
    import ancf

    release = version = ancf.__version__
except ImportError:  # the API pages and the gallery need it; say so clearly
    raise SystemExit(
        "docs/conf.py: `import ancf` failed; build the extension first "
        "(maturin develop --release) in the environment that runs sphinx-build"
    ) from None

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "gallery/README.rst"]
myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

html_theme = "furo"
html_title = f"ancf {release}"
html_static_path: list[str] = []

# autodoc: the compiled classes carry their docstrings (PyO3) and text signatures; the Python
# layer's are numpy-style (napoleon).
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False

# The gallery: every docs/gallery/plot_*.py runs at build time; its figures, a downloadable
# script and a notebook land in docs/auto_examples (generated, not committed).
FAST = os.environ.get("ANCF_DOCS_FAST", "") not in ("", "0")
sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "within_subsection_order": "FileNameSortKey",
}

# nitpicky stays off: the compiled module's signatures name numpy / scipy types Sphinx cannot
# resolve without intersphinx (no network in CI).
suppress_warnings = ["myst.header"]


def _scene_reference() -> None:
    """Write docs/reference/scene_file.md: generated from the schema when
    docs/scene_reference.py exists, else a placeholder that says so."""
    out = DOCS / "reference" / "scene_file.md"
    out.parent.mkdir(exist_ok=True)
    script = DOCS / "scene_reference.py"
    if script.exists():
        subprocess.run([sys.executable, str(script), str(out)], check=True, cwd=ROOT)
        return
    out.write_text(
        "# Scene file reference\n\n"
        "This page is generated from the scene format's JSON schema by "
        "`docs/scene_reference.py` (not present in this checkout, so this is a placeholder).\n"
        "Until then the sections of a scene are described in the [user guide](../guide/index.md)"
        " and checked by `ancf check scene.toml`.\n"
    )


# The API page lists every name of ``ancf.__all__`` (grouped; a name added later lands under
# "Other"), so the reference cannot miss a public item.
API_GROUPS = {
    "Meshes, materials, models": [
        "Mesh",
        "Model",
        "Part",
        "SaintVenantKirchhoff",
        "NeoHookean",
        "NewtonianFluid",
    ],
    "Constraints": ["Constraints", "Reduction", "TimeFunction"],
    "Scenes, runs and studies": [
        "Scene",
        "Status",
        "scene_schema",
        "work_precision",
        "study",
        "Run",
    ],
    # "Errors": every exception class of ancf.__all__, found by type below
}
API_MODULES = ["ancf.scenes", "ancf.io", "ancf.studies", "ancf.stability", "ancf.report"]


def _directive(name: str) -> str:
    obj = getattr(ancf, name)
    if isinstance(obj, type) and issubclass(obj, BaseException):
        return f".. autoexception:: ancf.{name}\n"
    if isinstance(obj, type):
        return f".. autoclass:: ancf.{name}\n   :members:\n"
    return f".. autofunction:: ancf.{name}\n"


def _api_reference() -> None:
    """Write docs/reference/api.md from ``ancf.__all__``."""
    public = [n for n in ancf.__all__ if not n.startswith("_") and n != "scenes"]
    errors = [
        n
        for n in public
        if isinstance(getattr(ancf, n), type) and issubclass(getattr(ancf, n), BaseException)
    ]
    grouped = {n for names in API_GROUPS.values() for n in names} | set(errors)
    groups = {title: [n for n in names if n in public] for title, names in API_GROUPS.items()}
    groups["Errors"] = errors
    groups["Other"] = [n for n in public if n not in grouped]
    text = [
        "# Python API\n\n",
        "`import ancf`: the compiled core (`ancf._ancf`, PyO3, typed by `python/ancf/_ancf.pyi`)"
        " and the Python layer around it. Arrays are numpy, matrices scipy.sparse (CSC). This"
        " page is generated from `ancf.__all__` by `docs/conf.py`.\n\n",
    ]
    for title, names in groups.items():
        if not names:
            continue
        text.append(f"## {title}\n\n```{{eval-rst}}\n")
        text.extend(_directive(n) + "\n" for n in names)
        text.append("```\n\n")
    text.append("## Submodules\n\n```{eval-rst}\n")
    for mod in API_MODULES:
        text.append(f".. automodule:: {mod}\n   :members:\n\n")
    text.append("```\n")
    (DOCS / "reference" / "api.md").write_text("".join(text))


_scene_reference()
_api_reference()


def _escape_bars(app, what, name, obj, options, lines) -> None:
    """Docstrings write norms as ``|F_a - F_b|``; reST would read them as substitutions."""
    lines[:] = [line.replace("|", "\\|") for line in lines]


def setup(app) -> None:
    app.connect("autodoc-process-docstring", _escape_bars)
