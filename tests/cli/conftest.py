"""Fixtures of the CLI tests."""

from __future__ import annotations

import subprocess

import pytest


@pytest.fixture
def inproc(capsys, monkeypatch):
    """`skysurf ARGS` through `skysurf.cli.main` in this process (native stdout left alone),
    answered like a finished subprocess."""
    import skysurf.cli

    monkeypatch.setattr(skysurf.cli, "divert_native_stdout", lambda: None)
    monkeypatch.setattr(skysurf.cli.signal, "signal", lambda *a: None)

    def run(*args: str, cwd=None) -> subprocess.CompletedProcess:
        if cwd is not None:
            monkeypatch.chdir(cwd)
        capsys.readouterr()
        try:
            code = skysurf.cli.main(list(args))
        except SystemExit as exc:  # argparse
            code = exc.code
        out = capsys.readouterr()
        return subprocess.CompletedProcess(args, code, out.out, out.err)

    return run
