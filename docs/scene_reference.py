"""Write the scene file reference (Markdown, MyST) from the scene format's JSON Schema.

    python docs/scene_reference.py OUT.md [--schema SCHEMA.json]

Every section (``[mesh]``, ``[[body]]``, ``[container.motion]``, ...) gets a heading, its
description and a table of its fields: the field's full key, its type, unit, default, allowed
values and description. The time functions (a drive, a container's motion) are one section at the
end. The schema is ``python/ancf/scenes/scene.schema.json`` (what ``ancf schema`` prints; a test
keeps the two equal) unless ``--schema`` names another file; nothing here needs the compiled
extension, so the docs build can run it before anything is installed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "python" / "ancf" / "scenes" / "scene.schema.json"
#: The section of the time functions (the alternatives of a ``oneOf`` of tables).
DRIVES = "time-functions"


def resolve(schema: dict, node: dict) -> dict:
    """``node`` with a ``$ref`` (bare or as the one entry of ``allOf``) replaced by its target."""
    while True:
        if "$ref" in node:
            name = node["$ref"].rsplit("/", 1)[-1]
            node = schema["definitions"][name]
        elif len(node.get("allOf", [])) == 1 and "$ref" in node["allOf"][0]:
            node = node["allOf"][0]
        else:
            return node


def is_table(node: dict) -> bool:
    return "properties" in node


def table_alternatives(schema: dict, node: dict) -> list[dict] | None:
    """The alternatives of a ``oneOf`` whose every entry is a table (a time function)."""
    alts = [resolve(schema, a) for a in node.get("oneOf", [])]
    return alts if alts and all(is_table(a) for a in alts) else None


def tagged_union(schema: dict, node: dict) -> dict | None:
    """A ``oneOf`` of tables told apart by one constant field (``[material]``'s ``model``, one
    alternative per law) as one table: the tag with its words, then every alternative's
    fields, each saying which tag values take it."""
    alts = table_alternatives(schema, node)
    if not alts:
        return None
    first = alts[0]["properties"]
    tags = [
        k
        for k in first
        if all("const" in resolve(schema, a["properties"].get(k, {})) for a in alts)
    ]
    if not tags:
        return None
    tag = tags[0]
    props: dict = {
        tag: {
            "type": "string",
            "oneOf": [
                {"const": a["properties"][tag]["const"], "description": a.get("description", "")}
                for a in alts
            ],
            "description": "Which alternative (its fields below say which values take them).",
        }
    }
    takers: dict[str, list[str]] = {}
    for a in alts:
        value = a["properties"][tag]["const"]
        for name, field in a["properties"].items():
            if name != tag:
                props.setdefault(name, dict(field))
                takers.setdefault(name, []).append(f"`{value}`")
    for name, values in takers.items():
        desc = props[name].get("description", "")
        props[name]["description"] = f"{tag} = {', '.join(values)}: {desc}"
    return {
        "type": "object",
        "description": node.get("description", ""),
        "properties": props,
        "required": [tag],
    }


def words(schema: dict, node: dict) -> list[tuple[object, str]]:
    """The accepted values of an enumeration: ``(value, description)`` pairs."""
    node = resolve(schema, node)
    out: list[tuple[object, str]] = []
    for v in node.get("enum", []):
        out.append((v, ""))
    if "const" in node:
        out.append((node["const"], node.get("description", "")))
    for alt in node.get("oneOf", []) + node.get("anyOf", []):
        alt = resolve(schema, alt)
        if "const" in alt or "enum" in alt:
            out.extend(words(schema, alt))
    return out


def type_of(schema: dict, node: dict) -> str:
    node = resolve(schema, node)
    if table_alternatives(schema, node):
        return f"[time function](#{DRIVES})"
    alts = node.get("oneOf") or node.get("anyOf")
    if alts and not words(schema, node):
        return " or ".join(type_of(schema, a) for a in alts)
    t = node.get("type")
    if t == "array":
        items = resolve(schema, node.get("items", {}))
        n = node.get("minItems")
        inner = type_of(schema, items)
        if is_table(items):
            return "array of tables"
        if n is not None and n == node.get("maxItems"):
            if inner.startswith("array of ") and inner[9].isdigit():
                m = inner.split()[2]
                return f"{n}x{m} array of {inner.split(' ', 3)[3]}"
            return f"array of {n} {inner}s"
        return f"array of {inner}s"
    if is_table(node):
        return "table"
    if isinstance(t, list):
        return " or ".join(t)
    if t is None and words(schema, node):
        return "string"
    return str(t)


def code(v: object) -> str:
    return f"`{json.dumps(v)}`"


def bounds(node: dict) -> list[str]:
    out = []
    for key, sym in [
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ]:
        if key in node:
            out.append(f"{sym} {node[key]}")
    return out


def allowed(schema: dict, node: dict) -> str:
    node = resolve(schema, node)
    w = words(schema, node)
    if w:
        return ", ".join(code(v) for v, _ in w)
    parts = bounds(node)
    if node.get("type") == "array":
        items = resolve(schema, node.get("items", {}))
        sub = words(schema, items)
        if sub:
            parts.append("each one of " + ", ".join(code(v) for v, _ in sub))
        elif bounds(items):
            parts.append("each " + " and ".join(bounds(items)))
        if node.get("uniqueItems"):
            parts.append("no repeats")
    return ", ".join(parts)


def default(node: dict) -> str:
    if "default" not in node:
        return ""
    d = node["default"]
    if isinstance(d, dict):
        return "(table)"
    return code(d)


def cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def anchor(path: str) -> str:
    return "scene-" + path.replace(".", "-").replace("_", "-")


class Writer:
    def __init__(self, schema: dict):
        self.schema = schema
        self.out: list[str] = []
        self.drive_node: dict | None = None

    def section(self, path: str, node: dict, array: bool, level: int, where: str = "") -> None:
        heading = f"[[{path}]]" if array else f"[{path}]"
        self.out += [f"({anchor(path)})=", f"{'#' * level} `{heading}`", ""]
        desc = where or node.get("description", "")
        if desc:
            self.out += [desc, ""]
        required = set(node.get("required", []))
        rows = [
            "| Key | Type | Unit | Default | Allowed | Description |",
            "|---|---|---|---|---|---|",
        ]
        nested: list[tuple[str, dict, bool, str]] = []
        for name, field in node["properties"].items():
            target = resolve(self.schema, field)
            req = "**required.** " if name in required else ""
            rows.append(
                f"| `{path}.{name}` | {cell(type_of(self.schema, field))} "
                f"| {cell(field.get('x-unit', ''))} | {cell(default(field))} "
                f"| {cell(allowed(self.schema, field))} "
                f"| {cell(req + field.get('description', ''))} |"
            )
            # a tagged union inside a table (a part's `material`): its fields, as [material]'s
            tagged = None if is_table(target) else tagged_union(self.schema, target)
            if is_table(target):
                nested.append((f"{path}.{name}", target, False, field.get("description", "")))
            elif tagged:
                nested.append((f"{path}.{name}", tagged, False, field.get("description", "")))
            elif field.get("type") == "array" and is_table(
                resolve(self.schema, field.get("items", {}))
            ):
                items = resolve(self.schema, field["items"])
                nested.append((f"{path}.{name}", items, True, field.get("description", "")))
            elif table_alternatives(self.schema, target):
                self.drive_node = target
        self.out += rows + [""]
        for p, n, arr, d in nested:
            self.section(p, n, arr, min(level + 1, 4), d)

    def drives(self) -> None:
        node = self.drive_node
        if node is None:
            return
        self.out += [f"({DRIVES})=", "## Time functions", ""]
        self.out += [node.get("description", ""), ""]
        rows = [
            "| Key | Type | Unit | Default | Allowed | Description |",
            "|---|---|---|---|---|---|",
        ]
        for alt in table_alternatives(self.schema, node) or []:
            ((name, field),) = alt["properties"].items()
            target = resolve(self.schema, field)
            desc = alt.get("description", "") or field.get("description", "")
            rows.append(
                f"| `{name}` | {cell(type_of(self.schema, field))} "
                f"| {cell(field.get('x-unit', ''))} "
                f"| | {cell(allowed(self.schema, field))} | {cell(desc)} |"
            )
            if is_table(target):
                required = set(target.get("required", []))
                for sub, f in target["properties"].items():
                    req = "**required.** " if sub in required else ""
                    rows.append(
                        f"| `{name}.{sub}` | {cell(type_of(self.schema, f))} "
                        f"| {cell(f.get('x-unit', ''))} | {cell(default(f))} "
                        f"| {cell(allowed(self.schema, f))} "
                        f"| {cell(req + f.get('description', ''))} |"
                    )
        self.out += rows + [""]
        self.out += [
            "Written inline, e.g. `drive = { harmonic = { amplitude = 0.3, omega = 3.0 } }` or",
            "`x = { rate = 2.0 }`.",
            "",
        ]


def reference(schema: dict) -> str:
    """The reference page (Markdown) of ``schema``."""
    w = Writer(schema)
    w.out += [
        "(scene-reference)=",
        "# Scene file reference",
        "",
        "Generated from the scene format's JSON Schema (`ancf schema`, shipped as",
        "`ancf/scenes/scene.schema.json`; `ancf.scene_schema()` in Python), which is generated",
        "from the Rust spec types: this page, the schema and the parser cannot disagree on a",
        "field. A scene file is TOML; its first line",
        "",
        "```toml",
        "#:schema ./scene.schema.json",
        "```",
        "",
        "lets Taplo / Even Better TOML validate and complete the fields while you type (the",
        "shipped scenes carry it; give the schema's path relative to your file). Unknown keys are",
        "errors. An optional field without a default is left out (TOML has no null).",
        "",
        schema.get("description", ""),
        "",
    ]
    props = schema["properties"]
    required = schema.get("required", [])
    order = list(required) + sorted(k for k in props if k not in required)
    for name in order:
        field = props[name]
        target = resolve(schema, field)
        target = tagged_union(schema, target) or target
        desc = field.get("description", "")
        if name in required:
            desc = "**Required.** " + desc
        if is_table(target):
            w.section(name, target, False, 2, desc)
        elif field.get("type") == "array":
            w.section(name, resolve(schema, field["items"]), True, 2, desc)
    w.drives()
    return "\n".join(w.out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", type=Path, help="the Markdown file to write")
    p.add_argument("--schema", type=Path, default=SCHEMA, help=f"default: {SCHEMA}")
    a = p.parse_args(argv)
    schema = json.loads(a.schema.read_text())
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(reference(schema))
    return 0


if __name__ == "__main__":
    sys.exit(main())
