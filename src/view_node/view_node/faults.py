"""A fault typed into the page: the same spec and the same checks as ``--fault``.

``TIME`` may be ``now`` (the view's simulated time); the checker is the command line's
own (``avionics_cli.flight.check_fault_specs``, passed in by ``./avionics view``), so a
wrong spec gets the very error text the CLI prints.
"""
from __future__ import annotations

import re

NOW = re.compile(r"@now(?=:|$)")


def resolve_now(text: str, now_s: float) -> str:
    """``irs_l:kill@now`` -> ``irs_l:kill@612.34s``.

    >>> resolve_now("irs_l:kill@now", 612.345)
    'irs_l:kill@612.35s'
    >>> resolve_now("adc_2:pitot_blockage@now:for=2m", 10)
    'adc_2:pitot_blockage@10.01s:for=2m'
    """
    # the next hundredth of a second: never before the time the page saw
    return NOW.sub(f"@{(int(now_s * 100 + 1) / 100):.2f}s", text.strip())


def check(text: str, now_s: float, checker) -> tuple[str | None, str]:
    """(the spec to send, message): the spec is None and the message the error when refused."""
    spec = resolve_now(text, now_s)
    if not spec:
        return None, "error: no fault given (UNIT:KIND@TIME[:KEY=VALUE,...], TIME may be 'now')"
    if checker is None:
        return None, "error: this view cannot check faults (start it with ./avionics view)"
    try:
        checker(spec)
    except (ValueError, RuntimeError) as exc:   # FaultSpecError, FlightError
        return None, f"error: {exc}"
    return spec, f"requested {spec}"
