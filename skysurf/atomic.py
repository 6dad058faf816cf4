"""One atomic write for every file skysurf produces: bytes, text, JSON, tables and figures.

A leaf module (re-exported by :mod:`skysurf.runfolder`), so that every layer that writes a
file, the tuner's gains files included, can use it without importing the run-folder reader.

The data goes to a hidden temporary name beside the target and is renamed into place, so a
reader (or a killed process) never sees a half-written file.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

__all__ = ["write_atomic", "write_json"]


def _tmp(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp")


def write_atomic(path: str | Path, data: Any, **savefig_kw: Any) -> Path:
    """Write ``data`` to ``path`` atomically and return the path.

    ``data`` is bytes, a str (UTF-8), a pandas DataFrame (Parquet, without the index) or a
    matplotlib Figure (``savefig`` with ``savefig_kw``; the format from the suffix).
    """
    path = Path(path)
    tmp = _tmp(path)
    try:
        if isinstance(data, bytes | bytearray | memoryview):
            tmp.write_bytes(bytes(data))
        elif isinstance(data, str):
            tmp.write_bytes(data.encode("utf-8"))
        elif hasattr(data, "to_parquet"):
            data.to_parquet(tmp, index=False)
        elif hasattr(data, "savefig"):
            fmt = savefig_kw.pop("format", path.suffix.lstrip(".") or None)
            data.savefig(tmp, format=fmt, **savefig_kw)
        else:
            raise TypeError(f"write_atomic: cannot write a {type(data).__name__}")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_json(path: str | Path, obj: Any, **dumps_kw: Any) -> Path:
    """``obj`` as indented JSON (key order kept) with a final newline, atomically."""
    dumps_kw.setdefault("indent", 2)
    return write_atomic(path, json.dumps(obj, **dumps_kw) + "\n")
