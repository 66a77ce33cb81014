"""Wind, gusts and turbulence: the `wind:` block of an experiment and the field the vehicles fly in.

    wind: {speed_mps: 5, from_deg: 270, gust_mps: 1, turbulence: light}

- steady wind: `speed_mps` blowing FROM `from_deg` (meteorological, clockwise from north);
- gusts: a slowly varying horizontal perturbation, a Gauss-Markov process per axis (east, north) with
  std `gust_mps` and correlation time `gust_tau_s`, one seeded stream per run ("wind.gust"); both
  vehicles see the same sequence for the same seed;
- turbulence: MIL-F-8785C intensity by level, W20 (wind speed at 20 ft) 15 / 30 / 45 kt for light /
  moderate / severe. The fixed wing uses JSBSim's own Milspec Dryden model (seeded with
  atmosphere/randomseed); the kinematic helicopter has no JSBSim, so it gets `DrydenLite`: three
  first-order Gauss-Markov components with the low-altitude MIL-F-8785C intensities and scale lengths
  (frozen turbulence: correlation time = scale length / airspeed), seeded stream "wind.turbulence".

Calm air (all zero, `none`) builds no field at all: nothing is drawn, no JSBSim property is written, so
every existing run is unchanged bit for bit.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from ssa_sim.config import StrictModel
from ssa_sim.frames import KTS_TO_MS, M_TO_FT, forward_enu, rad
from ssa_sim.noise import GaussianBlock, GaussMarkovBlock
from ssa_sim.rng import child_rng

Turbulence = Literal["none", "light", "moderate", "severe"]

MAX_WIND_MPS = 40.0  # far above what a 0.7 kg foam aircraft or a small helicopter can fly in
#: MIL-F-8785C low-altitude intensity: wind speed at 20 ft per level (15 / 30 / 45 kt)
W20_MPS: dict[str, float] = {"none": 0.0, "light": 15.0 * KTS_TO_MS, "moderate": 30.0 * KTS_TO_MS,
                             "severe": 45.0 * KTS_TO_MS}  # fmt: skip
#: JSBSim Milspec `severity` (probability-of-exceedance row, used above 2000 ft): 3 light, 4 moderate, 6 severe
JSBSIM_SEVERITY: dict[str, int] = {"none": 0, "light": 3, "moderate": 4, "severe": 6}


class WindConfig(StrictModel):
    """The air the vehicle flies in. Degrees here only (YAML-facing); WindField works in radians."""

    speed_mps: float = Field(0.0, ge=0.0, le=MAX_WIND_MPS)
    from_deg: float = Field(0.0, ge=-360.0, le=360.0)  # where it blows from, clockwise from north
    gust_mps: float = Field(0.0, ge=0.0, le=MAX_WIND_MPS)  # 1-sigma per horizontal axis
    gust_tau_s: float = Field(8.0, gt=0.0, le=3600.0)  # correlation time of the gusts
    turbulence: Turbulence = "none"

    @property
    def calm(self) -> bool:
        return self.speed_mps == 0.0 and self.gust_mps == 0.0 and self.turbulence == "none"


def steady_wind_enu(speed_mps: float, from_rad: float) -> np.ndarray:
    """The air's velocity (ENU, m/s) of a wind of `speed_mps` blowing from `from_rad`."""
    return -float(speed_mps) * forward_enu(from_rad)


class DrydenLite:
    """Low-altitude MIL-F-8785C Dryden intensities and scale lengths as first-order Gauss-Markov
    processes (u, v along the horizontal axes east/north, w vertical), stepped once per physics tick."""

    MIN_AIRSPEED_MPS = 3.0  # hover: frozen turbulence would never decorrelate; take a slow drift instead

    def __init__(self, level: str, seed: int, dt_s: float):
        self.w20_mps = W20_MPS[level]
        self.dt_s = float(dt_s)
        self._gauss = GaussianBlock(child_rng(seed, "wind.turbulence"), 3)
        self.value_enu = np.zeros(3)
        self._started = False

    def intensities(self, height_m: float) -> tuple[float, float, float, float]:
        """(sigma_horizontal, sigma_vertical [m/s], L_horizontal, L_vertical [m]) at `height_m`."""
        h_ft = min(max(height_m * M_TO_FT, 10.0), 1000.0)  # the low-altitude model's range
        k = 0.177 + 0.000823 * h_ft
        sigma_w = 0.1 * self.w20_mps
        return sigma_w / k**0.4, sigma_w, (h_ft / k**1.2) / M_TO_FT, h_ft / M_TO_FT

    def step(self, height_m: float, airspeed_mps: float) -> np.ndarray:
        s_h, s_w, l_h, l_w = self.intensities(height_m)
        v = max(airspeed_mps, self.MIN_AIRSPEED_MPS)
        n = self._gauss.next()
        sig = (s_h, s_h, s_w)
        if not self._started:  # stationary start
            self.value_enu = np.array([sig[i] * n[i] for i in range(3)])
            self._started = True
            return self.value_enu
        out = self.value_enu
        for i, L in ((0, l_h), (1, l_h), (2, l_w)):
            a = math.exp(-self.dt_s * v / L)
            out[i] = a * out[i] + sig[i] * math.sqrt(1.0 - a * a) * n[i]
        return out


class WindField:
    """The seeded wind of one run: steady part, gusts (both vehicles), and the turbulence level."""

    def __init__(self, cfg: WindConfig, seed: int, dt_s: float):
        self.cfg = cfg
        self.seed = int(seed)
        self.dt_s = float(dt_s)
        self.steady_enu = steady_wind_enu(cfg.speed_mps, rad(cfg.from_deg))
        self.turbulence = cfg.turbulence
        self._gust = (
            GaussMarkovBlock(child_rng(seed, "wind.gust"), 2, cfg.gust_mps, cfg.gust_tau_s, dt_s)
            if cfg.gust_mps > 0.0
            else None
        )
        self._gust_blk = np.empty((0, 2))
        self._j = 0
        self.gust_enu = np.zeros(3)

    @property
    def has_gusts(self) -> bool:
        return self._gust is not None

    def jsbsim_seed(self) -> int:
        """A seed for JSBSim's turbulence generator, derived from the run seed (a 31-bit int)."""
        return int(child_rng(self.seed, "wind.jsbsim").integers(1, 2**31 - 1))

    def next_gust(self) -> np.ndarray:
        """The gust (ENU, m/s; vertical 0) of the next physics tick."""
        if self._gust is None:
            return self.gust_enu
        if self._j >= self._gust_blk.shape[0]:
            self._gust_blk = self._gust.next_block()
            self._j = 0
        g = self._gust_blk[self._j]
        self._j += 1
        self.gust_enu[0], self.gust_enu[1] = g[0], g[1]
        return self.gust_enu

    def turbulence_model(self) -> DrydenLite | None:
        """The helicopter's turbulence (None in calm air)."""
        return None if self.turbulence == "none" else DrydenLite(self.turbulence, self.seed, self.dt_s)


def make_wind(cfg: WindConfig, seed: int, dt_s: float) -> WindField | None:
    """The run's wind field, or None in calm air (then nothing is drawn or set anywhere)."""
    return None if cfg.calm else WindField(cfg, seed, dt_s)


def attach_wind(vehicle, cfg: WindConfig, seed: int) -> None:
    """Give `vehicle` the run's wind (before its reset). Vehicles without `set_wind` fly in calm air."""
    set_wind = getattr(vehicle, "set_wind", None)
    if set_wind is None:
        if not cfg.calm:
            raise ValueError(
                f"vehicle {getattr(vehicle, 'kind', vehicle)!r} cannot fly in wind (no set_wind)"
            )
        return
    set_wind(make_wind(cfg, seed, 1.0 / float(vehicle.physics_hz)))
