"""Keep JSBSim's C++ writes to stdout away from the user.

JSBSim prints a banner when an FGFDMExec is built and parse errors when a model is loaded,
on the process's file descriptor 1, whatever its debug level. Python's `sys.stdout` writes
to the same descriptor, so silencing has to happen at the descriptor level:

- `captured_native_output()` redirects fd 1 (and 2) to a temporary file around a block and
  hands back what JSBSim wrote, so errors can quote it in one line;
- `divert_native_stdout()` is for the CLI: it moves Python's stdout onto a duplicate of
  the real terminal and points fd 1 at a log file for the whole command, at no per-step cost.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
from collections.abc import Iterator


class NativeOutput:
    """Text written by native code inside a `captured_native_output` block."""

    def __init__(self) -> None:
        self.text = ""

    def last_line(self) -> str:
        """The last non-empty line, for one-line error messages."""
        lines = [ln.strip() for ln in self.text.splitlines() if ln.strip()]
        return lines[-1] if lines else ""

    def meaningful_lines(self) -> list[str]:
        """Lines that are not the start-up banner."""
        banner = ("JSBSim Flight Dynamics Model", "[JSBSim-ML", "JSBSim startup beginning")
        out = []
        for ln in self.text.splitlines():
            s = ln.strip()
            if s and not any(b in s for b in banner):
                out.append(s)
        return out


_diverted = False


@contextlib.contextmanager
def captured_native_output() -> Iterator[NativeOutput]:
    """Redirect fds 1 and 2 into a temporary file for the block; yields what was written."""
    result = NativeOutput()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        saved = [os.dup(1), os.dup(2)]
        try:
            os.dup2(tmp.fileno(), 1)
            os.dup2(tmp.fileno(), 2)
            yield result
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            tmp.seek(0)
            result.text = tmp.read().decode("utf-8", errors="replace")


def divert_native_stdout(log_path: str | None = None) -> None:
    """Point fd 1 at `log_path` (default: the null device) and keep Python's stdout on the terminal."""
    global _diverted
    if _diverted:
        return
    sys.stdout.flush()
    real = os.dup(1)
    target = os.open(log_path or os.devnull, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(target, 1)
    os.close(target)
    sys.stdout = io.TextIOWrapper(
        os.fdopen(real, "wb", buffering=0), encoding="utf-8", line_buffering=True
    )
    _diverted = True
