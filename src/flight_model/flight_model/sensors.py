"""The plant's sensors: what each sensor box or line measures, with seeded errors.

Truth goes in; measurements come out as the outputs a transmitter sends (label name ->
SI value, None = no computed data) or as channel samples. Nothing here knows about
words: the plant runner encodes them. Each sensor owns a numpy Generator seeded from
the flight seed and its own name, so the same seed gives the same errors.

Geometry near a runway (ILS) uses a local tangent plane at the runway threshold
(error well under 0.1 % within 30 nm); station ranges and bearings (VOR/DME) are exact
3-D vectors on the WGS-84 ellipsoid (the tests check them against geographiclib).
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from avionics_bus.formats import dme_frequency_fields, vor_frequency_fields
from avionics_bus.units import FT, NM
from avionics_common import earth
from avionics_common.terrain import FlatTerrain, SyntheticTerrain  # noqa: F401  (the plant's terrain is the GPWS's)

RA_MAX_M = 2500 * FT


def sensor_rng(seed: int, name: str) -> np.random.Generator:
    """A generator of its own for each sensor, from the flight seed and the sensor name."""
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


# ---------------------------------------------------------------- terrain
class RadioAltimeter:
    """Height of the antenna above the terrain below; no computed data above 2500 ft."""

    def __init__(self, seed: int, name: str, noise_m: float = 0.15, scale_error: float = 0.005):
        rng = sensor_rng(seed, name)
        self.rng = rng
        self.noise = noise_m
        self.scale = 1.0 + float(rng.normal(0.0, scale_error / 2))
        self.failed = False

    def measure(self, height_above_terrain_m: float) -> dict:
        if self.failed:
            return {"radio_height": None}
        h = height_above_terrain_m * self.scale + float(self.rng.normal(0.0, self.noise))
        if h > RA_MAX_M:
            return {"radio_height": None}
        return {"radio_height": max(h, -20 * FT)}


# ---------------------------------------------------------------- ILS
@dataclass(frozen=True)
class IlsInstallation:
    """An ILS: localizer antenna beyond the stop end, glideslope antenna abeam the touchdown zone."""

    runway_heading_rad: float      # front course, true
    threshold_lat: float
    threshold_lon: float
    threshold_elevation_m: float
    localizer_lat: float
    localizer_lon: float
    glideslope_lat: float
    glideslope_lon: float
    glide_path_rad: float = math.radians(3.0)
    localizer_frequency_hz: float = 110.1e6


class IlsReceiver:
    """Localizer and glideslope deviations in DDM (ICAO Annex 10 sensitivities).

    Localizer: 0.155 DDM at the course half-width, the half-width being 105 m at the
    threshold; positive = fly right. Glideslope: 0.0875 DDM at 0.12 of the path angle;
    positive = fly down. Outside the coverage (localizer 25 nm within 10 deg of the
    course; glideslope 10 nm within 8 deg, 0.45 to 1.75 times the path angle) the
    receiver sends no computed data.
    """

    def __init__(self, seed: int, name: str, noise_ddm: float = 0.0015):
        self.rng = sensor_rng(seed, name)
        self.noise = noise_ddm
        self.ils: IlsInstallation | None = None
        self.failed = False

    def tune(self, ils: IlsInstallation | None) -> None:
        self.ils = ils

    def _local(self, lat: float, lon: float) -> tuple[float, float]:
        """(along the course towards the stop end, to the right of it) from the threshold, m."""
        i = self.ils
        m, n = earth.radii(i.threshold_lat)
        north = (lat - i.threshold_lat) * m
        east = (lon - i.threshold_lon) * n * math.cos(i.threshold_lat)
        c, s = math.cos(i.runway_heading_rad), math.sin(i.runway_heading_rad)
        return north * c + east * s, -north * s + east * c

    def measure(self, lat: float, lon: float, h_m: float) -> dict:
        out = {"localizer_deviation": None, "glideslope_deviation": None, "runway_heading": None}
        if self.ils is None or self.failed:
            return out
        i = self.ils
        out["runway_heading"] = i.runway_heading_rad
        along, right = self._local(lat, lon)
        loc_along, _ = self._local(i.localizer_lat, i.localizer_lon)
        gs_along, gs_right = self._local(i.glideslope_lat, i.glideslope_lon)
        to_loc = loc_along - along  # distance to the localizer antenna along the course
        if to_loc > 0:
            angle = math.atan2(-right, to_loc)  # positive when left of course
            half_width = math.atan2(105.0, loc_along)
            if to_loc < 25 * NM and abs(angle) < math.radians(10):
                ddm = 0.155 * angle / half_width + float(self.rng.normal(0.0, self.noise))
                out["localizer_deviation"] = max(-0.4, min(0.4, ddm))
        to_gs = gs_along - along
        if to_gs > 0:
            d = math.hypot(to_gs, right - gs_right)
            elevation = math.atan2(h_m - i.threshold_elevation_m, d)
            theta = i.glide_path_rad
            if d < 10 * NM and abs(math.atan2(right - gs_right, to_gs)) < math.radians(8) \
                    and 0.45 * theta < elevation < 1.75 * theta:
                ddm = 0.0875 * (elevation - theta) / (0.12 * theta) + float(self.rng.normal(0.0, self.noise))
                out["glideslope_deviation"] = max(-0.8, min(0.8, ddm))
        return out


# ---------------------------------------------------------------- VOR / DME
@dataclass(frozen=True)
class RadioStation:
    ident: str
    kind: str              # 'vor', 'dme' or 'vordme'
    lat: float             # radians
    lon: float
    elevation_m: float
    frequency_hz: float    # the VHF frequency (paired VHF frequency for a DME)
    range_m: float

    @cached_property
    def ecef(self) -> tuple[float, float, float]:
        return earth.ecef_from_geodetic(self.lat, self.lon, self.elevation_m)

    @cached_property
    def ned_axes(self):
        """Rows: the station's north, east and down unit vectors in ECEF."""
        sl, cl = math.sin(self.lat), math.cos(self.lat)
        so, co = math.sin(self.lon), math.cos(self.lon)
        return (-sl * co, -sl * so, cl), (-so, co, 0.0), (-cl * co, -cl * so, -sl)


def line_of_sight_m(h_aircraft_m: float, h_station_m: float) -> float:
    """Radio horizon with the 4/3 Earth radius: 4.12 km * (sqrt(h1) + sqrt(h2)), h in m."""
    return 4120.0 * (math.sqrt(max(h_aircraft_m, 0.0)) + math.sqrt(max(h_station_m, 0.0)))


def station_geometry(st: RadioStation, lat: float, lon: float, h_m: float) -> tuple[bool, float, float, float]:
    """(in range, slant range m, ground range m, azimuth from the station to the aircraft rad).

    Exact 3-D geometry on the WGS-84 ellipsoid through ECEF vectors: the slant range is
    what a DME measures, the azimuth in the station's local level frame is the VOR radial.
    """
    ax, ay, az = earth.ecef_from_geodetic(lat, lon, h_m)
    sx, sy, sz = st.ecef
    dx, dy, dz = ax - sx, ay - sy, az - sz
    (n0, n1, n2), (e0, e1, e2), (d0, d1, d2) = st.ned_axes
    north = n0 * dx + n1 * dy + n2 * dz
    east = e0 * dx + e1 * dy + e2 * dz
    ground = math.hypot(north, east)
    slant = math.sqrt(dx * dx + dy * dy + dz * dz)
    reach = min(st.range_m or 200 * NM, line_of_sight_m(h_m, st.elevation_m + 10.0))
    return ground <= reach, slant, ground, math.atan2(east, north)


class DmeInterrogator:
    """A scanning DME: slant range to up to four stations, one per channel (the SDI).

    Accuracy: 0.1 nm plus 0.125 % of the range (95 %), about DME/N specification.
    """

    CHANNELS = 4

    def __init__(self, seed: int, name: str):
        self.rng = sensor_rng(seed, name)
        self.stations: list[RadioStation | None] = [None] * self.CHANNELS
        self.bias = [float(self.rng.normal(0.0, 0.03 * NM)) for _ in range(self.CHANNELS)]
        self.failed = False

    def tune(self, stations: list[RadioStation]) -> None:
        """Keep channels that still hold a wanted station; give the others the new ones."""
        wanted = [s for s in stations if s.kind in ("dme", "vordme")][: self.CHANNELS]
        keep = [s if s in wanted else None for s in self.stations]
        free = [s for s in wanted if s not in keep]
        self.stations = [k if k is not None else (free.pop(0) if free else None) for k in keep]

    def measure(self, lat: float, lon: float, h_m: float) -> dict[int, dict]:
        """channel -> outputs (dme_distance, dme_frequency fields); channels without a station are absent."""
        out = {}
        for ch, st in enumerate(self.stations):
            if st is None:
                continue
            ok, slant, _, _ = station_geometry(st, lat, lon, h_m)
            fields = dme_frequency_fields(st.frequency_hz)
            if not ok or self.failed:
                out[ch] = {"dme_distance": None, "dme_frequency": fields}
                continue
            sigma = (0.1 * NM + 0.00125 * slant) / 2
            out[ch] = {"dme_distance": slant + self.bias[ch] + float(self.rng.normal(0.0, sigma)),
                       "dme_frequency": fields}
        return out


class VorReceiver:
    """The radial (bearing from the station, true) of the tuned VOR; 1 deg (1 sigma) error."""

    def __init__(self, seed: int, name: str, bias_sigma_deg: float = 0.7, noise_deg: float = 0.3):
        self.rng = sensor_rng(seed, name)
        self.bias = math.radians(float(self.rng.normal(0.0, bias_sigma_deg)))
        self.noise = math.radians(noise_deg)
        self.station: RadioStation | None = None
        self.failed = False

    def tune(self, station: RadioStation | None) -> None:
        self.station = station

    def measure(self, lat: float, lon: float, h_m: float) -> dict:
        st = self.station
        if st is None:
            return {"vor_omnibearing": None, "vor_frequency": None}
        fields = vor_frequency_fields(st.frequency_hz)
        ok, _, _, azimuth = station_geometry(st, lat, lon, h_m)
        if not ok or self.failed:
            return {"vor_omnibearing": None, "vor_frequency": fields}
        return {"vor_omnibearing": azimuth + self.bias + float(self.rng.normal(0.0, self.noise)),
                "vor_frequency": fields}


# ---------------------------------------------------------------- pneumatic lines, probes
class PitotStaticLine:
    """Total and static pressure at an air data computer's transducers, and TAT.

    Errors per line: a static-source position error (a fraction of the impact pressure),
    transducer biases, white noise; the TAT probe's recovery factor and bias.
    """

    def __init__(self, seed: int, name: str):
        rng = sensor_rng(seed, name)
        self.rng = rng
        self.static_bias_pa = float(rng.normal(0.0, 5.0))
        self.total_bias_pa = float(rng.normal(0.0, 5.0))
        self.position_error = float(rng.normal(0.0, 0.003))  # of qc
        self.noise_pa = 2.0
        self.tat_bias_k = float(rng.normal(0.0, 0.2))
        self.recovery = 0.98

    def sample(self, static_pressure_pa: float, total_pressure_pa: float, static_temperature_k: float,
               mach: float) -> tuple[float, float, float]:
        qc = total_pressure_pa - static_pressure_pa
        ps = static_pressure_pa + self.position_error * qc + self.static_bias_pa + float(self.rng.normal(0, self.noise_pa))
        pt = total_pressure_pa + self.total_bias_pa + float(self.rng.normal(0, self.noise_pa))
        tat = static_temperature_k * (1.0 + 0.2 * self.recovery * mach * mach) + self.tat_bias_k \
            + float(self.rng.normal(0, 0.05))
        return max(pt, 1.0), max(ps, 1.0), tat
