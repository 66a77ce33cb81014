"""Render geometry of a world (ssa_sim.render.geometry): seeded, small, exportable."""

from pathlib import Path

import numpy as np

from ssa_sim.render.geometry import build_geometry, render_mesh
from ssa_sim.world import load_world

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


def test_render_geometry_is_deterministic_and_small():
    campus = load_world(WORLDS / "tudelft_campus.yaml")
    g1, g2 = build_geometry(campus), build_geometry(campus)
    for k in g1.batches:
        assert np.array_equal(g1.batches[k].positions, g2.batches[k].positions)
        assert np.array_equal(g1.batches[k].albedo, g2.batches[k].albedo)
    assert np.array_equal(g1.ground_map, g2.ground_map)
    assert g1.n_triangles < 12000  # llvmpipe's budget for >= 300 frames/s
    mesh = render_mesh(campus)
    assert len(mesh.faces) == g1.n_triangles and mesh.visual.vertex_colors.shape[1] == 4
