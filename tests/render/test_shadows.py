"""Baked sun shadows fall on the side away from the sun, with the sky-light ratio."""

import numpy as np
import pytest

from ssa_sim.render.geometry import build_geometry
from ssa_sim.render.shadows import bake_shadows, shadow_factor
from ssa_sim.render.sky_presets import get_preset
from ssa_sim.world import World
from ssa_sim.world.schema import WorldSpec


def _texel(region, size, x, y):
    x0, y0, x1, y1 = region
    return int((y1 - y) / (y1 - y0) * size), int((x - x0) / (x1 - x0) * size)


def test_shadow_falls_away_from_the_sun():
    w = World.from_spec(
        WorldSpec.model_validate(
            {
                "name": "s",
                "ground": {"texture": "none"},
                "boxes": [{"name": "tower", "x": 0, "y": 0, "w": 10, "d": 10, "height": 60}],
            }
        )
    )
    g = build_geometry(w)
    p = get_preset("clear")
    sun = p.sun_dir_enu
    f = shadow_factor(sun, p.sun_light, p.sky_light)
    assert 0.4 < f < 0.9
    m = bake_shadows(g.ground_map, g.ground_region, w, sun, f)
    away = -sun[:2] / np.linalg.norm(sun[:2])  # shadows point away from the sun
    s = m.shape[0]
    shade = _texel(g.ground_region, s, *(away * 40))
    lit = _texel(g.ground_region, s, *(-away * 40))
    ratio = m[shade].astype(float).mean() / g.ground_map[shade].astype(float).mean()
    assert ratio == pytest.approx(f, abs=0.03)
    assert np.array_equal(m[lit], g.ground_map[lit])
    # overcast: no visible shadows
    q = get_preset("overcast")
    assert shadow_factor(q.sun_dir_enu, q.sun_light, q.sky_light) > 0.9
