"""The `skysurf` command: one module per subcommand, each with `register(subparsers)`.

User errors end in one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

from skysurf import __version__
from skysurf.errors import SkysurfError
from skysurf.fdm.quiet import divert_native_stdout

EXIT_USER_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """argparse with the house rule for bad input: one line on stderr, exit 2."""

    def error(self, message: str):
        self.exit(EXIT_USER_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="skysurf", description="Cooperative soaring gliders in JSBSim.")
    p.add_argument("--version", action="version", version=f"skysurf {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    from skysurf.cli import (
        bench_paths,
        campaign,
        demo,
        field,
        polar,
        replay,
        report,
        run,
        step_response,
        tune,
        validate,
    )

    # one module per command, in the order of `skysurf --help`
    for command in (run, campaign, replay, report, validate, field, demo, polar, step_response):
        command.register(sub)
    bench_paths.register(sub)
    tune.register(sub)
    return p


def _interrupt_on_sigterm(signum, frame) -> None:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    divert_native_stdout()
    # `kill` and batch schedulers send SIGTERM: take the same path as Ctrl-C, so that a
    # campaign stops its workers and records what finished instead of leaving them orphaned
    signal.signal(signal.SIGTERM, _interrupt_on_sigterm)
    try:
        return int(args.func(args) or 0)
    except SkysurfError as exc:
        print(f"skysurf: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("skysurf: interrupted", file=sys.stderr)
        return 130
