"""The options several commands share, each defined once, and the rules that go with them.

- Lists and ranges of whole numbers (``--seeds 1-5``, ``--seeds 3,7``, ``--gliders 2-6``,
  ``--gliders 2,4``) are parsed by :func:`skysurf.ranges.parse_int_list`.
- An output that exists and is not empty is refused unless ``--force`` (:func:`claim_output`).
- Durations are given in hours (``--duration-h``), as the scenario's ``duration_h``.
- An old spelling keeps working and prints one deprecation line on stderr (:func:`deprecated`).

Every bad value ends in one line naming the option, exit 2 (an InputError).
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from skysurf.errors import InputError

WHERE = "command line"
S_PER_H = 3600.0


def deprecated(old: str, new: str) -> None:
    """One line on stderr: `old` still works, `new` is the spelling to use."""
    print(f"skysurf: deprecated: {old}; use {new}", file=sys.stderr)


# --------------------------------------------------------------------------------------------
# Option definitions
# --------------------------------------------------------------------------------------------


def add_scenario(p: argparse.ArgumentParser, *, optional: bool = False) -> None:
    if optional:
        p.add_argument("scenario", nargs="?", default=None, help="scenario TOML file")
    else:
        p.add_argument("scenario", help="scenario TOML file")


def add_seed(p: argparse.ArgumentParser, help: str = "scenario seed") -> None:
    p.add_argument("--seed", type=int, default=None, metavar="K", help=help)


def add_seeds(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seeds", default=None, metavar="LIST", help="seeds, e.g. 1-5 or 3,7")


def add_gliders(p: argparse.ArgumentParser, *, several: bool) -> None:
    help = "fleet sizes, e.g. 2-6 or 2,4" if several else "number of gliders"
    p.add_argument("--gliders", default=None, metavar="LIST" if several else "N", help=help)


def add_strategy(p: argparse.ArgumentParser) -> None:
    from skysurf.cli import names

    listed = ", ".join(names.strategies().names())
    p.add_argument("--strategy", default=None, metavar="NAME", help=f"one of: {listed}")


def add_strategies(p: argparse.ArgumentParser) -> None:
    from skysurf.cli import names

    p.add_argument(
        "--strategies",
        default=None,
        metavar="LIST",
        help=f"all (the campaign's: {', '.join(names.campaign_strategies())}), or a "
        f"comma-separated list of: {', '.join(names.strategies().names())}",
    )


def add_thermal_model(p: argparse.ArgumentParser) -> None:
    p.add_argument("--thermal-model", default=None, metavar="NAME", help="thermal model name")


def add_sensing(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--sensing",
        default=None,
        choices=("paper", "ekf"),
        help="lift sensing: the paper's detector and centring law, or the thermal EKF",
    )


def add_aircraft(p: argparse.ArgumentParser) -> None:
    p.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")


def add_fdm_hz(p: argparse.ArgumentParser) -> None:
    from skysurf.interfaces.rates import Rates

    default = Rates().fdm_hz
    p.add_argument(
        "--fdm-hz",
        type=int,
        default=default,
        metavar="HZ",
        help=f"JSBSim's rate, as the scenario's [rates] fdm_hz (default {default})",
    )


def add_out(p: argparse.ArgumentParser, what: str = "output folder") -> None:
    p.add_argument("--out", metavar="DIR", default=None, help=what)


def add_force(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--force", action="store_true", help="replace an output that exists and is not empty"
    )


def add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print the result as JSON")


def add_quiet(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_duration_h(p: argparse.ArgumentParser, *, default_h: float | None = None) -> None:
    p.add_argument(
        "--duration-h", type=float, default=default_h, metavar="H", help="length in hours"
    )


class _SecondsAlias(argparse.Action):
    """``--duration-s S``: the older spelling, stored as ``duration_h``."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        deprecated(f"{option_string} S", "--duration-h H")
        setattr(namespace, self.dest, float(values) / S_PER_H)


def add_duration_s_alias(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--duration-s",
        dest="duration_h",
        type=float,
        action=_SecondsAlias,
        metavar="S",
        help="deprecated: the length in seconds (use --duration-h)",
    )


# --------------------------------------------------------------------------------------------
# Reading the values
# --------------------------------------------------------------------------------------------


def int_list(text: str, option: str, *, minimum: int = 0) -> tuple[int, ...]:
    """The numbers of "1-5" or "3,7" given to `option`; InputError naming it otherwise."""
    from skysurf.ranges import parse_int_list

    try:
        return parse_int_list(text, minimum=minimum)
    except ValueError as exc:
        raise InputError(WHERE, str(exc), key=option) from None


def fdm_hz(args: argparse.Namespace, *, multiple_of: int = 1) -> int:
    """`--fdm-hz`, checked: positive and a multiple of `multiple_of` (a recording rate)."""
    hz = args.fdm_hz
    if hz <= 0 or hz % multiple_of:
        need = "positive" if multiple_of == 1 else f"a positive multiple of {multiple_of}"
        raise InputError(WHERE, f"must be {need} (got {hz})", key="--fdm-hz")
    return hz


def fleet_sizes(args: argparse.Namespace, default: str) -> tuple[int, ...]:
    """``--gliders`` as fleet sizes (a list or range; `default` when not given)."""
    return int_list(args.gliders or default, "--gliders", minimum=1)


def one_fleet_size(args: argparse.Namespace) -> int | None:
    """``--gliders`` for a command that flies one fleet: one number (None: the scenario's)."""
    if args.gliders is None:
        return None
    sizes = int_list(args.gliders, "--gliders", minimum=1)
    if len(sizes) != 1:
        raise InputError(
            WHERE, f"{args.gliders!r}: one fleet size here (a campaign flies several)", "--gliders"
        )
    return sizes[0]


def seed_list(args: argparse.Namespace, default: tuple[int, ...]) -> tuple[int, ...]:
    """``--seeds LIST`` or ``--seed K``; a bare ``--seeds N`` keeps meaning 1..N (deprecated)."""
    from skysurf.ranges import is_bare_number

    seeds, seed = getattr(args, "seeds", None), getattr(args, "seed", None)
    if seeds is not None and seed is not None:
        raise InputError(WHERE, "give --seed K or --seeds LIST, not both", key="--seeds")
    if seed is not None:
        if seed < 0:
            raise InputError(WHERE, f"{seed}: a seed is >= 0", key="--seed")
        return (seed,)
    if seeds is None:
        return default
    if is_bare_number(seeds):
        n = int(seeds)
        if n < 1:
            raise InputError(WHERE, f"{seeds!r}: expected seeds such as 1-5 or 3,7", "--seeds")
        deprecated(f"--seeds {n} (seeds 1..{n})", f"--seeds 1-{n}, or --seed K for one seed")
        return tuple(range(1, n + 1))
    return int_list(seeds, "--seeds", minimum=0)


def claim_output(path: Path, force: bool, option: str = "--out", also: str = "") -> Path:
    """`path`, ready to be written: refused (InputError, exit 2) if it exists and is not
    empty, unless `force`, which removes it first (`also` names another way out, e.g.
    "or --resume"). The working folder and its parents are never removed."""
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return path
    if path.is_dir() and not any(path.iterdir()):
        return path
    if not force:
        hint = f"add --force to replace it{' ' + also if also else ''}"
        raise InputError(path, f"exists and is not empty; {hint}", key=option)
    here = Path.cwd().resolve()
    if path.is_dir() and not path.is_symlink():
        if path.resolve() in (here, *here.parents):
            raise InputError(path, "is the working folder or one of its parents", key=option)
        shutil.rmtree(path)
    else:
        path.unlink()
    return path
