"""The registry every extension point shares: order, aliases, checks, unknown names."""

from dataclasses import dataclass

import pytest

from skysurf.registry import RegistrationError, Registry, UnknownNameError


@dataclass(frozen=True)
class Member:
    name: str
    ok: bool = True


def _check(m: Member) -> None:
    if not m.ok:
        raise ValueError("not ok")


def test_members_keep_registration_order_and_aliases_resolve():
    reg: Registry[Member] = Registry("widget", check=_check)
    b, a = reg.register(Member("b")), reg.register(Member("a"))
    reg.alias("bee", "b")
    assert reg.names() == ("b", "a")
    assert reg["bee"] is b and reg.get("a") is a
    assert "bee" in reg and "c" not in reg
    assert reg.canonical("bee") == "b"


def test_unknown_name_is_one_line_listing_the_registered_names():
    reg: Registry[Member] = Registry("widget")
    reg.register(Member("x"))
    reg.register(Member("y"))
    with pytest.raises(UnknownNameError) as info:
        reg.get("z", where="s.toml: widget")
    assert str(info.value) == "s.toml: widget: unknown widget 'z'; registered: x, y"
    assert "\n" not in str(info.value)


def test_a_member_failing_its_check_or_taking_a_name_is_refused():
    reg: Registry[Member] = Registry("widget", check=_check)
    with pytest.raises(RegistrationError, match="fails its check: not ok"):
        reg.register(Member("bad", ok=False))
    assert "bad" not in reg
    reg.register(Member("x"))
    with pytest.raises(RegistrationError, match="registered already"):
        reg.register(Member("x"))
    reg.register(Member("x"), replace=True)
    reg.unregister("x")
    assert reg.names() == ()
