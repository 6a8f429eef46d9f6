"""The scene format's JSON Schema (``ancf schema``, ``ancf.scene_schema()``, the shipped
``ancf/scenes/scene.schema.json``): the committed file is the generated one, every shipped scene
names it on its first line (Taplo's directive) and validates against it, and the schema and the
parser agree on a set of good and bad scenes (each good one accepted by both, each bad one
refused by both). The parser's side is ``Scene.from_toml`` followed by ``ancf check`` (everything
a run builds before its first step)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

import ancf
from ancf import _ancf
from ancf.__main__ import main

DATA = Path(__file__).parent / "data"

jsonschema = pytest.importorskip("jsonschema")
if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.9 / 3.10
    tomllib = pytest.importorskip("tomli")

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "python" / "ancf" / "scenes"
SHIPPED_SCHEMA = SCENES / "scene.schema.json"
DIRECTIVE = "#:schema ./scene.schema.json"


@pytest.fixture(scope="module")
def validator():
    schema = ancf.scene_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def test_the_shipped_schema_is_what_ancf_schema_prints(capfd):
    assert SHIPPED_SCHEMA.read_text() == _ancf._scene_schema(), (
        "python/ancf/scenes/scene.schema.json is stale: run "
        "`cargo run --release -p ancf-cli -- schema > python/ancf/scenes/scene.schema.json`"
    )
    assert ancf.scene_schema() == json.loads(SHIPPED_SCHEMA.read_text())
    assert main(["schema"]) == 0
    assert json.loads(capfd.readouterr().out) == ancf.scene_schema()


@pytest.mark.parametrize("path", sorted(SCENES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_scene_names_the_schema_and_validates(path, validator):
    text = path.read_text()
    assert text.splitlines()[0] == DIRECTIVE
    errors = [f"{list(e.path)}: {e.message}" for e in validator.iter_errors(tomllib.loads(text))]
    assert not errors, errors
    # the directive is a comment: the parser reads the file as before
    ancf.Scene.from_toml(text)


BASE = (DATA / "schema_base.toml").read_text()

FLUID = (DATA / "schema_fluid.toml").read_text()

DYN = """
[dynamics]
t_end = 0.01
dt = 0.005
rho_inf = 0.9
integrator = "generalized_alpha"
linear_solver = "direct"

[[probe]]
name = "tip"
kind = "position"
point = [1.0, 0.05, 0.05]
"""

GOOD = {
    "static brick": BASE,
    "alias element name": BASE.replace('"brick"', '"Brick3843"'),
    "integer for a number": BASE.replace("1.0e7", "10000000"),
    "six tets per cell": BASE.replace('"brick"', '"tet4"').replace(
        "cells = [2, 1, 1]", "cells = [2, 1, 1]\ntets_per_cell = 6"
    ),
    # damping acts on strain rates: a dynamic run (a static one refuses the field)
    "neo-hookean with damping": BASE.replace(
        'model = "saint_venant_kirchhoff"', 'model = "neo_hookean"\ndamping = 0.01'
    )
    + DYN,
    "dynamic with a probe": BASE + DYN,
    "mooney-rivlin solid": BASE.replace(
        'model = "saint_venant_kirchhoff"\nyoung_modulus = 1.0e7\npoisson_ratio = 0.3',
        'model = "mooney_rivlin"\nc10 = 2.0e6\nc01 = 5.0e5\nbulk_modulus = 1.0e7',
    ),
    "fluid in a tank": FLUID,
    "fluid, mixed form": FLUID.replace(
        # k above the mixed form's default k_s = 1e6 (at or below it the form has no effect
        # and the scene is refused)
        "bulk_modulus = 1.0e6",
        'bulk_modulus = 1.0e8\nincompressibility = "mixed_constant"',
    ),
    "revolute joint driven": BASE.replace("[[clamp]]\naxis = 0\nvalue = 0.0\n", "")
    + DYN
    + """
[[body]]
name = "arm"
mass = 2.0
size = [0.1, 0.1, 0.1]
position = [-0.05, 0.05, 0.05]

[[joint]]
kind = "revolute"
body = "arm"
point = [-0.05, 0.05, 0.05]
axis = [0.0, 1.0, 0.0]
drive = { rate = 1.0 }

[[joint]]
kind = "spherical"
body = "arm"
point = [0.0, 0.05, 0.05]
""",
}

BAD = {
    "unknown field": BASE.replace("cells = [2, 1, 1]", "cells = [2, 1, 1]\ncell = 3"),
    "misspelled element": BASE.replace('"brick"', '"brik"'),
    "zero cells": BASE.replace("[2, 1, 1]", "[0, 1, 1]"),
    "negative cells": BASE.replace("[2, 1, 1]", "[-1, 1, 1]"),
    "two cell counts": BASE.replace("[2, 1, 1]", "[2, 1]"),
    "negative size": BASE.replace("[1.0, 0.1, 0.1]", "[1.0, -0.1, 0.1]"),
    "no density": BASE.replace("density = 1000.0\n", ""),
    "a string for a number": BASE.replace("density = 1000.0", 'density = "1000"'),
    "unknown material": BASE.replace("saint_venant_kirchhoff", "rubber"),
    "poisson ratio 0.5": BASE.replace("poisson_ratio = 0.3", "poisson_ratio = 0.5"),
    "no young's modulus": BASE.replace("young_modulus = 1.0e7\n", ""),
    "a solid with a viscosity": BASE.replace(
        "density = 1000.0", "density = 1000.0\nviscosity = 1.0"
    ),
    "zero young's modulus": BASE.replace("1.0e7", "0.0"),
    "clamp axis 3": BASE.replace("axis = 0", "axis = 3"),
    "seven tets per cell": BASE.replace('"brick"', '"tet4"').replace(
        "cells = [2, 1, 1]", "cells = [2, 1, 1]\ntets_per_cell = 7"
    ),
    "zero load steps": BASE + "[static]\nload_steps = 0\n",
    "rho_inf above 1": BASE + DYN.replace("rho_inf = 0.9", "rho_inf = 1.5"),
    "zero time step": BASE + DYN.replace("dt = 0.005", "dt = 0.0"),
    "zero output_every": BASE + DYN.replace("rho_inf = 0.9", "output_every = 0"),
    "unknown integrator": BASE + DYN.replace('"generalized_alpha"', '"rk4"'),
    "unknown linear solver": BASE + DYN.replace('"direct"', '"lu"'),
    "unknown probe kind": BASE + DYN.replace('"position"', '"positon"'),
    "a fluid without viscosity": FLUID.replace("viscosity = 0.001\n", ""),
    "a mooney-rivlin solid with a Young's modulus": BASE.replace(
        'model = "saint_venant_kirchhoff"\nyoung_modulus = 1.0e7\npoisson_ratio = 0.3',
        'model = "mooney_rivlin"\nc10 = 2.0e6\nc01 = 5.0e5\nbulk_modulus = 1.0e7\n'
        "young_modulus = 1.0",
    ),
    "a fluid with a Young's modulus": FLUID.replace(
        "density = 1000.0", "density = 1000.0\nyoung_modulus = 1.0e7"
    ),
    "a fluid with damping": FLUID.replace("density = 1000.0", "density = 1000.0\ndamping = 0.1"),
    "unknown incompressibility": FLUID.replace(
        "bulk_modulus = 1.0e6", 'bulk_modulus = 1.0e6\nincompressibility = "mixd"'
    ),
    "unknown wall": FLUID.replace('"bottom"]', '"top"]'),
    "a wall twice": FLUID.replace('"bottom"]', '"bottom", "x-"]'),
    "unknown time function": FLUID.replace("harmonic = {", "sine = {"),
    "two time functions": FLUID.replace(
        "{ harmonic = { amplitude = 0.3, omega = 3.0 } }",
        "{ rate = 1.0, harmonic = { amplitude = 0.3, omega = 3.0 } }",
    ),
    "a harmonic without omega": FLUID.replace(", omega = 3.0", ""),
    "negative container size": FLUID.replace(
        "size = [1.0, 1.0, 1.0]\nwalls", "size = [1.0, -1.0, 1.0]\nwalls"
    ),
    "a misspelled section": BASE.replace("[mesh]", "[meshes]"),
}


def _parser_accepts(text: str, tmp_path: Path, capfd) -> tuple[bool, str]:
    try:
        ancf.Scene.from_toml(text)
    except ancf.AncfError as e:
        return False, str(e)
    f = tmp_path / "scene.toml"
    f.write_text(text)
    code = main(["check", str(f)])
    err = capfd.readouterr().err
    return code == 0, err


@pytest.mark.parametrize("name", list(GOOD))
def test_a_good_scene_is_accepted_by_the_schema_and_the_parser(name, validator, tmp_path, capfd):
    text = GOOD[name]
    errors = [f"{list(e.path)}: {e.message}" for e in validator.iter_errors(tomllib.loads(text))]
    assert not errors, errors
    ok, err = _parser_accepts(text, tmp_path, capfd)
    assert ok, err


@pytest.mark.parametrize("name", list(BAD))
def test_a_bad_scene_is_refused_by_the_schema_and_the_parser(name, validator, tmp_path, capfd):
    text = BAD[name]
    assert not validator.is_valid(tomllib.loads(text)), "the schema accepts it"
    ok, _ = _parser_accepts(text, tmp_path, capfd)
    assert not ok, "the parser accepts it"


def test_the_schema_describes_fields_with_units_and_defaults():
    s = ancf.scene_schema()
    assert s["$schema"] == "http://json-schema.org/draft-07/schema#"
    # one alternative per law (a oneOf on `model`), each with its own fields
    laws = s["definitions"]["MaterialSpec"]["oneOf"]
    by_model = {alt["properties"]["model"]["const"]: alt for alt in laws}
    assert set(by_model["mooney_rivlin"]["properties"]) == {
        "model",
        "c10",
        "c01",
        "bulk_modulus",
        "density",
    }
    assert by_model["mooney_rivlin"]["properties"]["c10"]["x-unit"] == "Pa"
    mat = by_model["saint_venant_kirchhoff"]["properties"]
    assert (
        mat["young_modulus"]["x-unit"] == "Pa"
        and "Young's modulus" in mat["young_modulus"]["description"]
    )
    assert mat["density"]["x-unit"] == "kg/m^3"
    dyn = s["definitions"]["DynamicSpec"]["properties"]
    assert dyn["rho_inf"]["default"] == 0.8 and dyn["dt"]["x-unit"] == "s"
    assert s["properties"]["static"]["default"]["load_steps"] == 1
    # TOML has no null: optional fields take their value's type only
    assert "null" not in json.dumps(s["definitions"]["MeshSpec"])
