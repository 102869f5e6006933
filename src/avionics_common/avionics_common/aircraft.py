"""Aircraft performance database and model: drag polar, lift limits, thrust, fuel flow.

Pure Python, scalar floats, SI throughout (N, kg, kg/s, m/s, Pa, K). The data live in
``ros2_ws/aircraft/<type>.yaml`` (schema: ``ros2_ws/aircraft/README.md``); a new type is a
new data file, no code. Physics, after chapter 3 of the seed thesis:

* drag polar (eq. 3.38/3.41): CD = CD0(config) + K(config) CL^2 + compressibility, where
  K = 1/(pi AR e); wave drag by the Korn equation with sweep and Lock's fourth-power law;
* thrust and SFC in corrected form (eq. 3.43-3.46): T/delta_t = f(M, theta_t) per rating,
  with delta_t, theta_t the total-pressure and total-temperature ratios (eq. 3.44-3.45), and
  corrected fuel flow Wf/(delta_t sqrt(theta_t)) = g(T/delta_t, M), so that the corrected
  SFC C/sqrt(theta_t) is a function of corrected thrust and Mach;
* the weight equation (eq. 3.26-3.28) is the caller's: dm/dt = -count * fuel_flow(...).

The atmosphere is the caller's too: every function takes the ambient state as plain SI
floats, so this module does not depend on any atmosphere model.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path

import yaml

from avionics_bus.units import DEG, FT, G0, KT

from . import atmosphere as atm

__all__ = [
    "AircraftDataError", "AircraftPerformance", "Configuration", "CLEAN", "FlapDetent",
    "EngineData", "FuelTank", "Limits", "Masses", "known_aircraft",
    "load_aircraft", "aircraft_dir", "Procedures", "Handling", "EngineModel",
]

P0, T0, RHO0 = atm.P0, atm.T0, atm.RHO0   # ISA sea level (ICAO Doc 7488)

LOCK_MCR_OFFSET = (0.1 / 80.0) ** (1.0 / 3.0)  # Mdd - Mcr for dCD/dM = 0.1 at Mdd
SCHEMA_VERSION = 1
REQUIRED_RATINGS = ("takeoff", "max_climb", "max_cruise")


class AircraftDataError(ValueError):
    """A malformed or inconsistent aircraft data file, or an unknown aircraft type."""


@dataclass(frozen=True, slots=True)
class Configuration:
    """Aerodynamic configuration: flap detent (name or index, 0 = clean), gear, speedbrake 0..1."""

    flaps: str | int = 0
    gear_down: bool = False
    speedbrake: float = 0.0

    def __post_init__(self):
        if isinstance(self.flaps, bool) or not isinstance(self.flaps, (str, int)):
            raise TypeError(f"Configuration.flaps must be a detent name or index, got {self.flaps!r}")
        if not isinstance(self.gear_down, bool):
            raise TypeError(f"Configuration.gear_down must be bool, got {self.gear_down!r}")
        if not 0.0 <= self.speedbrake <= 1.0:
            raise ValueError(f"Configuration.speedbrake must be within 0..1, got {self.speedbrake!r}")


CLEAN = Configuration()


@dataclass(frozen=True)
class FlapDetent:
    name: str
    index: int
    aliases: tuple[str, ...]
    flap_deg: float
    slat_deg: float
    delta_cd0: float
    oswald_efficiency: float
    induced_drag_factor: float  # K = 1/(pi AR e)
    cl_max: float               # 1-g, low Mach
    vfe_cas: float | None       # m/s; None for clean (VMO applies)


@dataclass(frozen=True)
class Masses:
    oew: float
    mzfw: float
    mlw: float
    mtow: float
    mrw: float | None
    max_fuel: float  # sum of the tank capacities


@dataclass(frozen=True)
class Limits:
    vmo_cas: float
    mmo: float
    max_operating_altitude: float  # pressure altitude, m
    vlo_extend_cas: float
    vlo_retract_cas: float
    vle_cas: float
    mle: float
    max_bank: float                # rad
    autopilot_max_bank: float      # rad
    load_factor_clean: tuple[float, float]
    load_factor_flaps: tuple[float, float]
    vfe_cas: dict                  # detent name -> m/s


@dataclass(frozen=True)
class FuelTank:
    name: str
    capacity_l: float
    capacity_kg: float
    arm: float | None  # m aft of the leading edge of the MAC


@dataclass(frozen=True)
class EngineData:
    model: str
    count: int
    bypass_ratio: float
    rated_thrust: float            # N, sea-level static take-off
    mach_lapse: float
    theta_exponent: float          # solved from the max-cruise reference
    hot_day_lapse: float
    ratings: dict                  # name -> (thrust factor, flat-rated ISA deviation K)
    idle_thrust_fraction: float
    idle_mach_lapse: float
    fuel_flow_coefficients: tuple[float, float, float]  # f0 kg/s, f1 kg/(N s), f2 kg/(N^2 s)
    fuel_flow_mach_factor: float   # kM


def _key(key: str, scale: float = 1.0, low: float | None = None, high: float | None = None, kind: str = "number"):
    """Field metadata: the YAML key (unit in the name), the factor to SI, the bounds."""
    return {"key": key, "scale": scale, "low": low, "high": high, "kind": kind}


@dataclass(frozen=True)
class Procedures:
    """The type's standard procedures and speeds (FCOM/FCTM): the FMC's performance
    database, the FCCs and the crew model all fly by them (``procedures:`` in the file)."""

    takeoff_flap: str = field(metadata=_key("takeoff_flap", kind="text"))
    landing_flap: str = field(metadata=_key("landing_flap", kind="text"))
    approach_flaps: tuple = field(metadata=_key("approach_flaps", kind="texts"))
    climb_cas: float = field(metadata=_key("climb_cas_kt", KT, 150, 400))
    cruise_mach: float = field(metadata=_key("cruise_mach", 1.0, 0.5, 0.95))
    descent_cas: float = field(metadata=_key("descent_cas_kt", KT, 150, 400))
    rotation_pitch: float = field(metadata=_key("rotation_pitch_deg", DEG, 3, 15))
    climb_pitch_max: float = field(metadata=_key("climb_pitch_max_deg", DEG, 5, 25))
    vr_factor: float = field(default=1.10, metadata=_key("vr_factor", 1.0, 1.0, 1.5))
    v2_factor: float = field(default=1.18, metadata=_key("v2_factor", 1.0, 1.13, 1.5))
    vref_factor: float = field(default=1.23, metadata=_key("vref_factor", 1.0, 1.23, 1.5))
    min_manoeuvre_factor: float = field(default=1.30, metadata=_key("min_manoeuvre_factor", 1.0, 1.2, 1.6))
    source: str = ""


@dataclass(frozen=True)
class Handling:
    """How the airframe responds: lift curve, ground attitude limit, actuators, friction
    (``handling:`` in the file). The plant's dynamics take these as the aircraft's truth."""

    cl_alpha_per_rad: float = field(metadata=_key("cl_alpha_per_rad", 1.0, 3.0, 8.0))
    cl0_by_detent: dict = field(metadata=_key("cl0_by_detent", kind="mapping"))
    tail_strike_pitch_rad: float = field(metadata=_key("tail_strike_pitch_deg", DEG, 5, 20))
    pitch_min_rad: float = field(default=-15.0 * DEG, metadata=_key("pitch_min_deg", DEG, -30, 0))
    pitch_max_rad: float = field(default=25.0 * DEG, metadata=_key("pitch_max_deg", DEG, 10, 40))
    pitch_omega_n_rad_s: float = field(default=2.5, metadata=_key("pitch_omega_n_rad_s", 1.0, 0.5, 10))
    pitch_zeta: float = field(default=0.8, metadata=_key("pitch_zeta", 1.0, 0.3, 2.0))
    pitch_rate_max_rad_s: float = field(default=3.0 * DEG, metadata=_key("pitch_rate_max_deg_s", DEG, 0.5, 20))
    roll_tau_s: float = field(default=1.0, metadata=_key("roll_tau_s", 1.0, 0.1, 5))
    roll_rate_max_rad_s: float = field(default=6.0 * DEG, metadata=_key("roll_rate_max_deg_s", DEG, 1, 30))
    max_bank_rad: float = field(default=35.0 * DEG, metadata=_key("max_bank_deg", DEG, 10, 90))
    stall_knee: float = field(default=0.9, metadata=_key("stall_knee", 1.0, 0.5, 1.0))
    cl_min: float = field(default=-0.8, metadata=_key("cl_min", 1.0, -2.0, 0.0))
    speedbrake_delta_cl_full: float = field(default=-0.5, metadata=_key("speedbrake_delta_cl_full", 1.0, -1.0, 0.0))
    flap_transit_s_per_detent: float = field(default=5.0, metadata=_key("flap_transit_s_per_detent", 1.0, 0.5, 30))
    gear_transit_s: float = field(default=10.0, metadata=_key("gear_transit_s", 1.0, 1, 30))
    speedbrake_rate_per_s: float = field(default=1.0, metadata=_key("speedbrake_rate_per_s", 1.0, 0.1, 10))
    rolling_friction: float = field(default=0.015, metadata=_key("rolling_friction", 1.0, 0.0, 0.1))
    braking_friction: float = field(default=0.35, metadata=_key("braking_friction", 1.0, 0.05, 1.0))
    steering_rate_max_rad_s: float = field(default=3.0 * DEG, metadata=_key("steering_rate_max_deg_s", DEG, 0.5, 20))
    wing_height_m: float = field(default=5.0, metadata=_key("wing_height_m", 1.0, 1.0, 15.0))
    source: str = ""


@dataclass(frozen=True)
class EngineModel:
    """The engines' dynamic behaviour and indications: spool times, idle and take-off
    anchors of N1/N2/EGT/oil, reversers, start (``engine_model:`` in the file)."""

    n1_idle_pct: float = field(metadata=_key("n1_idle_pct", 1.0, 10, 40))
    n1_takeoff_pct: float = field(metadata=_key("n1_takeoff_pct", 1.0, 80, 120))
    n2_idle_pct: float = field(metadata=_key("n2_idle_pct", 1.0, 40, 80))
    n2_takeoff_pct: float = field(metadata=_key("n2_takeoff_pct", 1.0, 80, 120))
    egt_idle_c: float = field(metadata=_key("egt_idle_c", 1.0, 200, 700))
    egt_takeoff_c: float = field(metadata=_key("egt_takeoff_c", 1.0, 500, 1100))
    egt_start_peak_c: float = field(metadata=_key("egt_start_peak_c", 1.0, 300, 900))
    oil_pressure_idle_psi: float = field(metadata=_key("oil_pressure_idle_psi", 1.0, 5, 100))
    oil_pressure_takeoff_psi: float = field(metadata=_key("oil_pressure_takeoff_psi", 1.0, 10, 150))
    reverser_fitted: tuple = field(metadata=_key("reverser_fitted", kind="bools"))
    start_time_s: float = field(metadata=_key("start_time_s", 1.0, 10, 180))
    tau_up_s: float = field(default=2.3, metadata=_key("spool_up_tau_s", 1.0, 0.5, 10))
    tau_down_s: float = field(default=2.0, metadata=_key("spool_down_tau_s", 1.0, 0.5, 10))
    reverse_thrust_fraction: float = field(default=0.30, metadata=_key("reverse_thrust_fraction", 1.0, 0.0, 0.6))
    reverser_transit_s: float = field(default=2.0, metadata=_key("reverser_transit_s", 1.0, 0.5, 10))
    reverse_max_spool: float = field(default=0.85, metadata=_key("reverse_max_spool", 1.0, 0.3, 1.0))
    windmill_n1_pct_per_mach: float = field(default=30.0, metadata=_key("windmill_n1_pct_per_mach", 1.0, 0, 60))
    windmill_n2_pct_per_mach: float = field(default=22.0, metadata=_key("windmill_n2_pct_per_mach", 1.0, 0, 60))
    source: str = ""


# ----------------------------------------------------------------------------- ISA helpers

def _isa_temperature(pressure_pa: float) -> float:
    """ISA temperature at the pressure altitude of ``pressure_pa``."""
    return atm.isa_temperature_at_pressure_unchecked(pressure_pa)


def _isa_pressure(pressure_altitude_m: float) -> float:
    return float(atm.isa_pressure(pressure_altitude_m))


# ----------------------------------------------------------------------------- validation

class _Section:
    """One YAML mapping with its dotted key path; every key read is checked, unknown keys rejected."""

    def __init__(self, file: str, where: str, data):
        self.file = file
        self.where = where
        if not isinstance(data, dict):
            raise AircraftDataError(f"{file}: {where or 'top level'}: must be a mapping, got {_show(data)}")
        self.data = data
        self.used = {"source"}

    def key(self, key) -> str:
        return f"{self.where}.{key}" if self.where else str(key)

    def error(self, key, message: str) -> AircraftDataError:
        if key in self.data:
            return AircraftDataError(f"{self.file}: {self.key(key)} = {_show(self.data[key])}: {message}")
        return AircraftDataError(f"{self.file}: {self.key(key)}: {message}")

    def _raw(self, key, required: bool):
        self.used.add(key)
        if key not in self.data or self.data[key] is None:
            if required:
                raise self.error(key, "missing")
            return None
        return self.data[key]

    def number(self, key, *, low=None, high=None, low_open=False, required=True) -> float | None:
        value = self._raw(key, required)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.error(key, "must be a number")
        if low is not None and (value < low or (low_open and value == low)):
            raise self.error(key, f"must be {'>' if low_open else '>='} {low}")
        if high is not None and value > high:
            raise self.error(key, f"must be <= {high}")
        return float(value)

    def integer(self, key, *, low=None) -> int:
        value = self._raw(key, True)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, "must be an integer")
        if low is not None and value < low:
            raise self.error(key, f"must be >= {low}")
        return value

    def text(self, key, required=True) -> str | None:
        value = self._raw(key, required)
        if value is None:
            return None
        if not isinstance(value, (str, int)) or isinstance(value, bool) or str(value).strip() == "":
            raise self.error(key, "must be a non-empty string")
        return str(value)

    def section(self, key, required=True) -> _Section | None:
        value = self._raw(key, required)
        if value is None:
            return None
        sec = _Section(self.file, self.key(key), value)
        sec.source()
        return sec

    def plain_section(self, key) -> _Section:
        """A mapping without its own ``source:`` (its parent's note covers it)."""
        return _Section(self.file, self.key(key), self._raw(key, True))

    def items(self, key, *, min_len=1) -> list:
        value = self._raw(key, True)
        if not isinstance(value, list):
            raise self.error(key, "must be a list")
        if len(value) < min_len:
            raise self.error(key, f"needs at least {min_len} entries")
        return value

    def numbers(self, key, *, length=None, min_len=1) -> list[float]:
        values = self.items(key, min_len=min_len)
        if length is not None and len(values) != length:
            raise self.error(key, f"must have {length} entries")
        for v in values:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise self.error(key, f"entry {_show(v)} is not a number")
        return [float(v) for v in values]

    def source(self) -> str:
        value = self.data.get("source")
        if not isinstance(value, str) or not value.strip():
            raise AircraftDataError(f"{self.file}: {self.key('source')}: every block needs a non-empty "
                                    f"source note (where its figures come from, or how they were estimated)")
        return value

    def dataclass(self, cls):
        """An instance of ``cls`` from this section: each field's metadata names its key,
        its factor to SI and its bounds; a field with a default is optional."""
        values = {"source": self.source()}
        for f in fields(cls):
            if f.name == "source":
                continue
            m = f.metadata
            key, kind, optional = m["key"], m["kind"], f.default is not MISSING
            if optional and self.data.get(key) is None:
                self.used.add(key)
                continue
            if kind == "number":
                values[f.name] = self.number(key, low=m["low"], high=m["high"]) * m["scale"]
            elif kind == "text":
                values[f.name] = self.text(key)
            elif kind == "texts":
                values[f.name] = tuple(str(x) for x in self.items(key))
            elif kind == "bools":
                items = self.items(key)
                if not all(isinstance(x, bool) for x in items):
                    raise self.error(key, "must be a list of true/false")
                values[f.name] = tuple(items)
            elif kind == "mapping":
                sub = self.plain_section(key)
                out = {}
                for name in list(sub.data):
                    out[str(name)] = sub.number(name)
                sub.finish()
                values[f.name] = out
        self.finish()
        return cls(**values)

    def finish(self) -> None:
        unknown = [k for k in self.data if k not in self.used]
        if unknown:
            raise self.error(unknown[0], f"unknown key; expected one of {', '.join(sorted(map(str, self.used)))}")


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _normal(name) -> str:
    return " ".join(str(name).upper().split())


# ----------------------------------------------------------------------------- the model

class AircraftPerformance:
    """One aircraft type's performance data and model, loaded and validated from YAML."""

    def __init__(self, path: str | Path):
        path = Path(path)
        self.path = path
        file = str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise AircraftDataError(f"{file}: cannot read: {exc.strerror or exc}") from None
        try:
            doc = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise AircraftDataError(f"{file}: not valid YAML: {exc}") from None
        top = _Section(file, "", doc)
        self._read(top, path.stem, file)
        top.finish()
        self._polar_cache: dict = {}
        self.drag_factor = 1.0       # this airframe's drag / the book's (PERF FACTOR)
        self.fuel_flow_factor = 1.0  # these engines' fuel flow / the book's

    def with_perf_factors(self, drag_factor: float = 1.0, fuel_flow_factor: float = 1.0) -> "AircraftPerformance":
        """This type with the drag and fuel flow of one airframe: the plant's truth (an aged
        aircraft burns more than the book) or an FMC's PERF FACTOR entry (what the crew
        told it). The book itself is unchanged."""
        for name, v in (("drag_factor", drag_factor), ("fuel_flow_factor", fuel_flow_factor)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.8 <= v <= 1.25:
                raise ValueError(f"{name} {v!r} must be a number within 0.8..1.25")
        import copy

        out = copy.copy(self)
        out._polar_cache = {}
        out.drag_factor, out.fuel_flow_factor = float(drag_factor), float(fuel_flow_factor)
        return out

    # -- loading ---------------------------------------------------------------------------

    def _read(self, top: _Section, stem: str, file: str = "") -> None:
        version = top.integer("schema_version", low=1)
        if version != SCHEMA_VERSION:
            raise top.error("schema_version", f"this loader reads schema version {SCHEMA_VERSION}")
        self.type = top.text("type")
        if self.type.lower() != stem.lower():
            raise top.error("type", f"must match the file name '{stem}'")
        self.name = top.text("name")
        self.manufacturer = top.text("manufacturer")   # units and conventions (Boeing CI, Airbus CONF)
        self.icao_type = top.text("icao_type")
        self.variant = top.text("variant", required=False)
        refs = top._raw("references", False)
        if refs is not None and not isinstance(refs, dict):
            raise top.error("references", "must be a mapping of key: citation")
        self.references = dict(refs or {})

        self._read_masses(top.section("masses"))
        self._read_geometry(top.section("geometry"))
        self._read_aero(top.plain_section("aerodynamics"))
        self.engine = self._read_engines(top.section("engines"))
        self._read_limits(top.section("limits"))
        self._read_fuel(top.section("fuel"))
        self._read_fuel_system(top, file)
        self._read_type_behaviour(top)
        self.masses = Masses(self._oew, self._mzfw, self._mlw, self._mtow, self._mrw,
                             sum(t.capacity_kg for t in self.tanks))

    def _read_masses(self, sec: _Section) -> None:
        self._oew = sec.number("oew_kg", low=0, low_open=True)
        self._mzfw = sec.number("mzfw_kg", low=0, low_open=True)
        self._mlw = sec.number("mlw_kg", low=0, low_open=True)
        self._mtow = sec.number("mtow_kg", low=0, low_open=True)
        self._mrw = sec.number("mrw_kg", low=0, low_open=True, required=False)
        # the loadsheet's zero-fuel CG the crew enters (fraction of the MAC); estimated per type
        zcg = sec.number("zfw_cg_mac", low=0.0, high=0.6, required=False)
        self.zfw_cg_mac = 0.25 if zcg is None else zcg
        if self._mzfw > self._mtow:
            raise sec.error("mzfw_kg", f"must not exceed {sec.key('mtow_kg')} = {self._mtow:g}")
        if self._mlw > self._mtow:
            raise sec.error("mlw_kg", f"must not exceed {sec.key('mtow_kg')} = {self._mtow:g}")
        if self._oew >= self._mzfw:
            raise sec.error("oew_kg", f"must be less than {sec.key('mzfw_kg')} = {self._mzfw:g}")
        if self._mrw is not None and self._mrw < self._mtow:
            raise sec.error("mrw_kg", f"must not be less than {sec.key('mtow_kg')} = {self._mtow:g}")
        sec.finish()

    def _read_geometry(self, sec: _Section) -> None:
        self.wing_area = sec.number("wing_area_m2", low=0, low_open=True)
        self.wing_span = sec.number("wing_span_m", low=0, low_open=True)
        self.mac = sec.number("mac_m", low=0, low_open=True)
        self.sweep = sec.number("sweep_quarter_chord_deg", low=0, high=60) * DEG
        self.thickness_to_chord = sec.number("thickness_to_chord", low=0, high=0.25, low_open=True)
        self.aspect_ratio = self.wing_span ** 2 / self.wing_area
        if not 3.0 <= self.aspect_ratio <= 20.0:
            raise sec.error("wing_span_m", f"gives aspect ratio {self.aspect_ratio:.2f} with "
                                           f"{sec.key('wing_area_m2')}; expected 3..20")
        sec.finish()

    def _read_aero(self, aero: _Section) -> None:
        clean = aero.section("clean")
        self.cd0 = clean.number("cd0", low=0, high=0.1, low_open=True)
        clean_e = clean.number("oswald_efficiency", low=0.3, high=1.0)
        clean.finish()

        comp = aero.section("compressibility")
        kappa = comp.number("korn_factor", low=0.7, high=1.1)
        comp.finish()
        cos_l = math.cos(self.sweep)
        # Korn: Mdd = kappa/cos - (t/c)/cos^2 - CL/(10 cos^3); Mcr = Mdd - 0.108 (Lock)
        self.mdd_at_zero_cl = kappa / cos_l - self.thickness_to_chord / cos_l ** 2
        self.mdd_per_cl = 1.0 / (10.0 * cos_l ** 3)
        self._mcr0 = self.mdd_at_zero_cl - LOCK_MCR_OFFSET

        gear = aero.section("landing_gear")
        self.gear_delta_cd0 = gear.number("delta_cd0", low=0, high=0.1)
        gear.finish()
        sb = aero.section("speedbrake")
        self.speedbrake_delta_cd0 = sb.number("delta_cd0_full", low=0, high=0.2)
        self.speedbrake_delta_cl_max = sb.number("delta_cl_max_full", low=-1.0, high=0.0)
        sb.finish()

        entries = aero.items("configurations", min_len=2)
        detents, names = [], {}
        for i, entry in enumerate(entries):
            sec = _Section(aero.file, f"{aero.key('configurations')}[{i}]", entry)
            sec.source()
            name = sec.text("name")
            aliases = entry.get("aliases", []) or []
            sec.used.add("aliases")
            if not isinstance(aliases, list):
                raise sec.error("aliases", "must be a list of names")
            if i == 0 and _normal(name) != "CLEAN":
                raise sec.error("name", "the first configuration must be 'clean'")
            e = sec.number("oswald_efficiency", low=0.3, high=1.0)
            vfe = None
            if i == 0:
                delta = sec.number("delta_cd0", low=0, high=0)
                if abs(e - clean_e) > 1e-9:
                    raise sec.error("oswald_efficiency", f"must equal "
                                    f"{clean.key('oswald_efficiency')} = {clean_e:g}")
            else:
                delta = sec.number("delta_cd0", low=0, high=0.3)
                vfe = sec.number("vfe_kt", low=0, low_open=True) * KT
            detent = FlapDetent(
                name=name, index=i, aliases=tuple(str(a) for a in aliases),
                flap_deg=sec.number("flap_deg", low=0, high=60),
                slat_deg=sec.number("slat_deg", low=0, high=40),
                delta_cd0=delta, oswald_efficiency=e,
                induced_drag_factor=1.0 / (math.pi * self.aspect_ratio * e),
                cl_max=sec.number("cl_max", low=0.5, high=4.0), vfe_cas=vfe)
            if detents:
                prev = detents[-1]
                if detent.cl_max <= prev.cl_max:
                    raise sec.error("cl_max", f"must exceed the previous detent's ({prev.name}) {prev.cl_max:g}")
                if detent.delta_cd0 < prev.delta_cd0:
                    raise sec.error("delta_cd0", f"must not be below the previous detent's "
                                                 f"({prev.name}) {prev.delta_cd0:g}")
                if prev.vfe_cas is not None and vfe > prev.vfe_cas + 1e-9:
                    raise sec.error("vfe_kt", f"must not exceed the previous detent's ({prev.name}) "
                                              f"{prev.vfe_cas / KT:g} kt")
            for label in (name, *detent.aliases):
                key = _normal(label)
                if key in names:
                    raise sec.error("name", f"name or alias '{label}' already used by detent "
                                            f"'{names[key].name}'")
                names[key] = detent
            sec.finish()
            detents.append(detent)
        self.detents = tuple(detents)
        self._detent_by_name = names

        def detent_list(key):
            out = []
            for label in aero.items(key):
                d = names.get(_normal(label))
                if d is None:
                    raise aero.error(key, f"flap detent '{label}' is not among the configurations "
                                          f"({', '.join(x.name for x in detents)})")
                out.append(d.name)
            return tuple(out)

        self.takeoff_detents = detent_list("takeoff_detents")
        self.landing_detents = detent_list("landing_detents")
        aero.finish()

    def _read_engines(self, sec: _Section) -> EngineData:
        model = sec.text("model")
        count = sec.integer("count", low=1)
        bpr = sec.number("bypass_ratio", low=0, high=20)
        rated = sec.number("rated_thrust_n", low=0, low_open=True)

        lapse = sec.section("thrust_lapse")
        mach_lapse = lapse.number("mach_lapse", low=0, high=1)
        hot_lapse = lapse.number("hot_day_lapse", low=0, high=10)
        ref = lapse.plain_section("max_cruise_reference")
        ref_mach = ref.number("mach", low=0.3, high=0.95)
        ref_alt = ref.number("pressure_altitude_ft", low=10000, high=50000) * FT
        ref_thrust = ref.number("thrust_n", low=0, low_open=True)
        ref.finish()
        lapse.finish()

        ratings_sec = sec.plain_section("ratings")
        ratings = {}
        for name in list(ratings_sec.data):
            r = ratings_sec.section(name)
            ratings[str(name)] = (r.number("thrust_factor", low=0, high=1.2, low_open=True),
                                  r.number("flat_rated_isa_deviation_k", low=-30, high=50))
            r.finish()
        for name in REQUIRED_RATINGS:
            if name not in ratings:
                raise ratings_sec.error(name, f"missing (required ratings: {', '.join(REQUIRED_RATINGS)})")
        order = [n for n in ("takeoff", "max_continuous", "max_climb", "max_cruise") if n in ratings]
        for hi, lo in zip(order, order[1:]):
            if ratings[lo][0] > ratings[hi][0]:
                raise AircraftDataError(f"{sec.file}: {ratings_sec.key(lo)}.thrust_factor = {ratings[lo][0]:g}: "
                                        f"must not exceed {ratings_sec.key(hi)}.thrust_factor = {ratings[hi][0]:g}")
        ratings_sec.finish()

        # theta exponent c from the max-cruise reference: T = F k delta_t (1 - a sqrt M) theta_t^-c
        p = _isa_pressure(ref_alt)
        f = 1.0 + 0.2 * ref_mach ** 2
        delta_t = p / P0 * atm.pitot_ratio_unchecked(ref_mach)
        theta_t = _isa_temperature(p) / T0 * f
        base = rated * ratings["max_cruise"][0] * delta_t * (1.0 - mach_lapse * math.sqrt(ref_mach))
        theta_exp = math.log(ref_thrust / base) / math.log(1.0 / theta_t)
        if not 0.0 <= theta_exp <= 3.0:
            raise AircraftDataError(f"{sec.file}: {ref.key('thrust_n')} = {ref_thrust:g}: implies a corrected-"
                                    f"thrust temperature exponent {theta_exp:.2f}, outside 0..3; check it "
                                    f"against {sec.key('rated_thrust_n')} and the max_cruise factor")

        idle = sec.section("idle")
        idle_fraction = idle.number("thrust_fraction", low=0, high=0.2, low_open=True)
        idle_lapse = idle.number("mach_lapse", low=0, high=1.2)
        idle.finish()

        ff = sec.section("fuel_flow")
        fractions = ff.numbers("icao_thrust_fraction", min_len=3)
        flows = ff.numbers("icao_fuel_flow_kg_s", length=len(fractions))
        for seq, key in ((fractions, "icao_thrust_fraction"), (flows, "icao_fuel_flow_kg_s")):
            if any(b <= a for a, b in zip(seq, seq[1:])) or seq[0] <= 0:
                raise ff.error(key, "must be positive and strictly increasing")
        if abs(fractions[0] - idle_fraction) > 1e-9:
            raise ff.error("icao_thrust_fraction", f"first entry must be the idle point "
                                                   f"{idle.key('thrust_fraction')} = {idle_fraction:g}")
        cr = ff.plain_section("cruise_reference")
        cr_mach = cr.number("mach", low=0.3, high=0.95)
        cr_alt = cr.number("pressure_altitude_ft", low=10000, high=50000) * FT
        cr_thrust = cr.number("thrust_n", low=0, low_open=True)
        cr_tsfc = cr.number("tsfc_g_per_kn_s", low=5, high=40) * 1e-6  # kg/(N s)
        cr.finish()
        f0, f1, f2 = _fit_quadratic([x * rated for x in fractions], flows)
        for t in (0.0, 1.1 * rated):
            if f1 + 2.0 * f2 * t <= 0.0:
                raise ff.error("icao_fuel_flow_kg_s", "fitted fuel flow must rise with thrust up to 110 % rated")
        p = _isa_pressure(cr_alt)
        f = 1.0 + 0.2 * cr_mach ** 2
        delta_t = p / P0 * atm.pitot_ratio_unchecked(cr_mach)
        theta_t = _isa_temperature(p) / T0 * f
        tc = cr_thrust / delta_t
        ffc = cr_thrust * cr_tsfc / (delta_t * math.sqrt(theta_t))
        k_mach = ((ffc - f0 - f2 * tc * tc) / (f1 * tc) - 1.0) / cr_mach
        if not 0.0 <= k_mach <= 4.0:
            raise cr.error("tsfc_g_per_kn_s", f"implies a Mach factor {k_mach:.2f} on corrected SFC, outside 0..4")
        # test-bed data are for a new, bare engine: installed, in-service fuel flow is higher
        factor = ff.number("fuel_flow_factor", low=1.0, high=1.2)
        f0, f1, f2 = f0 * factor, f1 * factor, f2 * factor
        ff.finish()
        sec.finish()
        return EngineData(model=model, count=count, bypass_ratio=bpr, rated_thrust=rated,
                          mach_lapse=mach_lapse, theta_exponent=theta_exp, hot_day_lapse=hot_lapse,
                          ratings=ratings, idle_thrust_fraction=idle_fraction, idle_mach_lapse=idle_lapse,
                          fuel_flow_coefficients=(f0, f1, f2), fuel_flow_mach_factor=k_mach)

    def _read_limits(self, sec: _Section) -> None:
        def speed(key):
            return sec.number(key, low=0, low_open=True) * KT

        def load_factors(key):
            lo, hi = sec.numbers(key, length=2)
            if not lo < 1.0 < hi:
                raise sec.error(key, "must be [negative or zero limit, positive limit > 1]")
            return (lo, hi)

        self.limits = Limits(
            vmo_cas=speed("vmo_kt"), mmo=sec.number("mmo", low=0.3, high=1.0),
            max_operating_altitude=sec.number("max_operating_altitude_ft", low=1000, high=60000) * FT,
            vlo_extend_cas=speed("vlo_extend_kt"), vlo_retract_cas=speed("vlo_retract_kt"),
            vle_cas=speed("vle_kt"), mle=sec.number("mle", low=0.2, high=1.0),
            max_bank=sec.number("max_bank_deg", low=0, high=90, low_open=True) * DEG,
            autopilot_max_bank=sec.number("autopilot_max_bank_deg", low=0, high=90, low_open=True) * DEG,
            load_factor_clean=load_factors("load_factor_clean"),
            load_factor_flaps=load_factors("load_factor_flaps"),
            vfe_cas={d.name: d.vfe_cas for d in self.detents[1:]})
        for d in self.detents[1:]:
            if d.vfe_cas > self.limits.vmo_cas + 1e-9:
                raise AircraftDataError(f"{sec.file}: aerodynamics.configurations[{d.index}].vfe_kt = "
                                        f"{d.vfe_cas / KT:g}: must not exceed {sec.key('vmo_kt')} = "
                                        f"{self.limits.vmo_cas / KT:g}")
        if self.limits.vle_cas < self.limits.vlo_extend_cas:
            raise sec.error("vle_kt", f"must not be below {sec.key('vlo_extend_kt')}")
        sec.finish()

    def _read_fuel(self, sec: _Section) -> None:
        self.fuel_density = sec.number("density_kg_per_l", low=0.7, high=0.9)
        usable = self.usable_fuel_l = sec.number("usable_capacity_l", low=0, low_open=True)
        tanks, seen = [], set()
        for i, entry in enumerate(sec.items("tanks")):
            t = _Section(sec.file, f"{sec.key('tanks')}[{i}]", entry)
            name = t.text("name")
            if name in seen:
                raise t.error("name", "duplicate tank name")
            seen.add(name)
            litres = t.number("capacity_l", low=0, low_open=True)
            arm = t.number("arm_m", low=-100, high=100, required=False)
            t.finish()
            tanks.append(FuelTank(name, litres, litres * self.fuel_density, arm))
        total = sum(t.capacity_l for t in tanks)
        if abs(total - usable) > 0.01 * usable:
            raise sec.error("usable_capacity_l", f"differs from the sum of the tanks ({total:g} L) by more than 1 %")
        self.tanks = tuple(tanks)
        sec.finish()

    def _read_fuel_system(self, top: _Section, file: str) -> None:
        """The optional ``fuel_system:`` section (tanks, pumps, valves: avionics_common.fuel_layout);
        its tanks must be ``fuel.tanks`` (same names and order, capacities within 0.1 L, arms
        equal once moved from LEMAC to the datum)."""
        from avionics_common.fuel_layout import FuelLayoutError, build_layout

        raw = top._raw("fuel_system", False)
        self.fuel_layout = None
        if raw is None:
            return
        try:
            lay = build_layout(raw, type_name=self.type, file=file, type_total_l=self.usable_fuel_l)
        except FuelLayoutError as exc:
            raise AircraftDataError(str(exc)) from None
        names = [t.name for t in self.tanks]
        if list(lay.tank_names) != names:
            raise top.error("fuel_system", f"tanks {', '.join(lay.tank_names)} must be fuel.tanks "
                                           f"({', '.join(names)}) in the same order")
        for i, (a, b) in enumerate(zip(self.tanks, lay.tanks)):
            if abs(a.capacity_l - b.capacity_m3 * 1000.0) > 0.1:
                raise top.error("fuel_system", f"tanks[{i}] ({b.name}) capacity {b.capacity_m3 * 1000:g} L differs "
                                               f"from fuel.tanks[{i}] capacity_l {a.capacity_l:g}")
            if a.arm is not None and abs(a.arm + lay.lemac_m - b.arm_m) > 0.01:
                raise top.error("fuel_system", f"tanks[{i}] ({b.name}) arm {b.arm_m:g} m aft of the datum is not "
                                               f"fuel.tanks[{i}] arm_m {a.arm:g} aft of LEMAC + lemac_m "
                                               f"{lay.lemac_m:g}")
        self.fuel_layout = lay

    def _read_type_behaviour(self, top: _Section) -> None:
        sec = top.section("procedures")
        self.procedures = sec.dataclass(Procedures)
        for key in ("takeoff_flap", "landing_flap"):
            if _normal(getattr(self.procedures, key)) not in self._detent_by_name:
                raise sec.error(key, f"no such flap detent; detents: {', '.join(d.name for d in self.detents)}")
        for label in self.procedures.approach_flaps:
            if _normal(label) not in self._detent_by_name:
                raise sec.error("approach_flaps", f"flap detent '{label}' is not among the configurations")
        if self.procedures.cruise_mach > self.limits.mmo - 0.02:
            raise sec.error("cruise_mach", f"must be at least 0.02 below {self.type} MMO {self.limits.mmo:g}")
        sec = top.section("handling")
        self.handling = sec.dataclass(Handling)
        missing = [d.name for d in self.detents if d.name not in self.handling.cl0_by_detent]
        if missing:
            raise sec.error("cl0_by_detent", f"needs every flap detent; missing: {', '.join(missing)}")
        sec = top.section("engine_model")
        self.engine_model = sec.dataclass(EngineModel)
        # the engine indication's red lines and amber bands: the EICAS validates its own section
        sec = top.section("engine_indication")
        self.engine_indication = dict(sec.data)
        sec.used.update(sec.data)
        if len(self.engine_model.reverser_fitted) != self.engine.count:
            raise sec.error("reverser_fitted", f"needs one entry per engine ({self.engine.count})")

    # -- configuration -----------------------------------------------------------------------

    def detent(self, flaps: str | int) -> FlapDetent:
        """The flap detent by name/alias (case-insensitive) or index (0 = clean)."""
        if isinstance(flaps, int) and not isinstance(flaps, bool):
            if 0 <= flaps < len(self.detents):
                return self.detents[flaps]
        else:
            d = self._detent_by_name.get(_normal(flaps))
            if d is not None:
                return d
        raise ValueError(f"{self.type}: no flap detent {flaps!r}; detents: "
                         f"{', '.join(d.name for d in self.detents)} (or index 0-{len(self.detents) - 1})")

    def configuration(self, flaps: str | int = 0, gear_down: bool = False, speedbrake: float = 0.0) -> Configuration:
        """A validated configuration for this type (raises on an unknown detent)."""
        config = Configuration(flaps, gear_down, speedbrake)
        self._polar(config)
        return config

    def _polar(self, config: Configuration) -> tuple[float, float, float]:
        """(CD0, K, CLmax) of a configuration, cached per configuration."""
        polar = self._polar_cache.get(config)
        if polar is None:
            if not isinstance(config, Configuration):
                raise TypeError(f"config must be a Configuration, got {config!r}")
            d = self.detent(config.flaps)
            cd0 = self.cd0 + d.delta_cd0 + config.speedbrake * self.speedbrake_delta_cd0
            if config.gear_down:
                cd0 += self.gear_delta_cd0
            polar = (cd0, d.induced_drag_factor, d.cl_max + config.speedbrake * self.speedbrake_delta_cl_max)
            self._polar_cache[config] = polar
        return polar

    # -- aerodynamics ------------------------------------------------------------------------

    def drag_divergence_mach(self, cl: float) -> float:
        """Mdd (dCD/dM = 0.1) at a lift coefficient (Korn equation)."""
        return self.mdd_at_zero_cl - self.mdd_per_cl * abs(cl)

    def drag_coefficient(self, cl: float, mach: float, config: Configuration = CLEAN) -> float:
        """CD = CD0 + K CL^2 + wave drag 20 (M - Mcr)^4 above the critical Mach."""
        cd0, k, _ = self._polar(config)
        cd = cd0 + k * cl * cl
        excess = mach - self._mcr0 + self.mdd_per_cl * abs(cl)
        if excess > 0.0:
            excess *= excess
            cd += 20.0 * excess * excess
        return cd * self.drag_factor

    def lift_coefficient(self, mass_kg: float, tas_m_s: float, density_kg_m3: float,
                         load_factor: float = 1.0) -> float:
        return load_factor * mass_kg * G0 / (0.5 * density_kg_m3 * tas_m_s * tas_m_s * self.wing_area)

    def drag_force(self, mass_kg: float, tas_m_s: float, density_kg_m3: float, mach: float,
                   config: Configuration = CLEAN, load_factor: float = 1.0) -> float:
        """Drag (N) with lift = load factor x weight (eq. 3.41 for n = 1)."""
        qs = 0.5 * density_kg_m3 * tas_m_s * tas_m_s * self.wing_area
        return qs * self.drag_coefficient(load_factor * mass_kg * G0 / qs, mach, config)

    def cl_max(self, config: Configuration = CLEAN) -> float:
        """1-g maximum lift coefficient (low Mach) of a configuration."""
        return self._polar(config)[2]

    def stall_speed_cas(self, mass_kg: float, config: Configuration = CLEAN, load_factor: float = 1.0,
                        pressure_pa: float = P0) -> float:
        """1-g stall speed (CAS, m/s) at a load factor; CAS = EAS at sea level."""
        eas = math.sqrt(2.0 * load_factor * mass_kg * G0 / (RHO0 * self.wing_area * self._polar(config)[2]))
        return eas if pressure_pa == P0 else atm.eas_to_cas_unchecked(eas, pressure_pa)

    # -- propulsion (per engine) -------------------------------------------------------------

    def max_thrust(self, rating: str, pressure_pa: float, temperature_k: float, mach: float) -> float:
        """Rated thrust (N, one engine): takeoff, max_continuous, max_climb, max_cruise or idle."""
        try:
            factor, flat_dev = self.engine.ratings[rating]
        except KeyError:
            if rating == "idle":
                return self.idle_thrust(pressure_pa, temperature_k, mach)
            raise ValueError(f"{self.type}: no thrust rating {rating!r}; ratings: "
                             f"{', '.join(self.engine.ratings)}, idle") from None
        eng = self.engine
        mach = mach if mach > 0.0 else 0.0
        f = 1.0 + 0.2 * mach * mach
        t_isa = atm.isa_temperature_at_pressure_unchecked(pressure_pa)
        thrust = (eng.rated_thrust * factor * pressure_pa / P0 * atm.pitot_ratio_unchecked(mach)
                  * (1.0 - eng.mach_lapse * math.sqrt(mach)) * (t_isa * f / T0) ** -eng.theta_exponent)
        hot = temperature_k - t_isa - flat_dev
        if hot > 0.0:  # beyond the flat-rating corner (Mattingly eq. 2.45b)
            thrust *= max(0.0, 1.0 - eng.hot_day_lapse * hot * f / (T0 * (1.5 + mach)))
        return thrust if thrust > 0.0 else 0.0

    def idle_thrust(self, pressure_pa: float, temperature_k: float, mach: float) -> float:
        """Flight-idle net thrust (N, one engine)."""
        eng = self.engine
        f = 1.0 + 0.2 * mach * mach
        lapse = 1.0 - eng.idle_mach_lapse * mach
        return eng.rated_thrust * eng.idle_thrust_fraction * pressure_pa / P0 * atm.pitot_ratio_unchecked(mach) * (lapse if lapse > 0.0 else 0.0)

    def fuel_flow(self, thrust_per_engine_n: float, pressure_pa: float, temperature_k: float, mach: float) -> float:
        """Fuel flow (kg/s, one engine) at a net thrust; never below the idle fuel flow."""
        eng = self.engine
        f = 1.0 + 0.2 * mach * mach
        delta_t = pressure_pa / P0 * atm.pitot_ratio_unchecked(mach)
        lapse = 1.0 - eng.idle_mach_lapse * mach
        idle = eng.rated_thrust * eng.idle_thrust_fraction * delta_t * (lapse if lapse > 0.0 else 0.0)
        tc = (thrust_per_engine_n if thrust_per_engine_n > idle else idle) / delta_t
        f0, f1, f2 = eng.fuel_flow_coefficients
        corrected = f0 + (f1 * (1.0 + eng.fuel_flow_mach_factor * mach) + f2 * tc) * tc
        return corrected * delta_t * math.sqrt(temperature_k * f / T0) * self.fuel_flow_factor

    def lever_for_thrust(self, thrust_per_engine_n: float, pressure_pa: float, temperature_k: float,
                         mach: float) -> float:
        """The forward thrust lever (0 idle .. 1 take-off rating) whose steady thrust is
        ``thrust_per_engine_n``, clamped: the EEC schedules thrust linearly between flight
        idle and the take-off rating at the present conditions."""
        idle = self.idle_thrust(pressure_pa, temperature_k, mach)
        to = self.max_thrust("takeoff", pressure_pa, temperature_k, mach)
        if to <= idle:
            return 0.0
        f = (thrust_per_engine_n - idle) / (to - idle)
        return 0.0 if f < 0.0 else (1.0 if f > 1.0 else f)

    def lever_for_rating(self, rating: str, pressure_pa: float, temperature_k: float, mach: float) -> float:
        """The lever that gives a rating's thrust (max_climb, max_cruise, ...)."""
        return self.lever_for_thrust(self.max_thrust(rating, pressure_pa, temperature_k, mach),
                                     pressure_pa, temperature_k, mach)

    def tsfc(self, thrust_per_engine_n: float, pressure_pa: float, temperature_k: float, mach: float) -> float:
        """Thrust-specific fuel consumption C = Wf/T (kg/(N s)), eq. 3.27."""
        return self.fuel_flow(thrust_per_engine_n, pressure_pa, temperature_k, mach) / thrust_per_engine_n

    def __repr__(self) -> str:
        return f"AircraftPerformance({self.type!r}, {self.name!r}, {self.engine.count} x {self.engine.model})"


def _fit_quadratic(xs: list[float], ys: list[float]) -> tuple[float, float, float]:
    """Least-squares y = a + b x + c x^2 (normal equations, scaled for conditioning)."""
    scale = max(xs)
    us = [x / scale for x in xs]
    s = [sum(u ** k for u in us) for k in range(5)]
    r = [sum(y * u ** k for u, y in zip(us, ys)) for k in range(3)]
    m = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]]
    det = _det3(m)
    coeffs = []
    for col in range(3):
        mc = [row[:] for row in m]
        for i in range(3):
            mc[i][col] = r[i]
        coeffs.append(_det3(mc) / det)
    a, b, c = coeffs
    return a, b / scale, c / scale ** 2


def _det3(m) -> float:
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


# ----------------------------------------------------------------------------- loading

def aircraft_dir() -> Path:
    """``<workspace>/aircraft`` (workspace from $AVIONICS_WORKSPACE or found upwards)."""
    from avionics_bus.config import workspace_dir

    return workspace_dir() / "aircraft"


def known_aircraft(directory: str | Path | None = None) -> list[str]:
    d = Path(directory) if directory is not None else aircraft_dir()
    return sorted(p.stem for p in d.glob("*.yaml")) if d.is_dir() else []


def load_aircraft(name_or_path: str | Path) -> AircraftPerformance:
    """Load a type by name (``ros2_ws/aircraft/<name>.yaml``) or from an explicit YAML path."""
    text = str(name_or_path)
    if isinstance(name_or_path, Path) or text.endswith((".yaml", ".yml")) or "/" in text or "\\" in text:
        path = Path(name_or_path)
        if not path.is_file():
            raise AircraftDataError(f"{path}: no such aircraft data file")
        return AircraftPerformance(path)
    directory = aircraft_dir()
    path = directory / f"{text.lower()}.yaml"
    if not path.is_file():
        known = known_aircraft(directory)
        raise AircraftDataError(f"unknown aircraft type {text!r}; known types: "
                                f"{', '.join(known) if known else 'none'} (in {directory})")
    return AircraftPerformance(path)


# ----------------------------------------------------------------------------- benchmark
