"""The generated scene file reference (``docs/scene_reference.py``): every field the schema
holds, and every field the parser reads back (``Scene.to_dict`` of the shipped scenes and of
scenes that set the optional sections), has a row in it."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

import ancf

ROOT = Path(__file__).resolve().parents[1]
DRIVE_WORDS = {"rate", "polynomial", "harmonic", "table"}


@pytest.fixture(scope="module")
def gen():
    spec = importlib.util.spec_from_file_location(
        "scene_reference", ROOT / "docs" / "scene_reference.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def page(gen, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "scene_reference.md"
    assert gen.main([str(out)]) == 0
    return out.read_text()


def _target(schema, node):
    while True:
        if "$ref" in node:
            node = schema["definitions"][node["$ref"].rsplit("/", 1)[-1]]
        elif len(node.get("allOf", [])) == 1 and "$ref" in node["allOf"][0]:
            node = node["allOf"][0]
        else:
            return node


def schema_keys(schema) -> set[str]:
    """Every key a scene can hold, as the reference writes it: dotted from the section
    (``container.motion.x``), the time functions' from their word (``harmonic.omega``)."""
    keys: set[str] = set()

    def walk(prefix: str, node: dict) -> None:
        node = _target(schema, node)
        if node.get("type") == "array" and "items" in node:
            walk(prefix, node["items"])
            return
        alts = [_target(schema, a) for a in node.get("oneOf", [])]
        if alts and all("properties" in a for a in alts):
            # tables told apart by a constant field ([material]'s model) are the section's
            # fields; the time functions' alternatives are their own words
            tagged = all(any("const" in f for f in a["properties"].values()) for a in alts)
            for a in alts:
                walk(prefix if tagged else "", a)
            return
        for name, field in node.get("properties", {}).items():
            key = f"{prefix}.{name}" if prefix else name
            keys.add(key)
            walk(key, field)

    walk("", schema)
    return keys


def missing(page: str, keys) -> list[str]:
    """The keys without a row (`` `mesh.size` ``) or a section heading (`` `[mesh]` ``)."""
    return sorted(k for k in keys if not any(f"`{w}`" in page for w in (k, f"[{k}]", f"[[{k}]]")))


def test_every_schema_field_has_a_row(page):
    keys = schema_keys(ancf.scene_schema())
    assert {"mesh.element", "material.bulk_modulus", "container.motion.x", "harmonic.omega"} <= keys
    assert len(keys) >= 90
    assert not missing(page, keys)


def test_a_missing_field_is_found(page):
    """The check can fail: a page without the ``material.density`` row misses it."""
    keys = schema_keys(ancf.scene_schema())
    cut = "\n".join(line for line in page.splitlines() if "`material.density`" not in line)
    assert missing(cut, keys) == ["material.density"]


def parser_keys(d: dict, prefix: str = "") -> set[str]:
    """The keys of a scene as the parser writes it back (``Scene.to_dict``)."""
    out: set[str] = set()
    for name, v in d.items():
        key = f"{prefix}.{name}" if prefix else name
        out.add(key)
        if isinstance(v, dict) and len(v) == 1 and set(v) <= DRIVE_WORDS:
            out |= parser_keys(v)  # a time function: its words are their own section
        elif isinstance(v, dict):
            out |= parser_keys(v, key)
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for x in v:
                out |= parser_keys(x, key)
    return out


def test_every_field_the_parser_reads_has_a_row(page):
    from test_schema import BAD, GOOD  # noqa: F401  (the agreement set's good scenes)

    scenes = [ancf.scenes.load(n) for n in ancf.scenes.names()]
    scenes += [ancf.Scene.from_toml(t) for t in GOOD.values()]
    keys: set[str] = set()
    for s in scenes:
        keys |= parser_keys(s.to_dict())
    assert {"static.load_steps", "dynamics.rho_inf", "body.mass", "joint.drive", "rate"} <= keys
    assert not missing(page, keys)
    # and the schema has every one of them (the parser's fields are the schema's)
    assert keys <= schema_keys(ancf.scene_schema())


def test_the_page_shows_type_unit_default_and_values(page):
    row = next(line for line in page.splitlines() if line.startswith("| `material.young_modulus`"))
    assert "| number | Pa |" in row and "> 0" in row
    row = next(line for line in page.splitlines() if line.startswith("| `dynamics.rho_inf`"))
    assert "`0.8`" in row and ">= 0" in row and "<= 1" in row
    row = next(line for line in page.splitlines() if line.startswith("| `mesh.element`"))
    assert '`"brick"`' in row and '`"hex8"`' in row and "**required.**" in row
    assert "## `[mesh]`" in page and "## `[[body]]`" in page and "`[container.motion]`" in page
    json.dumps(page)  # plain text
