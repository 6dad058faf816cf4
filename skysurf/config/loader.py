"""Reading, overriding and writing scenarios; every user error becomes one InputError line.

``load_scenario`` reads a TOML file and validates it into a :class:`Scenario`. Whatever goes
wrong (a missing file, a TOML syntax error, an unknown key, a string where a number belongs, a
value out of range, a rule across fields) ends as :class:`skysurf.errors.InputError` naming
the file, the dotted key of the offending field (``soaring.z_min_m``,
``thermals.fixed.0.radius_m``, ``gliders.start.1``) and one short line saying what is wrong.
"""

from __future__ import annotations

import difflib
import tomllib
from pathlib import Path
from typing import Any, get_args

import tomli_w
from pydantic import BaseModel, ValidationError

from skysurf.config.scenario import RuleError, Scenario
from skysurf.errors import InputError
from skysurf.fdm.airframe import bundled_aircraft_dir

__all__ = [
    "DEFAULT_SCENARIO_FILE",
    "OVERRIDE_SOURCE",
    "bundled_scenarios_dir",
    "default_scenario",
    "dump_scenario",
    "load_scenario",
    "parse_scenario",
    "resolve_aircraft_folder",
    "scenario_with",
]

DEFAULT_SCENARIO_FILE = "paper.toml"
"""The bundled default is this file flown for 1 h with 4 gliders."""
OVERRIDE_SOURCE = "command line"
"""What an InputError names as its 'file' when an override is rejected."""


def bundled_scenarios_dir() -> Path:
    """The folder of bundled scenarios: skysurf/scenarios when installed, scenarios/ in a
    checkout."""
    package = Path(__file__).resolve().parents[1]
    installed = package / "scenarios"
    return installed if installed.is_dir() else package.parent / "scenarios"


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise InputError(path, one line, key=dotted.key)."""
    p = Path(path)
    if not p.exists():
        raise InputError(p, "scenario file not found")
    if p.is_dir():
        raise InputError(p, "is a folder, not a scenario file")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(p, "not a UTF-8 text file") from None
    except OSError as exc:
        raise InputError(p, f"cannot read the file: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, f"malformed TOML: {_one_line(str(exc))}") from None
    return parse_scenario(data, p)


def parse_scenario(data: dict[str, Any], source: str | Path = "<scenario>") -> Scenario:
    """Validate already-parsed TOML data; ``source`` is the file named in errors."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        key, message = _describe(errors[0])
        if len(errors) > 1:
            more = len(errors) - 1
            message += f" (and {more} more error{'s' if more > 1 else ''})"
        raise InputError(source, message, key=key) from None


def _describe(err: Any) -> tuple[str | None, str]:
    """The dotted key and a short one-line message of one pydantic error."""
    loc = [str(p) for p in err["loc"]]
    kind = err["type"]
    message = err["msg"]
    if kind == "value_error":
        cause = (err.get("ctx") or {}).get("error")
        message = str(cause) if cause is not None else message.removeprefix("Value error, ")
        if isinstance(cause, RuleError):
            loc.append(cause.key)
    elif kind == "extra_forbidden":
        message = "unknown key"
        close = difflib.get_close_matches(loc[-1], _known_keys(err["loc"][:-1]), n=1)
        if close:
            message += f" (did you mean {close[0]!r}?)"
    elif kind == "missing":
        message = "missing key"
    elif kind in ("too_long", "too_short"):
        ctx = err.get("ctx") or {}
        bound = "at most" if kind == "too_long" else "at least"
        limit = ctx.get("max_length" if kind == "too_long" else "min_length")
        message = f"should have {bound} {limit} items, got {ctx.get('actual_length')}"
    else:
        message = _TYPE_MESSAGES.get(kind, message.removeprefix("Input "))
        message += f", got {_short(err.get('input'))}"
    return (".".join(loc) or None), _one_line(message)


_TYPE_MESSAGES = {
    "float_type": "should be a number",
    "float_parsing": "should be a number",
    "finite_number": "should be a finite number",
    "int_type": "should be an integer",
    "int_from_float": "should be an integer",
    "bool_type": "should be true or false",
    "string_type": "should be a string",
    "tuple_type": "should be an array",
    "list_type": "should be an array",
    "model_type": "should be a table",
    "dict_type": "should be a table",
}


def _short(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _one_line(message: str) -> str:
    return " ".join(message.split())


def _known_keys(loc: tuple[Any, ...]) -> list[str]:
    """The keys of the section at ``loc`` (for 'did you mean'), [] if it is not a model."""
    model: type[BaseModel] | None = Scenario
    for part in loc:
        if model is None:
            return []
        if isinstance(part, int):
            continue
        field = model.model_fields.get(str(part))
        model = _inner_model(field.annotation) if field is not None else None
    return list(model.model_fields) if model is not None else []


def _inner_model(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


# --------------------------------------------------------------------------------------------
# Overrides, writing, the default
# --------------------------------------------------------------------------------------------


def scenario_with(
    scenario: Scenario,
    *,
    gliders: int | None = None,
    strategy: str | None = None,
    seed: int | None = None,
    duration_h: float | None = None,
    aircraft: str | Path | None = None,
    source: str | Path = OVERRIDE_SOURCE,
) -> Scenario:
    """The scenario with the CLI's overrides applied (None: keep) and validated again.

    ``aircraft`` is a folder as typed on the command line: if it exists relative to the
    current directory it is stored as an absolute path, otherwise as given (a bundled name,
    resolved by :func:`resolve_aircraft_folder`). A rejected value raises InputError naming
    ``source`` and the scenario key (``gliders.count``, ``strategy``, ...).
    """
    data = scenario.model_dump()
    if gliders is not None:
        data["gliders"]["count"] = gliders
    if strategy is not None:
        data["strategy"] = strategy
    if seed is not None:
        data["seed"] = seed
    if duration_h is not None:
        data["duration_h"] = duration_h
    if aircraft is not None:
        folder = Path(aircraft).expanduser()
        data["aircraft"]["folder"] = str(folder.resolve()) if folder.exists() else str(aircraft)
    return parse_scenario(data, source)


def dump_scenario(scenario: Scenario) -> str:
    """The scenario as TOML text that :func:`load_scenario` reads back to an equal Scenario
    (every value written out, unset optional values left out)."""
    header = f"# Resolved scenario {scenario.name!r}, written by skysurf.\n\n"
    data = scenario.model_dump(mode="json", exclude_none=True)
    # tomli-w spreads nested arrays over one line per number: keep the polygon on one line.
    polygon = data["region"].pop("polygon_m")
    text = tomli_w.dumps(data)
    vertices = ", ".join(f"[{float(x)!r}, {float(y)!r}]" for x, y in polygon)
    text = text.replace("[region]\n", f"[region]\npolygon_m = [{vertices}]\n", 1)
    return header + text


def default_scenario() -> Scenario:
    """The bundled default: the paper's setup (paper.toml) for 1 h with 4 gliders."""
    path = bundled_scenarios_dir() / DEFAULT_SCENARIO_FILE
    paper = load_scenario(path)
    data = scenario_with(paper, duration_h=1.0, gliders=4, source=path).model_dump()
    data["name"] = "default"
    data["description"] = "The paper's area and world (paper.toml), 4 gliders, 1 hour."
    return parse_scenario(data, path)


def resolve_aircraft_folder(scenario: Scenario, scenario_path: str | Path | None) -> Path:
    """The airframe folder ``aircraft.folder`` names.

    An absolute path is used as is; a relative one is looked up beside the scenario file
    (the current directory if ``scenario_path`` is None), then among the bundled airframes.
    Raises InputError naming the scenario file and ``aircraft.folder`` if none is a folder.
    Only the folder is found here; :func:`skysurf.fdm.airframe.resolve_airframe` checks it.
    """
    source = scenario_path if scenario_path is not None else "<scenario>"
    folder = scenario.aircraft.folder
    path = Path(folder).expanduser()
    key = "aircraft.folder"
    if path.is_absolute():
        if path.is_dir():
            return path
        what = "not a folder" if path.exists() else "not found"
        raise InputError(source, f"aircraft folder {folder} {what}", key=key)
    base = Path(scenario_path).resolve().parent if scenario_path is not None else Path.cwd()
    beside = base / path
    if beside.is_dir():
        return beside
    bundled_dir = bundled_aircraft_dir()
    bundled = bundled_dir / path
    if bundled.is_dir():
        return bundled
    names = []
    if bundled_dir.is_dir():
        names = sorted(p.name for p in bundled_dir.iterdir() if p.is_dir())
    raise InputError(
        source,
        f"aircraft folder {folder!r} found neither beside the scenario nor among the bundled"
        f" airframes ({', '.join(names) or 'none'})",
        key=key,
    )


def resolve_gains_file(scenario: Scenario, scenario_path: str | Path | None) -> Path | None:
    """The gains file ``aircraft.gains_file`` names (None when unset): an absolute path as
    is, a relative one beside the scenario file (the current directory without one). Raises
    InputError naming the scenario file and the key when it is not a file."""
    name = scenario.aircraft.gains_file
    if name is None:
        return None
    path = Path(name).expanduser()
    if not path.is_absolute():
        base = Path(scenario_path).resolve().parent if scenario_path is not None else Path.cwd()
        path = base / path
    if not path.is_file():
        source = scenario_path if scenario_path is not None else "<scenario>"
        raise InputError(source, f"gains file {name} not found", key="aircraft.gains_file")
    return path
