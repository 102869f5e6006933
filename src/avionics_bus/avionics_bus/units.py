"""Engineering units at the edges: the label table's units and their SI equivalents.

Cores work in SI only. A unit here is ``si = value * scale + offset``.

>>> to_si(35000, 'ft')
10668.0
>>> round(from_si(to_si(250, 'kt'), 'kt'), 9)
250.0
>>> round(to_si(-56.5, 'C'), 9)
216.65
"""
from __future__ import annotations

import math

FT = 0.3048
KT = 1852.0 / 3600.0
NM = 1852.0
FT_PER_MIN = FT / 60.0
LB = 0.45359237
G0 = 9.80665
DEG = math.pi / 180.0

# name -> (scale, offset, SI unit)
UNITS: dict[str, tuple[float, float, str]] = {
    "ft": (FT, 0.0, "m"),
    "m": (1.0, 0.0, "m"),
    "nm": (NM, 0.0, "m"),
    "kt": (KT, 0.0, "m/s"),
    "ft/min": (FT_PER_MIN, 0.0, "m/s"),
    "mach": (1.0, 0.0, "1"),
    "deg": (DEG, 0.0, "rad"),
    "deg/s": (DEG, 0.0, "rad/s"),
    "g": (G0, 0.0, "m/s2"),
    "C": (1.0, 273.15, "K"),
    "hPa": (100.0, 0.0, "Pa"),
    "lb": (LB, 0.0, "kg"),
    "kg": (1.0, 0.0, "kg"),
    "lb/h": (LB / 3600.0, 0.0, "kg/s"),
    "kg/h": (1.0 / 3600.0, 0.0, "kg/s"),
    "%": (0.01, 0.0, "1"),
    "ddm": (1.0, 0.0, "1"),
    "MHz": (1e6, 0.0, "Hz"),
    "s": (1.0, 0.0, "s"),
    "min": (60.0, 0.0, "s"),
    "h": (3600.0, 0.0, "s"),
    "psi": (6894.757293168, 0.0, "Pa"),
    "qt": (0.946352946e-3, 0.0, "m3"),          # US quart
    "count": (1.0, 0.0, "1"),
    "%mac": (0.01, 0.0, "1"),
    "": (1.0, 0.0, "1"),
}


def unit(name: str) -> tuple[float, float, str]:
    try:
        return UNITS[name]
    except KeyError:
        raise ValueError(f"unknown unit {name!r}; known: {', '.join(sorted(UNITS))}") from None


def to_si(value: float, name: str) -> float:
    scale, offset, _ = unit(name)
    return value * scale + offset


def from_si(value: float, name: str) -> float:
    scale, offset, _ = unit(name)
    return (value - offset) / scale
