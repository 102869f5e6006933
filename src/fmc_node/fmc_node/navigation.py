"""FMC navigation: the IRS-mixed position, radio updated through a Kalman filter that
estimates the IRS position error, and the actual navigation performance (ANP).

The thesis (2.5.2.6) names the three radio methods of the 747-400 FMC: DME/DME, VOR/DME and
VOR/VOR. Here they are tried in that order of preference at every navigation update: the
filter and the radio updating run at about 5 Hz (``NAV_UPDATE_PERIOD_S``: every third 60 ms
FMC step), as a real FMC navigates; between updates the position is the IRS mix corrected by
the last error estimate, so that steering still sees a new position every step.

IRS mixing
----------
The FMC reads the three IRSs one by one (``inertial`` port, wiring order: the own side
first). The mixed position is the component-wise MEDIAN of the valid IRS positions when
three are valid, their mean when two are, the one when one is (the own side first by the
wiring order). When the set of valid IRSs changes, the filter's error estimate is shifted
by the jump of the mixed position so that the FMC position stays continuous.

The filter (a small Kalman filter on the IRS error)
---------------------------------------------------
State ``x = [dN, dE, dVn, dVe]``: the north/east error of the mixed IRS position (m, IRS
minus truth) and its rate (m/s). The FMC position is the IRS position minus ``dN, dE``.
Process model per axis: the rate is a first-order Gauss-Markov process (time constant
``TAU_V_S`` = 1 h, steady-state sigma ``SIGMA_V`` = 0.42 m/s, so that the unaided
position uncertainty grows at about 2 nm/h at 95 %, the IRS specification), the position
integrates it, plus a small white position noise (``Q_POS``: the BNR quantisation of the
IRS position words and the mixing). Without radio aids the filter only propagates: the
position follows the IRS (corrected by the error estimate held from the last update, whose
rate decays with ``TAU_V_S``) and ANP grows.

Measurements (scalar, sequential updates; the innovation is gated at 5 sigma):

* DME slant range: predicted from the estimated position, the baro-corrected altitude and
  the station's position and elevation as exact 3-D ECEF vectors; sigma = 0.05 nm +
  0.0625 % of the range plus 0.03 nm (the DME/N accuracy at 1 sigma and a station bias),
  times ``R_INFLATION`` (successive words of one station are correlated).
* VOR radial (bearing of the aircraft from the station, true, in the station's level
  frame): sigma 1.0 deg.

The Jacobians are taken numerically (100 m steps north and east), so the geometry is exact
at any range and latitude. A measurement is used once: a station's reading is taken only
when its value has changed since the last one used, or after its transmit interval (the DME
transmits every 100 ms, the VOR every 80 ms, the FMC updates every 180 ms; a bearing flown
along a radial does not change). When a geometrically usable pair is rejected for 30 s running, the
filter reopens its position uncertainty (``SIGMA_REINIT``): the IRS position is wrong by more
than the filter believed.

Station identification
----------------------
The 035 (DME) and 034 (VOR) words carry the paired VHF frequency only. A station is the
database DME (or VOR) nearest to the estimated position with that frequency, among the
stations within ``CANDIDATE_RANGE_M`` (refreshed every 30 s or 20 nm). ILS DMEs (facility
``DME-ILS``) are not used (their ranges are biased to the threshold).

Selection: DME/DME uses the best pair of distinct stations whose bearings from the aircraft
include 30-150 deg (the one nearest 90 deg, kept while it stays usable; re-chosen every 10
s); stations under 3 nm ground range or seen more than 40 deg above the horizon are not
used. VOR/DME uses a VOR and the DME of the same station; VOR/VOR two VORs 30-150 deg apart.

ANP (95 % radial)
-----------------
From the filter's 2x2 position covariance with eigenvalues l1 >= l2:
``ANP = sqrt(l1) * (1.96 + 0.49 * sqrt(l2 / l1))``, which is the exact 95 % radius of a
circular error (2.45 sigma) and of a one-dimensional one (1.96 sigma), and within 3 % of
it in between. RNP of the phase: 0.3 nm approach, 1.0 nm terminal (on the ground, in the
take-off, and within 30 nm of the departure or arrival below 15,000 ft), 2.0 nm en route.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from avionics_bus.formats import frequency_from_fields
from avionics_bus.units import DEG, FT, NM

WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3

TAU_V_S = 3600.0
SIGMA_V = 0.42
Q_POS = 4.0                     # m^2/s white position noise
SIGMA_POS0 = 0.3 * NM           # initial position uncertainty (the IRS alignment position)
SIGMA_V0 = SIGMA_V
SIGMA_REINIT = 2.0 * NM
R_INFLATION = 2.0
VOR_SIGMA = 1.0 * DEG
GATE_SIGMA = 5.0
CANDIDATE_RANGE_M = 300.0 * NM
STATION_REFRESH_S = 30.0
STATION_REFRESH_M = 20.0 * NM
PAIR_RESELECT_S = 10.0
MIN_GROUND_RANGE_M = 3.0 * NM
MAX_ELEVATION = 40.0 * DEG
MIN_ANGLE = 30.0 * DEG
MAX_ANGLE = 150.0 * DEG
REJECT_REINIT_S = 30.0
SAME_STATION_M = 1000.0
DME_CHANNELS = 4
REUSE_AFTER_S = {"DME": 0.1, "VOR": 0.16}   # an unchanged value counts again after its interval
NAV_UPDATE_PERIOD_S = 0.2        # filter and radio updating at about 5 Hz (every third 60 ms step)

NAV_IRS, NAV_DME_DME, NAV_VOR_DME, NAV_VOR_VOR = 0, 1, 2, 3
NAV_SOURCE_NAMES = {NAV_IRS: "IRS", NAV_DME_DME: "DME/DME", NAV_VOR_DME: "VOR/DME", NAV_VOR_VOR: "VOR/VOR"}

RNP_ENROUTE_M = 2.0 * NM
RNP_TERMINAL_M = 1.0 * NM
RNP_APPROACH_M = 0.3 * NM


# ============================================================================ geometry
def radii(lat: float) -> tuple[float, float]:
    """(meridian, prime vertical) radii of curvature, m."""
    s = math.sin(lat)
    w = 1.0 - WGS84_E2 * s * s
    n = WGS84_A / math.sqrt(w)
    return n * (1.0 - WGS84_E2) / w, n


def ecef(lat: float, lon: float, h: float) -> tuple[float, float, float]:
    sl, cl = math.sin(lat), math.cos(lat)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * sl * sl)
    return ((n + h) * cl * math.cos(lon), (n + h) * cl * math.sin(lon), (n * (1.0 - WGS84_E2) + h) * sl)


def ned_axes(lat: float, lon: float):
    sl, cl = math.sin(lat), math.cos(lat)
    so, co = math.sin(lon), math.cos(lon)
    return (-sl * co, -sl * so, cl), (-so, co, 0.0), (-cl * co, -cl * so, -sl)


def anp_from_covariance(pnn: float, pee: float, pne: float) -> float:
    """95 % radial error of a 2-D normal error (see the module docstring)."""
    tr = pnn + pee
    d = math.sqrt(max(0.0, 0.25 * (pnn - pee) ** 2 + pne * pne))
    l1 = max(0.5 * tr + d, 1e-12)
    l2 = max(0.5 * tr - d, 0.0)
    return math.sqrt(l1) * (1.96 + 0.49 * math.sqrt(l2 / l1))


@dataclass
class Station:
    ident: str
    kind: str            # "DME" or "VOR"
    lat: float           # rad
    lon: float
    elevation_m: float
    frequency_hz: float
    ecef: tuple = field(default=(0.0, 0.0, 0.0))
    axes: tuple = field(default=())

    @classmethod
    def of(cls, rec, kind: str) -> "Station":
        lat, lon = math.radians(rec.lat_deg), math.radians(rec.lon_deg)
        elev = float(rec.elevation_m or 0.0)
        return cls(rec.ident, kind, lat, lon, elev, float(rec.frequency_hz), ecef(lat, lon, elev), ned_axes(lat, lon))

    def slant_range(self, p: tuple[float, float, float]) -> float:
        return math.dist(p, self.ecef)

    def radial(self, p: tuple[float, float, float]) -> float:
        dx, dy, dz = p[0] - self.ecef[0], p[1] - self.ecef[1], p[2] - self.ecef[2]
        (n0, n1, n2), (e0, e1, e2), _ = self.axes
        return math.atan2(e0 * dx + e1 * dy + e2 * dz, n0 * dx + n1 * dy + n2 * dz)


class StationCache:
    """Frequency -> stations near the estimated position, from the navigation database."""

    def __init__(self, db):
        self.db = db
        self.by_freq: dict[tuple[str, int], list[Station]] = {}
        self._at: tuple[float, float] | None = None
        self._t = -math.inf
        self.corrupt = False

    def refresh(self, lat: float, lon: float, t: float) -> None:
        if self._at is not None and t - self._t < STATION_REFRESH_S:
            m, n = radii(lat)
            if math.hypot((lat - self._at[0]) * m, (lon - self._at[1]) * n * math.cos(lat)) < STATION_REFRESH_M:
                return
        self._at, self._t = (lat, lon), t
        self.by_freq = {}
        if self.corrupt or self.db is None:
            return
        hits = self.db.nearest(math.degrees(lat), math.degrees(lon), kinds=("DME", "VOR"),
                               max_range_m=CANDIDATE_RANGE_M, limit=80)
        for h in hits:
            r = h.record
            f = getattr(r, "frequency_hz", None)
            if not f or not 108e6 <= f <= 118e6:
                continue
            kind = str(getattr(r.kind, "value", r.kind))
            if kind == "DME" and (r.facility or "") == "DME-ILS":
                continue
            self.by_freq.setdefault((kind, round(f / 1e4)), []).append(Station.of(r, kind))

    def identify(self, kind: str, frequency_hz: float, lat: float, lon: float) -> Station | None:
        cands = self.by_freq.get((kind, round(frequency_hz / 1e4)))
        if not cands:
            return None
        if len(cands) == 1:
            return cands[0]
        cl = math.cos(lat)
        return min(cands, key=lambda s: (s.lat - lat) ** 2 + ((s.lon - lon) * cl) ** 2)


# ============================================================================ the filter
class ErrorFilter:
    """The 4-state Kalman filter on the IRS position error (module docstring)."""

    def __init__(self):
        self.x = np.zeros(4)
        self.P = np.diag([SIGMA_POS0 ** 2, SIGMA_POS0 ** 2, SIGMA_V0 ** 2, SIGMA_V0 ** 2])
        self._dt = None

    def predict(self, dt: float) -> None:
        if dt <= 0:
            return
        if self._dt != dt:
            a = math.exp(-dt / TAU_V_S)
            b = TAU_V_S * (1.0 - a)
            F = np.eye(4)
            F[0, 2] = F[1, 3] = b
            F[2, 2] = F[3, 3] = a
            qv = SIGMA_V ** 2 * (1.0 - a * a)
            Q = np.diag([Q_POS * dt, Q_POS * dt, qv, qv])
            self._F, self._Q, self._dt = F, Q, dt
        self.x = self._F @ self.x
        self.P = self._F @ self.P @ self._F.T + self._Q

    def innovation_sigma(self, h: np.ndarray, r: float) -> float:
        return math.sqrt(float(h @ self.P @ h) + r)

    def update(self, h: np.ndarray, innovation: float, r: float) -> None:
        Ph = self.P @ h
        s = float(h @ Ph) + r
        k = Ph / s
        self.x = self.x + k * innovation
        self.P = self.P - np.outer(k, Ph)
        self.P = 0.5 * (self.P + self.P.T)

    def shift(self, dn: float, de: float) -> None:
        self.x[0] += dn
        self.x[1] += de

    def reopen(self, sigma: float) -> None:
        self.P[0, 0] = max(self.P[0, 0], sigma ** 2)
        self.P[1, 1] = max(self.P[1, 1], sigma ** 2)
        self.P[0, 1] = self.P[1, 0] = 0.0

    @property
    def anp_m(self) -> float:
        return anp_from_covariance(self.P[0, 0], self.P[1, 1], self.P[0, 1])


# ============================================================================ reading the ports
def source_views(view) -> list:
    """One view per source of a ``select: best`` port (each IRS, DME, VOR on its own)."""
    sources = getattr(view, "sources", None)
    return [view.for_source(s) for s in sources] if sources else [view]


@dataclass
class IrsFix:
    source: str
    lat: float
    lon: float


@dataclass
class NavSolution:
    valid: bool = False
    lat: float = 0.0                  # rad
    lon: float = 0.0
    source: int = NAV_IRS
    anp_m: float = 0.0
    irs: list = field(default_factory=list)          # IrsFix of each valid IRS
    stations: tuple = ()                             # idents used this step (or last update)
    ground_speed: float | None = None
    track: float | None = None
    heading: float | None = None
    wind_speed: float | None = None
    wind_from: float | None = None
    v_north: float | None = None
    v_east: float | None = None
    vertical_speed: float | None = None


@dataclass
class _Reading:
    station: Station
    value: float
    kind: str          # "DME" or "VOR"
    key: tuple


class Navigator:
    """IRS mixing + radio updating (the module docstring)."""

    def __init__(self, db=None):
        self.filter = ErrorFilter()
        self.cache = StationCache(db)
        self.radio_enabled = True
        self._mix_sources: tuple | None = None
        self._mix_pos: tuple[float, float] | None = None
        self._last_used: dict[tuple, float] = {}
        self._pair: tuple[str, str] | None = None
        self._pair_t = -math.inf
        self._reject_since: float | None = None
        self.source = NAV_IRS
        self.stations: tuple = ()
        self._last_update_t = -math.inf
        self.updates = 0
        self.rejects = 0
        self.solution = NavSolution()
        self._since_update_s = math.inf      # time not yet propagated by the filter (inf: never updated)

    # -------------------------------------------------------------- IRS
    def _irs(self, inputs) -> tuple[list[IrsFix], object | None]:
        if "inertial" not in inputs:
            return [], None
        port = inputs["inertial"]
        fixes = []
        for v in source_views(port):
            lat = v.value("present_position_latitude")
            lon = v.value("present_position_longitude")
            if lat is not None and lon is not None:
                fixes.append(IrsFix(getattr(v, "_source", None) or "irs", lat, lon))
        return fixes, port

    @staticmethod
    def _mix(fixes: list[IrsFix]) -> tuple[float, float]:
        lon0 = fixes[0].lon
        lats = [f.lat for f in fixes]
        lons = [lon0 + (f.lon - lon0 + math.pi) % (2 * math.pi) - math.pi for f in fixes]
        if len(fixes) >= 3:
            lats.sort()
            lons.sort()
            k = len(lats) // 2
            return lats[k], lons[k]
        return sum(lats) / len(lats), sum(lons) / len(lons)

    # -------------------------------------------------------------- step
    def step(self, inputs, dt: float, t: float, altitude_m: float | None) -> NavSolution:
        fixes, port = self._irs(inputs)
        sol = NavSolution(irs=fixes)
        first = self._since_update_s == math.inf
        self._since_update_s = dt if first else self._since_update_s + dt
        update = first or self._since_update_s >= NAV_UPDATE_PERIOD_S - 0.5 * dt
        if update:
            self.filter.predict(self._since_update_s)
            self._since_update_s = 0.0
        if not fixes:
            self._mix_sources = None
            self.source = NAV_IRS
            sol.anp_m = self.filter.anp_m
            self.solution = sol
            return sol
        lat_i, lon_i = self._mix(fixes)
        sources = tuple(f.source for f in fixes)
        if self._mix_sources is not None and sources != self._mix_sources and self._mix_pos is not None:
            # the mix changed (an IRS came or went): keep the FMC position continuous
            m, n = radii(lat_i)
            dn = (lat_i - self._mix_pos[0]) * m
            de = ((lon_i - self._mix_pos[1] + math.pi) % (2 * math.pi) - math.pi) * n * math.cos(lat_i)
            self.filter.shift(dn, de)
        self._mix_sources, self._mix_pos = sources, (lat_i, lon_i)
        h = altitude_m if altitude_m is not None else 0.0
        if not self.radio_enabled:
            self.source = NAV_IRS
            self.stations = ()
        elif update:          # between updates: the last estimate and the last sources
            self._radio_update(inputs, t, lat_i, lon_i, h)
        lat, lon = self._corrected(lat_i, lon_i, h)
        sol.valid, sol.lat, sol.lon = True, lat, lon
        sol.source, sol.stations, sol.anp_m = self.source, self.stations, self.filter.anp_m
        if port is not None:
            sol.ground_speed = port.value("ground_speed")
            sol.track = port.value("track_angle_true")
            sol.heading = port.value("true_heading")
            sol.wind_speed = port.value("wind_speed")
            sol.wind_from = port.value("wind_direction_true")
            sol.v_north = port.value("north_south_velocity")
            sol.v_east = port.value("east_west_velocity")
            sol.vertical_speed = port.value("inertial_vertical_velocity")
        self.solution = sol
        return sol

    def _corrected(self, lat_i: float, lon_i: float, h: float) -> tuple[float, float]:
        m, n = radii(lat_i)
        lat = lat_i - self.filter.x[0] / (m + h)
        lon = lon_i - self.filter.x[1] / ((n + h) * math.cos(lat_i))
        return lat, (lon + math.pi) % (2 * math.pi) - math.pi

    # -------------------------------------------------------------- radio
    def _readings(self, inputs, lat: float, lon: float) -> list[_Reading]:
        out: list[_Reading] = []
        if "dme" in inputs:
            for v in source_views(inputs["dme"]):
                src = getattr(v, "_source", "dme")
                for ch in range(DME_CHANNELS):
                    r = v.reading("dme_distance", channel=ch)
                    if not r.ok:
                        continue
                    fr = v.reading("dme_frequency", channel=ch)
                    if not fr.ok or not isinstance(fr.value, dict):
                        continue
                    f = frequency_from_fields(fr.value)
                    if f is None:
                        continue
                    st = self.cache.identify("DME", f, lat, lon)
                    if st is not None:
                        out.append(_Reading(st, float(r.value), "DME", (src, ch)))
        if "vor" in inputs:
            for v in source_views(inputs["vor"]):
                src = getattr(v, "_source", "vor")
                r = v.reading("vor_omnibearing")
                if not r.ok:
                    continue
                fr = v.reading("vor_frequency")
                if not fr.ok or not isinstance(fr.value, dict):
                    continue
                f = frequency_from_fields(fr.value)
                if f is None:
                    continue
                st = self.cache.identify("VOR", f, lat, lon)
                if st is not None:
                    out.append(_Reading(st, float(r.value), "VOR", (src, "vor")))
        return out

    def _radio_update(self, inputs, t: float, lat_i: float, lon_i: float, h: float) -> None:
        lat, lon = self._corrected(lat_i, lon_i, h)
        self.cache.refresh(lat, lon, t)
        readings = self._readings(inputs, lat, lon)
        p = ecef(lat, lon, h)
        m, n = radii(lat)
        step = 100.0
        p_n = ecef(lat + step / (m + h), lon, h)
        p_e = ecef(lat, lon + step / ((n + h) * math.cos(lat)), h)
        (an, ae, ad) = ned_axes(lat, lon)
        # geometry of each usable reading
        dmes: dict[str, tuple[_Reading, float]] = {}   # station key -> (reading, bearing from the aircraft)
        vors: dict[str, tuple[_Reading, float]] = {}
        for rd in readings:
            st = rd.station
            dx, dy, dz = st.ecef[0] - p[0], st.ecef[1] - p[1], st.ecef[2] - p[2]
            north = an[0] * dx + an[1] * dy + an[2] * dz
            east = ae[0] * dx + ae[1] * dy + ae[2] * dz
            down = ad[0] * dx + ad[1] * dy + ad[2] * dz
            ground = math.hypot(north, east)
            if ground < MIN_GROUND_RANGE_M or math.atan2(-down, ground) > MAX_ELEVATION:
                continue
            brg = math.atan2(east, north)
            key = f"{st.kind}:{st.ident}:{round(st.lat * 1e4)}:{round(st.lon * 1e4)}"
            (dmes if rd.kind == "DME" else vors).setdefault(key, (rd, brg))

        def angle_ok(b1, b2):
            a = abs((b1 - b2 + math.pi) % (2 * math.pi) - math.pi)
            return MIN_ANGLE <= a <= MAX_ANGLE, abs(math.sin(a))

        used: list[tuple[_Reading, str]] = []
        source = NAV_IRS
        # ---- DME/DME: the best pair
        keys = list(dmes)
        pair = None
        if self._pair is not None and all(k in dmes for k in self._pair) and t - self._pair_t < PAIR_RESELECT_S:
            ok, _ = angle_ok(dmes[self._pair[0]][1], dmes[self._pair[1]][1])
            if ok and self._far_apart(dmes[self._pair[0]][0].station, dmes[self._pair[1]][0].station):
                pair = self._pair
        if pair is None:
            best = 0.0
            for i in range(len(keys)):
                for j in range(i + 1, len(keys)):
                    a, b = dmes[keys[i]], dmes[keys[j]]
                    if not self._far_apart(a[0].station, b[0].station):
                        continue
                    ok, q = angle_ok(a[1], b[1])
                    if ok and q > best:
                        best, pair = q, (keys[i], keys[j])
            self._pair, self._pair_t = pair, t
        if pair is not None:
            source = NAV_DME_DME
            used = [(dmes[pair[0]][0], "DME"), (dmes[pair[1]][0], "DME")]
        else:
            # ---- VOR/DME: a VOR with the DME of the same station
            for k, (vr, _) in vors.items():
                dm = next((d for d, _ in dmes.values() if not self._far_apart(d.station, vr.station)), None)
                if dm is not None:
                    source = NAV_VOR_DME
                    used = [(vr, "VOR"), (dm, "DME")]
                    break
            if source == NAV_IRS:
                # ---- VOR/VOR
                vkeys = list(vors)
                for i in range(len(vkeys)):
                    for j in range(i + 1, len(vkeys)):
                        a, b = vors[vkeys[i]], vors[vkeys[j]]
                        ok, _ = angle_ok(a[1], b[1])
                        if ok and self._far_apart(a[0].station, b[0].station):
                            source = NAV_VOR_VOR
                            used = [(a[0], "VOR"), (b[0], "VOR")]
                            break
                    if source != NAV_IRS:
                        break
        self.source = source
        self.stations = tuple(rd.station.ident for rd, _ in used)
        if not used:
            self._reject_since = None
            return
        accepted = rejected = 0
        for rd, kind in used:
            last = self._last_used.get(rd.key)
            if last is not None and last[0] == rd.value and t - last[1] < REUSE_AFTER_S[kind] - 1e-6:
                continue  # the same word again: used already
            self._last_used[rd.key] = (rd.value, t)
            st = rd.station
            if kind == "DME":
                r0 = st.slant_range(p)
                hn, he = (st.slant_range(p_n) - r0) / step, (st.slant_range(p_e) - r0) / step
                innovation = rd.value - r0
                sigma = (0.05 * NM + 0.000625 * r0) + 0.03 * NM
                var = (sigma * sigma) * R_INFLATION
            else:
                a0 = st.radial(p)
                hn = ((st.radial(p_n) - a0 + math.pi) % (2 * math.pi) - math.pi) / step
                he = ((st.radial(p_e) - a0 + math.pi) % (2 * math.pi) - math.pi) / step
                innovation = (rd.value - a0 + math.pi) % (2 * math.pi) - math.pi
                var = VOR_SIGMA ** 2 * R_INFLATION
            hvec = np.array([-hn, -he, 0.0, 0.0])
            s = self.filter.innovation_sigma(hvec, var)
            if abs(innovation) > GATE_SIGMA * s:
                rejected += 1
                self.rejects += 1
                continue
            self.filter.update(hvec, innovation, var)
            accepted += 1
            self.updates += 1
            # re-linearise at the corrected position for the next measurement of this step
            lat, lon = self._corrected(lat_i, lon_i, h)
            p = ecef(lat, lon, h)
            p_n = ecef(lat + step / (m + h), lon, h)
            p_e = ecef(lat, lon + step / ((n + h) * math.cos(lat)), h)
        if accepted:
            self._reject_since = None
            self._last_update_t = t
        elif rejected:
            if self._reject_since is None:
                self._reject_since = t
            elif t - self._reject_since > REJECT_REINIT_S:
                self.filter.reopen(SIGMA_REINIT)
                self._reject_since = None

    @staticmethod
    def _far_apart(a: Station, b: Station) -> bool:
        m, n = radii(a.lat)
        return math.hypot((a.lat - b.lat) * m, (a.lon - b.lon) * n * math.cos(a.lat)) > SAME_STATION_M


def rnp_for(phase: int, dist_from_departure_m: float | None, dist_to_arrival_m: float | None,
            altitude_m: float | None) -> float:
    """RNP of the phase (module docstring); phases as in the status word."""
    if phase == 5:
        return RNP_APPROACH_M
    if phase in (0, 1, 6):
        return RNP_TERMINAL_M
    low = altitude_m is not None and altitude_m < 15000.0 * FT
    near = ((dist_from_departure_m is not None and dist_from_departure_m < 30.0 * NM)
            or (dist_to_arrival_m is not None and dist_to_arrival_m < 30.0 * NM))
    return RNP_TERMINAL_M if (low and near) else RNP_ENROUTE_M
