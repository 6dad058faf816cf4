"""One registry type for every extension point: strategies, thermal models, planners, tuning
methods, inner loops, fault kinds.

A registry maps names to members in registration order (the order campaigns, tables and
`--help` list them in). A member is checked by the extension point's conformance check when
it is registered, so a bad plug-in fails where it is added, not in the middle of a mission.
Third parties add members without editing skysurf, either by calling `register()` or
through a Python entry point group (for example ``skysurf.strategies``) whose entry points
load to a member or to a zero-argument callable returning one (or an iterable of them).
Entry points are read once, on the first lookup.

An unknown name raises `UnknownNameError`, which the CLI renders as one line listing the
registered names (exit code 2). This module imports nothing of skysurf but `errors`, so
every layer may use it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from importlib.metadata import entry_points
from typing import Generic, TypeVar

from skysurf.errors import SkysurfError

T = TypeVar("T")


class UnknownNameError(SkysurfError, KeyError):
    """A name no registry member answers to; says which names are registered."""

    def __init__(self, kind: str, name: str, known: Iterable[str], where: str | None = None):
        self.kind = kind
        self.name = name
        self.known = tuple(known)
        prefix = f"{where}: " if where else ""
        listed = ", ".join(self.known) or "none"
        super().__init__(f"{prefix}unknown {kind} {name!r}; registered: {listed}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class RegistrationError(SkysurfError):
    """A member that fails its extension point's conformance check, or a taken name."""


class Registry(Generic[T]):
    """Named members of one extension point, in registration order.

    `kind` names the extension point in messages ("strategy", "thermal model").
    `name_of` reads a member's name (default: its ``name`` attribute). `check` is the
    conformance check: it raises (any exception) when a member breaks the contract.
    """

    def __init__(
        self,
        kind: str,
        *,
        entry_point_group: str | None = None,
        check: Callable[[T], None] | None = None,
        name_of: Callable[[T], str] | None = None,
    ):
        self.kind = kind
        self.entry_point_group = entry_point_group
        self._check = check
        self._name_of = name_of or (lambda m: m.name)  # type: ignore[attr-defined]
        self._members: dict[str, T] = {}
        self._aliases: dict[str, str] = {}
        self._plugins_loaded = entry_point_group is None

    def register(self, member: T, *, name: str | None = None, replace: bool = False) -> T:
        """Add `member` (checked first); returns it, so this also works as a decorator."""
        key = name or self._name_of(member)
        if not key or not isinstance(key, str):
            raise RegistrationError(f"{self.kind}: a member needs a non-empty name, got {key!r}")
        if not replace and (key in self._members or key in self._aliases):
            raise RegistrationError(f"{self.kind} {key!r} is registered already")
        if self._check is not None:
            try:
                self._check(member)
            except Exception as exc:
                raise RegistrationError(f"{self.kind} {key!r} fails its check: {exc}") from exc
        self._members[key] = member
        return member

    def alias(self, alias: str, name: str) -> None:
        """Let `alias` answer for the registered `name` (not listed among the names)."""
        if name not in self._members:
            raise RegistrationError(f"{self.kind} alias {alias!r}: no member {name!r}")
        self._aliases[alias] = name

    def unregister(self, name: str) -> None:
        """Remove a member (tests and plug-in reloads)."""
        self._members.pop(name, None)
        self._aliases = {a: n for a, n in self._aliases.items() if n != name and a != name}

    def canonical(self, name: str, where: str | None = None) -> str:
        """The registered name that `name` (a name or an alias) stands for."""
        self._load_plugins()
        if name in self._members:
            return name
        if name in self._aliases:
            return self._aliases[name]
        raise UnknownNameError(self.kind, name, self.names(), where)

    def get(self, name: str, where: str | None = None) -> T:
        """The member called `name`; `where` (a file and key) prefixes the error."""
        return self._members[self.canonical(name, where)]

    def __getitem__(self, name: str) -> T:
        return self.get(name)

    def __contains__(self, name: object) -> bool:
        self._load_plugins()
        return name in self._members or name in self._aliases

    def __iter__(self) -> Iterator[T]:
        self._load_plugins()
        return iter(list(self._members.values()))

    def __len__(self) -> int:
        self._load_plugins()
        return len(self._members)

    def names(self) -> tuple[str, ...]:
        """Registered names, in registration order (built-ins first, then plug-ins)."""
        self._load_plugins()
        return tuple(self._members)

    def _load_plugins(self) -> None:
        if self._plugins_loaded:
            return
        self._plugins_loaded = True
        for ep in entry_points(group=self.entry_point_group):
            try:
                loaded = ep.load()
                members = loaded() if callable(loaded) and not _is_member(loaded) else loaded
            except Exception as exc:
                raise RegistrationError(
                    f"{self.kind} entry point {ep.name!r} ({ep.value}) failed to load: {exc}"
                ) from exc
            if isinstance(members, list | tuple):
                for m in members:
                    self.register(m)
            else:
                self.register(members)


def _is_member(obj: object) -> bool:
    """A loaded entry point that is a member itself (has a name), not a factory of members."""
    return isinstance(getattr(obj, "name", None), str)
