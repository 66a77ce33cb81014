"""What ssa_sim reads back from a JSBSim aircraft file: mass, wing area, lift, drag and thrust tables.

Used for validation (non-physical mass or inertia -> ConfigError naming the XML field) and for the
steady-climb performance theta_max(alpha) that the fixed-wing avoidance logic needs. The tables are
the very ones JSBSim flies (found by their `name` attributes), so the two cannot drift apart.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from bisect import bisect_right
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ssa_sim.errors import ConfigError
from ssa_sim.frames import FT_TO_M, G0, LB_TO_KG, SLUGFT2_TO_KGM2

_AREA = {"M2": 1.0, "FT2": FT_TO_M**2}
_MASS = {"KG": 1.0, "LBS": LB_TO_KG}
_INERTIA = {"SLUG*FT2": SLUGFT2_TO_KGM2, "KG*M2": 1.0}
RHO_SEA_LEVEL = 1.225  # kg/m^3, ISA


def _interp(v: float, xp: list[float], fp: list[float]) -> float:
    """np.interp(v, xp, fp) for one value, bit for bit, without numpy's per-call overhead.

    The steady-climb solver calls the thrust table ~300 times per theta_max (docs/profile.md).
    Same branches as numpy's arr_interp: NaN passes, clamps at the ends, a knot returns its value.
    """
    if v != v:
        return v
    if v < xp[0]:
        return fp[0]
    n = len(xp)
    if v > xp[n - 1]:
        return fp[n - 1]
    j = bisect_right(xp, v) - 1
    if j == n - 1 or xp[j] == v:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (v - xp[j]) + fp[j]
    if r != r:
        r = slope * (v - xp[j + 1]) + fp[j + 1]
        if r != r and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


def _increasing(a: np.ndarray) -> bool:
    return bool(a.ndim == 1 and np.all(np.diff(a) > 0))


@dataclass(frozen=True)
class Table1D:
    x: np.ndarray
    y: np.ndarray
    _xy: tuple | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if _increasing(self.x):  # numpy's binary search and bisect agree only on strictly increasing keys
            object.__setattr__(self, "_xy", (self.x.astype(float).tolist(), self.y.astype(float).tolist()))

    def __call__(self, v: float) -> float:
        if self._xy is None:
            return float(np.interp(v, self.x, self.y))
        return _interp(float(v), *self._xy)


@dataclass(frozen=True)
class Table2D:
    rows: np.ndarray
    cols: np.ndarray
    data: np.ndarray  # (len(rows), len(cols))
    _lists: tuple | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if _increasing(self.rows) and _increasing(self.cols):
            cols_data = [self.data[:, j].astype(float).tolist() for j in range(len(self.cols))]
            lists = (self.rows.astype(float).tolist(), self.cols.astype(float).tolist(), cols_data)
            object.__setattr__(self, "_lists", lists)

    def __call__(self, r: float, c: float) -> float:
        # Bilinear with clamping at the edges, as JSBSim tables do.
        if self._lists is None:
            col = np.array([np.interp(r, self.rows, self.data[:, j]) for j in range(len(self.cols))])
            return float(np.interp(c, self.cols, col))
        rows, cols, cols_data = self._lists
        r, c = float(r), float(c)
        if c != c:
            return c
        # Only the two columns around c enter numpy's result, so only those are interpolated.
        if c <= cols[0]:
            return _interp(r, rows, cols_data[0])
        if c >= cols[-1]:
            return _interp(r, rows, cols_data[-1])
        j = bisect_right(cols, c) - 1
        if cols[j] == c:
            return _interp(r, rows, cols_data[j])
        pair = [_interp(r, rows, cols_data[j]), _interp(r, rows, cols_data[j + 1])]
        return _interp(c, cols[j : j + 2], pair)


@dataclass(frozen=True)
class AircraftModel:
    """SI summary of the aircraft file. thrust_n(airspeed_mps, motor 0..1); cl/cd of alpha (rad)."""

    source: Path
    mass_kg: float
    wing_area_m2: float
    inertia_kgm2: tuple[float, float, float]
    cl_alpha: Table1D
    cd_stall: Table1D
    cd0: float
    k_induced: float
    thrust: Table2D

    @property
    def weight_n(self) -> float:
        return self.mass_kg * G0

    def cl(self, alpha_rad: float) -> float:
        return self.cl_alpha(alpha_rad)

    def cd(self, alpha_rad: float) -> float:
        cl = self.cl_alpha(alpha_rad)
        return self.cd0 + self.k_induced * cl * cl + self.cd_stall(alpha_rad)

    def thrust_n(self, airspeed_mps: float, motor: float) -> float:
        return self.thrust(airspeed_mps, motor)

    def stall_alpha_rad(self) -> float:
        return float(self.cl_alpha.x[int(np.argmax(self.cl_alpha.y))])

    def stall_speed_mps(self, rho: float = RHO_SEA_LEVEL) -> float:
        clmax = float(np.max(self.cl_alpha.y))
        return math.sqrt(2.0 * self.weight_n / (rho * self.wing_area_m2 * clmax))

    def steady_climb(
        self, alpha_rad: float, motor: float = 1.0, rho: float = RHO_SEA_LEVEL
    ) -> tuple[float, float]:
        """(flight-path angle gamma, airspeed) of steady straight flight at this alpha and motor setting.

        Solves L + T sin(a) = W cos(g), T cos(a) - D = W sin(g) for g (bisection; T depends on V).
        Returns (-pi/2, 0) when no steady flight exists (no positive lift at this alpha).
        """
        cl, cd = self.cl(alpha_rad), self.cd(alpha_rad)
        if cl <= 1e-3:
            return -math.pi / 2, 0.0
        w, s = self.weight_n, self.wing_area_m2
        sa, ca = math.sin(alpha_rad), math.cos(alpha_rad)

        def speed(gamma: float) -> float:
            v = math.sqrt(max(2.0 * w * math.cos(gamma) / (rho * s * cl), 0.0))
            for _ in range(4):  # thrust's lift share: fixed point, converges fast (T sin a << W)
                lift = max(w * math.cos(gamma) - self.thrust_n(v, motor) * sa, 0.0)
                v = math.sqrt(2.0 * lift / (rho * s * cl))
            return v

        def excess(gamma: float) -> float:
            v = speed(gamma)
            return self.thrust_n(v, motor) * ca - 0.5 * rho * v * v * s * cd - w * math.sin(gamma)

        lo, hi = -math.pi / 2 + 1e-6, math.pi / 2 - 1e-6
        if excess(hi) > 0.0:
            return hi, speed(hi)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if excess(mid) > 0.0:
                lo = mid
            else:
                hi = mid
        g = 0.5 * (lo + hi)
        return g, speed(g)

    def theta_max_rad(self, alpha_rad: float, rho: float = RHO_SEA_LEVEL) -> float:
        """Pitch of a steady full-throttle climb at angle of attack `alpha_rad`: theta = gamma + alpha."""
        gamma, v = self.steady_climb(alpha_rad, 1.0, rho)
        if v == 0.0:
            return -math.pi / 2
        return gamma + alpha_rad


# ---- parsing -------------------------------------------------------------------------------------
def _positive(src: Path, field: str, value: float) -> float:
    if not math.isfinite(value) or value <= 0.0:
        raise ConfigError(src, field, f"must be a positive number (got {value:g})")
    return value


def _number(src: Path, el: ET.Element | None, field: str, units: dict[str, float] | None = None) -> float:
    if el is None or el.text is None:
        raise ConfigError(src, field, "required element is missing")
    try:
        v = float(el.text.strip())
    except ValueError:
        raise ConfigError(src, field, f"not a number: {el.text.strip()!r}") from None
    if units is not None:
        unit = el.get("unit", next(iter(units)) if len(units) == 1 else "")
        if unit not in units:
            raise ConfigError(src, field, f"unsupported unit {unit!r} (use one of {', '.join(units)})")
        v *= units[unit]
    return v


def _table(src: Path, root: ET.Element, name: str) -> np.ndarray:
    el = root.find(f".//table[@name='{name}']/tableData")
    if el is None or not (el.text or "").strip():
        raise ConfigError(src, f"table {name}", "required table is missing")
    lines = [ln.split() for ln in el.text.strip().splitlines() if ln.strip()]
    try:
        return np.array([[float(v) for v in ln] for ln in lines])
    except ValueError:
        raise ConfigError(src, f"table {name}", "non-numeric table entry") from None


def _table2d(src: Path, root: ET.Element, name: str) -> Table2D:
    el = root.find(f".//table[@name='{name}']/tableData")
    if el is None or not (el.text or "").strip():
        raise ConfigError(src, f"table {name}", "required table is missing")
    lines = [ln.split() for ln in el.text.strip().splitlines() if ln.strip()]
    try:
        cols = np.array([float(v) for v in lines[0]])
        body = np.array([[float(v) for v in ln] for ln in lines[1:]])
    except ValueError:
        raise ConfigError(src, f"table {name}", "non-numeric table entry") from None
    if body.ndim != 2 or body.shape[1] != len(cols) + 1:
        raise ConfigError(src, f"table {name}", "rows must have one value per column plus the row key")
    return Table2D(body[:, 0], cols, body[:, 1:])


def _property_value(src: Path, root: ET.Element, name: str) -> float:
    for el in root.iter("property"):
        if (el.text or "").strip() == name and el.get("value") is not None:
            try:
                return float(el.get("value", ""))
            except ValueError:
                raise ConfigError(src, name, f"not a number: {el.get('value')!r}") from None
    raise ConfigError(src, name, "required property declaration is missing")


def load_aircraft_model(path: str | Path) -> AircraftModel:
    """Parse and check `path` (a JSBSim aircraft XML written for ssa_sim)."""
    src = Path(path)
    if not src.is_file():
        raise ConfigError(src, None, "aircraft file not found")
    try:
        root = ET.parse(src).getroot()
    except ET.ParseError as exc:
        raise ConfigError(src, f"line {exc.position[0]}", f"invalid XML: {exc}") from None
    if root.tag != "fdm_config":
        raise ConfigError(src, root.tag, "not a JSBSim aircraft file (root must be <fdm_config>)")
    mass = _positive(src, "mass_balance.emptywt",
                     _number(src, root.find("mass_balance/emptywt"), "mass_balance.emptywt", _MASS))  # fmt: skip
    inertia = tuple(
        _positive(src, f"mass_balance.{ax}", _number(src, root.find(f"mass_balance/{ax}"), f"mass_balance.{ax}", _INERTIA))
        for ax in ("ixx", "iyy", "izz")
    )  # fmt: skip
    area = _positive(
        src, "metrics.wingarea", _number(src, root.find("metrics/wingarea"), "metrics.wingarea", _AREA)
    )
    cl = _table(src, root, "aero/easystar/CL-alpha")
    cds = _table(src, root, "aero/easystar/CD-stall")
    for name, t in (("aero/easystar/CL-alpha", cl), ("aero/easystar/CD-stall", cds)):
        if t.ndim != 2 or t.shape[1] != 2 or np.any(np.diff(t[:, 0]) <= 0):
            raise ConfigError(src, f"table {name}", "needs two columns with increasing alpha")
    cd0 = _property_value(src, root, "aero/easystar/CD0")
    k = _property_value(src, root, "aero/easystar/k")
    if cd0 < 0 or k < 0:
        raise ConfigError(
            src, "aero/easystar/CD0" if cd0 < 0 else "aero/easystar/k", "drag constants must be >= 0"
        )
    thrust = _table2d(src, root, "propulsion/easystar/thrust-N")
    return AircraftModel(
        source=src,
        mass_kg=mass,
        wing_area_m2=area,
        inertia_kgm2=inertia,  # type: ignore[arg-type]
        cl_alpha=Table1D(cl[:, 0], cl[:, 1]),
        cd_stall=Table1D(cds[:, 0], cds[:, 1]),
        cd0=cd0,
        k_induced=k,
        thrust=thrust,
    )
