"""Errors a user can cause, each rendered by the CLI as one line naming the file and the key."""

from __future__ import annotations

from pathlib import Path


class SkysurfError(Exception):
    """Base of every error the CLI reports as one line with exit code 2."""


class InputError(SkysurfError):
    """Bad input: a file, and optionally the key inside it, and what is wrong."""

    def __init__(self, path: str | Path, message: str, key: str | None = None):
        self.path = str(path)
        self.key = key
        self.detail = message
        where = f"{self.path}: {key}: " if key else f"{self.path}: "
        super().__init__(where + message)


class AirframeError(InputError):
    """An aircraft folder that cannot be loaded or lacks what skysurf needs."""


class FDMDivergedError(SkysurfError):
    """A glider's state stopped being finite or left the flight envelope."""

    def __init__(self, name: str, t_s: float, reason: str):
        self.name = name
        self.t_s = t_s
        self.reason = reason
        super().__init__(f"{name}: FDM diverged at t={t_s:.2f} s: {reason}")
