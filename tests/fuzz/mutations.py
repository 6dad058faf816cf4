"""Hypothesis strategies that damage an input file the way users and disks do, and a tally of
what each kind of damage gave.

A TOML document (a bundled scenario, airframe.toml, a gains file) is parsed once; a mutation
picks one place in it and removes, renames, retypes or re-nests it, puts a value out of range,
a huge number, NaN or an infinity there, or damages the serialised bytes (non-UTF-8 bytes,
truncation). A JSON document the same. Any file's bytes can be truncated or flipped. Every
choice is drawn from hypothesis, so a failing example shrinks and replays.
"""

from __future__ import annotations

import contextlib
import copy
import datetime as dt
import json
import math
import signal
import tomllib
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd
import tomli_w
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

DOC_KINDS = (
    "remove",
    "rename",
    "retype",
    "out_of_range",
    "huge",
    "nan_inf",
    "nest",
    "non_utf8",
    "truncate",
)
"""The kinds of damage to a TOML or JSON document."""

BYTE_KINDS = ("truncate", "flip", "empty", "remove_file")
"""The kinds of damage to any file of a folder (a parquet table, say)."""

TABLE_KINDS = ("remove_column", "rename_column", "retype_column", "nan", "inf", "no_rows")
"""The kinds of damage to a table that is still a valid parquet file."""


def fuzz_settings(max_examples: int) -> settings:
    """A fixed budget and a fixed seed (derandomize): CI replays the same examples."""
    return settings(
        max_examples=max_examples,
        derandomize=True,
        database=None,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


@contextlib.contextmanager
def within(seconds: int = 10):
    """Fail (TimeoutError, so hypothesis shows the input) when the body takes longer: an input
    that makes skysurf hang is a bug as much as one that makes it crash."""

    def expire(signum, frame):
        raise TimeoutError(f"took more than {seconds} s")

    old = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


Path_ = tuple[Any, ...]


def paths(doc: Any, prefix: Path_ = ()) -> list[Path_]:
    """Every place in a parsed document (tables, arrays and leaves), depth first."""
    out: list[Path_] = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append((*prefix, k))
            out += paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out.append((*prefix, i))
            out += paths(v, (*prefix, i))
    return out


def _parent(doc: Any, path: Path_) -> Any:
    for p in path[:-1]:
        doc = doc[p]
    return doc


def _get(doc: Any, path: Path_) -> Any:
    for p in path:
        doc = doc[p]
    return doc


OTHER_TYPES: tuple[Any, ...] = (
    "text",
    "",
    7,
    -3,
    2.5,
    True,
    False,
    [1, 2, 3],
    ["a", "b"],
    [],
    {"a": 1},
    {},
    dt.date(2026, 12, 22),
    dt.datetime(2026, 12, 22, 10, 0, 0),
)
HUGE: tuple[Any, ...] = (1e308, -1e308, 10**30, -(10**30), 2**63, 2**63 - 1, 1e-308, 5e-324)
NON_FINITE: tuple[float, ...] = (math.nan, math.inf, -math.inf)


def _out_of_range(value: Any) -> list[Any]:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return [-1, 0, -1.0, 0.0, 1e9]
    return [-value, value * -1.5 - 1, 0, 0.0, -1, value * 1e6, value + 1e6, -1e-9, 1.0000001]


def _renamed(key: Any, how: int) -> Any:
    if not isinstance(key, str) or not key:
        return key
    return [key + "x", key[:-1], key.upper(), "_" + key, key.replace("_", "-"), key + " "][how]


@st.composite
def mutated_doc(draw, doc: dict, kinds: tuple[str, ...] = DOC_KINDS) -> tuple[str, Any]:
    """(kind, the damaged document): a dict for the structural kinds, bytes for non_utf8 and
    truncate (the TOML/JSON serialisation is done by the caller's `dump`, see `damage`)."""
    kind = draw(st.sampled_from(kinds))
    if kind in ("non_utf8", "truncate"):
        return kind, None  # applied to the bytes by `damage`
    doc = copy.deepcopy(doc)
    places = paths(doc)
    if kind in ("out_of_range", "huge", "nan_inf"):
        leaves = [p for p in places if isinstance(_get(doc, p), int | float)]
        places = leaves or places
    path = draw(st.sampled_from(places))
    parent, last, value = _parent(doc, path), path[-1], _get(doc, path)
    if kind == "remove":
        del parent[last]
    elif kind == "rename":
        if isinstance(parent, dict):
            new = _renamed(last, draw(st.integers(0, 5)))
            parent[new] = parent.pop(last)
        else:  # an array item: swap it for a table under a made-up key
            parent[last] = {"renamed": value}
    elif kind == "retype":
        parent[last] = draw(st.sampled_from([v for v in OTHER_TYPES if type(v) is not type(value)]))
    elif kind == "out_of_range":
        parent[last] = draw(st.sampled_from(_out_of_range(value)))
    elif kind == "huge":
        parent[last] = draw(st.sampled_from(HUGE))
    elif kind == "nan_inf":
        parent[last] = draw(st.sampled_from(NON_FINITE))
    elif kind == "nest":
        how = draw(st.integers(0, 3))
        if how == 0:
            parent[last] = {"value": value}
        elif how == 1:
            parent[last] = [value]
        elif how == 2 and isinstance(value, dict):
            parent[last] = [value, value]  # a table where an array of tables is not expected
        else:  # move this item into another table of the document
            tables = [p for p in paths(doc) if isinstance(_get(doc, p), dict) and p != path]
            if tables and isinstance(parent, dict):
                where = _get(doc, draw(st.sampled_from(tables)))
                if where is not parent:
                    where[last] = parent.pop(last)
            else:
                parent[last] = {"value": value}
    return kind, doc


def damage(draw, kind: str, doc: Any, text: str, dump: Callable[[Any], str]) -> bytes:
    """The file's new bytes: the damaged document dumped, or the original text damaged."""
    raw = text.encode("utf-8")
    if kind == "non_utf8":
        at = draw(st.integers(0, len(raw)))
        bad = draw(st.sampled_from([b"\xff", b"\xfe\xff", b"\xe9", b"\xc3\x28", b"\x80abc"]))
        return raw[:at] + bad + raw[at:]
    if kind == "truncate":
        return raw[: draw(st.integers(0, max(len(raw) - 1, 0)))]
    try:
        return dump(doc).encode("utf-8")
    except (TypeError, ValueError, OverflowError):
        # what the dumper cannot write (an int beyond 64 bits in TOML, say) is written raw
        return json.dumps(doc, default=str).encode("utf-8")


def toml_dump(doc: Any) -> str:
    return tomli_w.dumps(doc)


def json_dump(doc: Any) -> str:
    return json.dumps(doc, default=str, allow_nan=True)


def load_toml(path: Path) -> tuple[str, dict]:
    text = path.read_text(encoding="utf-8")
    return text, tomllib.loads(text)


@st.composite
def damaged_bytes(draw, raw: bytes) -> tuple[str, bytes | None]:
    """(kind, new bytes) for any file; None: remove the file."""
    kind = draw(st.sampled_from(BYTE_KINDS))
    if kind == "remove_file":
        return kind, None
    if kind == "empty":
        return kind, b""
    if kind == "truncate":
        return kind, raw[: draw(st.integers(0, max(len(raw) - 1, 0)))]
    data = bytearray(raw)
    for _ in range(draw(st.integers(1, 8))):
        at = draw(st.integers(0, max(len(data) - 1, 0)))
        if data:
            data[at] ^= draw(st.integers(1, 255))
    return kind, bytes(data)


@st.composite
def damaged_table(draw, df: Any) -> tuple[str, Any]:
    """(kind, the damaged DataFrame): a column removed, renamed or turned to text, NaN or an
    infinity in some rows of a column, or every row gone."""
    kind = draw(st.sampled_from(TABLE_KINDS))
    df = df.copy()
    if kind == "no_rows" or not len(df.columns):
        return "no_rows", df.iloc[:0]
    col = draw(st.sampled_from(list(df.columns)))
    if kind == "remove_column":
        return kind, df.drop(columns=[col])
    if kind == "rename_column":
        return kind, df.rename(columns={col: _renamed(col, draw(st.integers(0, 5)))})
    if kind == "retype_column":
        return kind, df.assign(**{col: df[col].astype(str)})
    if not len(df):
        return "no_rows", df
    rows = sorted(set(draw(st.lists(st.integers(0, len(df) - 1), min_size=1, max_size=5))))
    values = df[col].astype(object)
    if pd.api.types.is_numeric_dtype(df[col].dtype):
        values.iloc[rows] = math.nan if kind == "nan" else draw(st.sampled_from(NON_FINITE[1:]))
        values = values.astype(float)  # an id column of floats, a flag column of numbers
    else:
        values.iloc[rows] = None  # a text column with nulls
    return kind, df.assign(**{col: values})


class Tally:
    """Per target and kind: inputs tried, loaded as valid, refused with a clean error."""

    def __init__(self) -> None:
        self.tried: Counter = Counter()
        self.valid: Counter = Counter()
        self.clean: Counter = Counter()

    def add(self, target: str, kind: str, outcome: str) -> None:
        self.tried[target, kind] += 1
        {"valid": self.valid, "clean": self.clean}[outcome][target, kind] += 1

    def lines(self) -> list[str]:
        out = []
        for target, kind in sorted(self.tried):
            k = (target, kind)
            out.append(
                f"{target:12s} {kind:13s} tried {self.tried[k]:4d}  valid {self.valid[k]:4d}"
                f"  clean error {self.clean[k]:4d}"
            )
        return out
