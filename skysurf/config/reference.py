"""The scenario reference (docs/scenarios.md), generated from the pydantic schema.

Walks :class:`~skysurf.config.scenario.Scenario` and the models of its sections: one table per
TOML table, one row per key with its type, default, constraints and description. A key's
description is its ``Field(description=...)`` when set, else the comment written beside or
just above it in the model's source, so the reference says what the code says and cannot
drift from it (a test compares the committed file with this output).

    python -m skysurf.config.reference > docs/scenarios.md
"""

from __future__ import annotations

import ast
import inspect
import io
import re
import sys
import tokenize
import types
import typing
from functools import cache
from pathlib import Path

import annotated_types as at
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined

from skysurf.config.scenario import Scenario

COMMAND = "python -m skysurf.config.reference > docs/scenarios.md"

HEADER = f"""# Scenario reference

<!-- Generated from the scenario schema (skysurf/config/scenario.py); do not edit.
     Regenerate with: {COMMAND} -->

A scenario is a TOML file. Every key has a default except `name`, so a file holding only
`name = "..."` is the paper's set-up; unknown keys are rejected, and an error names the file
and the dotted key. Units are SI, with the unit in the key's name (`_m`, `_s`, `_mps`, `_hz`,
`_deg`, `_wh`); positions are metres east (`x_m`) and north (`y_m`) of the region's south-west
corner, altitudes are above sea level. `skysurf validate FILE` checks a file without flying it.
"""


# ---- descriptions from the source ---------------------------------------------------------


@cache
def _source_notes(path: str) -> dict[tuple[str, str], str]:
    """(class name, field name) -> the comment beside the field, else the comments just above
    it, else the string literal just below it, for every annotated field in the module."""
    text = Path(path).read_text(encoding="utf-8")
    comments: dict[int, str] = {}
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type == tokenize.COMMENT:
            comments[tok.start[0]] = tok.string.lstrip("#").strip()
    lines = text.splitlines()
    notes = {}
    for node in ast.walk(ast.parse(text)):
        if not isinstance(node, ast.ClassDef):
            continue
        body = node.body
        for k, item in enumerate(body):
            if not (isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name)):
                continue
            note = comments.get(item.end_lineno, "")
            if not note:
                above, line = [], item.lineno - 1
                while line in comments and lines[line - 1].lstrip().startswith("#"):
                    above.insert(0, comments[line])
                    line -= 1
                note = " ".join(above)
            after = body[k + 1] if k + 1 < len(body) else None
            if (
                not note
                and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant)
                and isinstance(after.value.value, str)
            ):
                note = " ".join(after.value.value.split())
            notes[(node.name, item.target.id)] = note
    return notes


def _description(model: type[BaseModel], name: str, info: FieldInfo) -> str:
    if info.description:
        return _markdown(" ".join(info.description.split()))
    for cls in model.__mro__:
        if name in getattr(cls, "__annotations__", {}):
            notes = _source_notes(inspect.getsourcefile(cls))
            return _markdown(notes.get((cls.__name__, name), ""))
    return ""


def _markdown(text: str) -> str:
    """reStructuredText roles and literals of a docstring as Markdown code."""
    text = re.sub(r":[a-z]+:`~?([^`]+)`", r"`\1`", text)
    return text.replace("``", "`")


def _first_sentence(text: str) -> str:
    """Up to the first full stop that ends a sentence (not "Alg. 1" or "Sec. 4.4")."""
    return re.split(r"\.\s+(?=[A-Z(`])", text, maxsplit=1)[0].rstrip(".")


def _doc(model: type[BaseModel]) -> str:
    """The model's docstring as one paragraph, without its leading [section] tag."""
    doc = _markdown(" ".join(inspect.cleandoc(model.__doc__ or "").split()))
    if doc.startswith("[") and "]: " in doc[:40]:
        doc = doc.split("]: ", 1)[1]
        doc = doc[:1].upper() + doc[1:]
    return doc


# ---- types, defaults and constraints -----------------------------------------------------


def _models_in(annotation) -> list[type[BaseModel]]:
    """The pydantic models an annotation holds (a table, an optional one, or a list of them)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for a in typing.get_args(annotation) for m in _models_in(a)]


def _type_name(annotation) -> str:
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _type_name(args[0])
    if origin is typing.Literal:
        return "one of " + ", ".join(f'`"{a}"`' if isinstance(a, str) else f"`{a}`" for a in args)
    if origin in (typing.Union, types.UnionType):
        named = [_type_name(a) for a in args if a is not type(None)]
        return " or ".join(named) + (" (optional)" if type(None) in args else "")
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"list of {_type_name(args[0])}"
        return "[" + ", ".join(_type_name(a) for a in args) + "]"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "table"
    names = {float: "float", int: "integer", str: "string", bool: "boolean"}
    return names.get(annotation, getattr(annotation, "__name__", str(annotation)))


def _value(v) -> str:
    if v is None:
        return "unset"
    if isinstance(v, bool):
        return "`true`" if v else "`false`"
    if isinstance(v, str):
        return f'`"{v}"`'
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e15:
        return f"`{v:.1f}`"
    if isinstance(v, tuple | list):
        if not v:
            return "`[]`"
        if isinstance(v[0], BaseModel):
            return f"{len(v)} entries"
        return "`" + repr(list(v)).replace("(", "[").replace(")", "]") + "`"
    if isinstance(v, BaseModel):
        return "its defaults"
    return f"`{v}`"


def _default(info: FieldInfo) -> str:
    if info.default_factory is not None:
        return _value(info.default_factory())
    if info.default is PydanticUndefined:
        return "required"
    return _value(info.default)


_BOUNDS = ((at.Gt, "gt", ">"), (at.Ge, "ge", "≥"), (at.Lt, "lt", "<"), (at.Le, "le", "≤"))


def _constraints(info: FieldInfo) -> str:
    out = []
    for meta in info.metadata:
        for kind, attr, sign in _BOUNDS:
            if isinstance(meta, kind):
                out.append(f"{sign} {getattr(meta, attr):g}")
        if isinstance(meta, at.MinLen) and meta.min_length:
            out.append(f"length ≥ {meta.min_length}")
        if isinstance(meta, at.MaxLen):
            out.append(f"length ≤ {meta.max_length}")
    return ", ".join(out)


# ---- the document ------------------------------------------------------------------------


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _emit(model: type[BaseModel], title: str, prefix: str, out: list[str]) -> None:
    """The table of one model, then the tables of the models it holds, depth first."""
    out += ["", f"## {title}", ""]
    doc = _doc(model)
    if doc:
        out += [doc, ""]
    out += ["| key | type | default | constraints | description |", "|---|---|---|---|---|"]
    inner = []
    for name, info in model.model_fields.items():
        kind = _type_name(info.annotation)
        nested = _models_in(info.annotation)
        if nested:
            many = kind.startswith("list of") or " or list of" in kind
            key = f"{prefix}.{name}" if prefix else name
            sub = f"[[{key}]]" if many else f"[{key}]"
            kind = f"{'list of tables' if many else 'table'}, see {sub}"
            if "(optional)" in _type_name(info.annotation):
                kind += " (optional)"
            inner.append((nested[0], sub, key))
        note = _description(model, name, info)
        if nested and not note:
            note = _first_sentence(_doc(nested[0]))
        cells = (f"`{name}`", kind, _default(info), _constraints(info), note)
        out.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    for sub_model, sub_title, key in inner:
        _emit(sub_model, sub_title, key, out)


def reference() -> str:
    """The whole reference as Markdown."""
    out = [HEADER.rstrip()]
    _emit(Scenario, "Top level", "", out)
    return "\n".join(out) + "\n"


def main() -> int:
    sys.stdout.write(reference())
    return 0


if __name__ == "__main__":
    sys.exit(main())
