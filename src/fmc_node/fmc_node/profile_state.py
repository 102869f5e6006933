"""The profile integration's state: a route point's constraints (``_Wpt``), the integrated
state (``_St``), the record of samples and marks (``_Rec``), the climb-ceiling signal.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class _Wpt:
    ident: str
    kind: str
    lat: float
    lon: float
    s: float
    max_alt: float | None = None
    min_alt: float | None = None
    max_cas: float | None = None
    alt_text: str | None = None
    spd_text: str | None = None
    course_in: float | None = None
    course_out: float | None = None


# ============================================================================ integration state
class _St:
    """Forward: s from the origin, t elapsed, f fuel used. Backward: s to the threshold,
    t to go, f fuel to go, m the mass at this point (= landing mass + fuel to go)."""

    __slots__ = ("s", "t", "h", "v", "m", "f", "ff")

    def __init__(self, s, t, h, v, m, f):
        self.s, self.t, self.h, self.v, self.m, self.f = s, t, h, v, m, f
        self.ff = 0.0

    def copy(self):
        c = _St(self.s, self.t, self.h, self.v, self.m, self.f)
        c.ff = self.ff
        return c


class _Rec:
    """Samples of one integration run: parallel lists (cheap to build)."""

    __slots__ = ("s", "t", "h", "v", "m", "f", "gs", "ph", "marks")

    def __init__(self):
        self.s, self.t, self.h, self.v, self.m, self.f, self.gs, self.ph = [], [], [], [], [], [], [], []
        self.marks = []   # (name, index)

    def add(self, st, gs, ph):
        self.s.append(st.s)
        self.t.append(st.t)
        self.h.append(st.h)
        self.v.append(st.v)
        self.m.append(st.m)
        self.f.append(st.f)
        self.gs.append(gs)
        self.ph.append(ph)

    def mark(self, name):
        self.marks.append((name, len(self.s) - 1))


class _ClimbCeiling(Exception):
    def __init__(self, h, m=None):
        self.h, self.m = h, m
