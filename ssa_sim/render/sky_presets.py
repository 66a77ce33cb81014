"""Sky presets: the look of each sky (colours, sun, clouds, haze, texture) and the `random` draw.

The compositing that turns a preset into pixels is ssa_sim.render.sky (SkyModel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ssa_sim.errors import InputError
from ssa_sim.rng import child_rng


@dataclass(frozen=True)
class SkyPreset:
    name: str
    zenith: tuple[float, float, float]  # sRGB 0..1
    horizon: tuple[float, float, float]
    horizon_power: float = 4.0  # larger = the bright horizon band is narrower
    sun_azimuth_deg: float = 200.0  # compass (from north, clockwise)
    sun_elevation_deg: float = 45.0
    sun_disc_deg: float = 1.2  # apparent radius incl. bloom (the real disc is 0.27 deg; a camera blooms)
    glow: tuple[float, float, float] = (1.0, 0.95, 0.85)
    glow_near: float = 0.35  # tight glow around the sun
    glow_wide: float = 0.12  # broad forward scattering
    cloud_cover: float = 0.0  # fraction of the cloud layer covered
    cloud_soft: float = 0.12  # width of the cloud edge (in coverage units)
    cloud_bright: tuple[float, float, float] = (0.97, 0.97, 0.98)
    cloud_dark: tuple[float, float, float] = (0.62, 0.65, 0.72)
    cloud_height_m: float = 1500.0
    cloud_scale_m: float = 3000.0  # one texture tile on the cloud layer
    visibility_m: float = 20000.0  # haze: contrast falls to ~5 % at this range
    sun_light: float = 0.6  # baked lighting of the geometry
    sky_light: float = 0.7
    sun_tint: tuple[float, float, float] = (1.0, 0.97, 0.92)
    sky_tint: tuple[float, float, float] = (0.92, 0.96, 1.05)
    vignette: float = 0.08
    # added for flight-footage variety (issue 12); the defaults leave the first four presets unchanged
    haze_scale_height_m: float = 0.0  # > 0: haze density falls as exp(-z / H) (range AND height); 0: uniform
    cloud_fade_start: float = 0.02  # clouds fade in from this sin(elevation) ...
    cloud_fade_width: float = 0.1  # ... over this width (small: clouds reach down to the horizon)
    glare: float = 0.0  # lens bloom around the sun, over sky AND geometry (fraction of white)
    veil: float = 0.0  # veiling glare over the whole frame when the sun is near the optical axis
    # fine sky texture (issue 12): thin cloud, cirrus and haze structure down to the pixel scale, which the
    # cloud layer's pre-blurred levels cannot carry; a relative brightness modulation of sky pixels
    texture: float = 0.0  # std of the modulation over clear sky (0: off, the first presets' look)
    texture_cloud: float = 0.0  # added in proportion to the cloud cover of the pixel
    texture_fade: float = 0.15  # sin(elevation) over which the texture fades in above the horizon
    texture_patches: float = 1.0  # fraction of the sky with texture (patches of ~1/4 tile; 1: everywhere)

    @property
    def sun_dir_enu(self) -> np.ndarray:
        az, el = math.radians(self.sun_azimuth_deg), math.radians(self.sun_elevation_deg)
        return np.array([math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)])


#: the fine sky texture of the flight-footage skies (chosen on horizon_uav/train, docs/rendering.md)
_FLIGHT_TEXTURE = dict(texture=0.01, texture_cloud=0.1, texture_patches=0.75)

PRESETS: dict[str, SkyPreset] = {
    "clear": SkyPreset("clear", zenith=(0.24, 0.43, 0.76), horizon=(0.74, 0.82, 0.92)),
    "scattered": SkyPreset(
        "scattered",
        zenith=(0.28, 0.48, 0.80),
        horizon=(0.78, 0.84, 0.92),
        sun_azimuth_deg=140.0,
        sun_elevation_deg=38.0,
        cloud_cover=0.42,
        cloud_bright=(1.0, 1.0, 1.0),
        cloud_dark=(0.84, 0.86, 0.92),
        visibility_m=16000.0,
        sun_light=0.55,
        sky_light=0.72,
    ),
    "overcast": SkyPreset(
        "overcast",
        zenith=(0.96, 0.965, 0.975),
        horizon=(0.985, 0.985, 0.99),
        horizon_power=1.5,
        sun_elevation_deg=50.0,
        sun_disc_deg=0.0,
        glow_near=0.04,
        glow_wide=0.05,
        cloud_cover=1.0,
        cloud_soft=0.6,
        cloud_bright=(1.0, 1.0, 1.0),
        cloud_dark=(0.88, 0.885, 0.90),
        cloud_scale_m=5000.0,
        visibility_m=7000.0,
        sun_light=0.1,
        sky_light=1.0,
        sun_tint=(1, 1, 1),
        sky_tint=(1, 1, 1.02),
    ),
    "low_sun": SkyPreset(
        "low_sun",
        zenith=(0.44, 0.58, 0.82),
        horizon=(0.97, 0.90, 0.80),
        horizon_power=4.0,
        sun_azimuth_deg=250.0,
        sun_elevation_deg=7.0,
        sun_disc_deg=1.6,
        glow=(1.0, 0.80, 0.55),
        glow_near=0.6,
        glow_wide=0.35,
        cloud_cover=0.18,
        cloud_bright=(1.0, 0.92, 0.84),
        cloud_dark=(0.74, 0.68, 0.72),
        visibility_m=4500.0,
        sun_light=0.75,
        sky_light=0.5,
        sun_tint=(1.0, 0.80, 0.58),
        sky_tint=(0.85, 0.92, 1.08),
    ),
    # ---- flight-footage skies (issue 12) ----
    "hazy": SkyPreset(  # pale, milky summer haze: the horizon melts into a near-white sky
        "hazy",
        zenith=(0.68, 0.73, 0.84),
        horizon=(0.93, 0.93, 0.93),
        horizon_power=1.6,
        sun_azimuth_deg=160.0,
        sun_elevation_deg=40.0,
        glow_near=0.25,
        glow_wide=0.18,
        cloud_cover=0.12,
        cloud_bright=(1.0, 1.0, 1.0),
        cloud_dark=(0.86, 0.86, 0.90),
        visibility_m=6000.0,
        haze_scale_height_m=800.0,
        sun_light=0.5,
        sky_light=0.8,
        sky_tint=(0.97, 0.98, 1.02),
        **_FLIGHT_TEXTURE,
    ),
    "grey_overcast": SkyPreset(  # uniform mid-grey deck, flat light
        "grey_overcast",
        zenith=(0.72, 0.73, 0.76),
        horizon=(0.82, 0.83, 0.85),
        horizon_power=1.2,
        sun_disc_deg=0.0,
        glow_near=0.0,
        glow_wide=0.03,
        cloud_cover=1.0,
        cloud_soft=0.7,
        cloud_bright=(0.84, 0.85, 0.87),
        cloud_dark=(0.66, 0.67, 0.70),
        cloud_height_m=900.0,
        cloud_scale_m=4000.0,
        cloud_fade_start=0.0,
        cloud_fade_width=0.05,
        visibility_m=5000.0,
        haze_scale_height_m=1000.0,
        sun_light=0.05,
        sky_light=0.85,
        sun_tint=(1, 1, 1),
        sky_tint=(1, 1, 1.02),
        **_FLIGHT_TEXTURE,
    ),
    "dark_overcast": SkyPreset(  # low, dark rain clouds
        "dark_overcast",
        zenith=(0.42, 0.44, 0.48),
        horizon=(0.60, 0.61, 0.64),
        horizon_power=1.2,
        sun_disc_deg=0.0,
        glow_near=0.0,
        glow_wide=0.02,
        cloud_cover=1.0,
        cloud_soft=0.5,
        cloud_bright=(0.58, 0.59, 0.62),
        cloud_dark=(0.36, 0.37, 0.40),
        cloud_height_m=600.0,
        cloud_scale_m=3000.0,
        cloud_fade_start=0.0,
        cloud_fade_width=0.04,
        visibility_m=4000.0,
        haze_scale_height_m=600.0,
        sun_light=0.0,
        sky_light=0.55,
        sun_tint=(1, 1, 1),
        sky_tint=(0.98, 1, 1.03),
        **_FLIGHT_TEXTURE,
    ),
    "dusk": SkyPreset(  # sun just above the horizon behind haze: orange band, dark zenith, dim ground
        "dusk",
        zenith=(0.20, 0.26, 0.42),
        horizon=(0.92, 0.62, 0.40),
        horizon_power=6.0,
        sun_azimuth_deg=290.0,
        sun_elevation_deg=3.0,
        sun_disc_deg=1.4,
        glow=(1.0, 0.62, 0.35),
        glow_near=0.55,
        glow_wide=0.45,
        cloud_cover=0.25,
        cloud_bright=(0.95, 0.66, 0.55),
        cloud_dark=(0.42, 0.36, 0.45),
        visibility_m=5000.0,
        haze_scale_height_m=500.0,
        sun_light=0.35,
        sky_light=0.30,
        sun_tint=(1.0, 0.62, 0.38),
        sky_tint=(0.80, 0.85, 1.05),
        glare=0.10,
        veil=0.05,
        **_FLIGHT_TEXTURE,
    ),
    "sun_glare": SkyPreset(  # sun low in front: a bright bloom over sky and buildings, veiling glare
        "sun_glare",
        zenith=(0.38, 0.52, 0.78),
        horizon=(0.92, 0.90, 0.86),
        horizon_power=3.0,
        sun_azimuth_deg=90.0,
        sun_elevation_deg=14.0,
        sun_disc_deg=2.0,
        glow=(1.0, 0.93, 0.80),
        glow_near=0.8,
        glow_wide=0.4,
        cloud_cover=0.2,
        visibility_m=8000.0,
        haze_scale_height_m=800.0,
        sun_light=0.7,
        sky_light=0.55,
        sun_tint=(1.0, 0.90, 0.78),
        glare=0.35,
        veil=0.12,
        **_FLIGHT_TEXTURE,
    ),
    "fog_1km": SkyPreset(  # radiation fog: grey-white sky, ground gone within a kilometre
        "fog_1km",
        zenith=(0.80, 0.81, 0.82),
        horizon=(0.86, 0.86, 0.86),
        horizon_power=1.0,
        sun_disc_deg=0.0,
        glow_near=0.05,
        glow_wide=0.08,
        visibility_m=1000.0,
        haze_scale_height_m=300.0,
        sun_light=0.08,
        sky_light=0.85,
        sun_tint=(1, 1, 1),
        sky_tint=(1, 1, 1),
        **_FLIGHT_TEXTURE,
    ),
    "fog_3km": SkyPreset(  # mist / thick haze, 3 km
        "fog_3km",
        zenith=(0.70, 0.74, 0.80),
        horizon=(0.86, 0.87, 0.88),
        horizon_power=1.5,
        sun_elevation_deg=30.0,
        sun_disc_deg=0.8,
        glow_near=0.15,
        glow_wide=0.15,
        cloud_cover=0.3,
        cloud_soft=0.5,
        visibility_m=3000.0,
        haze_scale_height_m=400.0,
        sun_light=0.3,
        sky_light=0.8,
        sky_tint=(1, 1, 1.02),
        **_FLIGHT_TEXTURE,
    ),
    "low_clouds": SkyPreset(  # broken cumulus on a low layer, reaching down to the horizon
        "low_clouds",
        zenith=(0.52, 0.62, 0.80),
        horizon=(0.88, 0.89, 0.91),
        horizon_power=2.0,
        sun_azimuth_deg=120.0,
        sun_elevation_deg=35.0,
        cloud_cover=0.62,
        cloud_soft=0.18,
        cloud_bright=(1.0, 1.0, 1.0),
        cloud_dark=(0.70, 0.72, 0.78),
        cloud_height_m=700.0,
        cloud_scale_m=2500.0,
        cloud_fade_start=0.0,
        cloud_fade_width=0.015,
        visibility_m=10000.0,
        haze_scale_height_m=1000.0,
        sun_light=0.5,
        sky_light=0.75,
        **_FLIGHT_TEXTURE,
    ),
}

#: the presets `sky: random` draws from and their weights: every preset can occur, in proportions chosen
#: on horizon_uav/train (flight footage is mostly pale, hazy or grey; deep-blue and dusk skies are rarer)
RANDOM_WEIGHTS: dict[str, float] = {
    "clear": 0.5,
    "scattered": 0.5,
    "overcast": 1.5,
    "low_sun": 1.0,
    "hazy": 3.0,
    "grey_overcast": 1.5,
    "dark_overcast": 1.0,
    "dusk": 0.5,
    "sun_glare": 1.0,
    "fog_1km": 0.5,
    "fog_3km": 2.0,
    "low_clouds": 1.0,
}
RANDOM_POOL: tuple[str, ...] = tuple(RANDOM_WEIGHTS)


def get_preset(name: str) -> SkyPreset:
    if name not in PRESETS:
        raise InputError(
            "--sky", None, f"unknown sky preset {name!r} (choose from {', '.join(PRESETS)}, or random)"
        )
    return PRESETS[name]


def resolve_sky(name: str, seed: int) -> str:
    """A concrete preset name: "random" -> one of RANDOM_POOL drawn from `seed`; a known name -> itself."""
    if name == "random":
        rng = child_rng(int(seed), "render.sky.random")
        w = np.array([RANDOM_WEIGHTS[k] for k in RANDOM_POOL])
        return RANDOM_POOL[int(rng.choice(len(RANDOM_POOL), p=w / w.sum()))]
    get_preset(name)
    return name


def with_overrides(preset: SkyPreset, **kw) -> SkyPreset:
    return replace(preset, **kw)
