"""Keep JSBSim's own output away from the user.

JSBSim prints a banner when an FGFDMExec is built, parse errors when a model loads and
warnings while it runs, whatever its debug level. Its Python binding routes C++ `cout`
through Python's `sys.stdout` object, and native code may also write to file descriptor 1,
so silencing covers both levels:

- `captured_native_output()` swaps `sys.stdout`/`sys.stderr` for buffers and points fds 1
  and 2 at a temporary file around a block, then hands back what was written, so an error
  can quote JSBSim's reason in one line;
- `divert_native_stdout()` is for the CLI: for the whole command `sys.stdout` and fd 1 go
  to the null device (or a log), and the command writes its own output to `console()`, a
  stream on the real terminal. It costs nothing per FDM step.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
from collections.abc import Iterator
from typing import TextIO

_console: TextIO | None = None


class NativeOutput:
    """Text written by JSBSim inside a `captured_native_output` block."""

    def __init__(self) -> None:
        self.text = ""

    def meaningful_lines(self) -> list[str]:
        """Lines that are not the start-up banner."""
        banner = ("JSBSim Flight Dynamics Model", "[JSBSim-ML", "JSBSim startup beginning")
        return [
            s
            for s in (ln.strip() for ln in self.text.splitlines())
            if s and not any(b in s for b in banner)
        ]


@contextlib.contextmanager
def captured_native_output() -> Iterator[NativeOutput]:
    """Capture everything written to stdout/stderr (Python objects and fds) inside the block."""
    result = NativeOutput()
    py_buf = io.StringIO()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        saved = [os.dup(1), os.dup(2)]
        try:
            os.dup2(tmp.fileno(), 1)
            os.dup2(tmp.fileno(), 2)
            with contextlib.redirect_stdout(py_buf), contextlib.redirect_stderr(py_buf):
                yield result
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            tmp.seek(0)
            fd_text = tmp.read().decode("utf-8", errors="replace")
            result.text = py_buf.getvalue() + fd_text


def divert_native_stdout(log_path: str | None = None) -> TextIO:
    """Send stdout (object and fd 1) to `log_path` or the null device; return the console."""
    global _console
    if _console is not None:
        return _console
    sys.stdout.flush()
    real_fd = os.dup(1)
    _console = io.TextIOWrapper(
        os.fdopen(real_fd, "wb", buffering=0), encoding="utf-8", line_buffering=True
    )
    sink = os.open(log_path or os.devnull, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(sink, 1)
    os.close(sink)
    sys.stdout = open(log_path or os.devnull, "a", encoding="utf-8")  # noqa: SIM115
    return _console


def console() -> TextIO:
    """Where user-facing output goes: the real stdout, also after `divert_native_stdout`."""
    return _console if _console is not None else sys.stdout
