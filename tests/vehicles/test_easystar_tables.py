"""The aircraft tables' fast lookup must equal numpy's interpolation bit for bit (theta_max feeds events.csv)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ssa_sim.vehicles.easystar_model import Table1D, Table2D, load_aircraft_model

MODEL = load_aircraft_model("aircraft/easystar/easystar.xml")
FLOATS = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)


def _numpy_2d(t: Table2D, r: float, c: float) -> float:
    col = np.array([np.interp(r, t.rows, t.data[:, j]) for j in range(len(t.cols))])
    return float(np.interp(c, t.cols, col))


def test_fast_lookup_is_used_for_the_shipped_tables():
    assert MODEL.thrust._lists is not None and MODEL.cl_alpha._xy is not None


@settings(max_examples=400, deadline=None)
@given(r=FLOATS, c=st.one_of(FLOATS, st.sampled_from([0.0, 0.2, 0.4, 1.0, -0.1, 1.5])))
def test_thrust_table_equals_numpy(r, c):
    assert MODEL.thrust(r, c) == _numpy_2d(MODEL.thrust, r, c)


def test_knots_and_edges_equal_numpy():
    t = MODEL.thrust
    for r in list(t.rows) + [t.rows[0] - 1, t.rows[-1] + 1]:
        for c in list(t.cols) + [t.cols[0] - 0.5, t.cols[-1] + 0.5, 0.5 * (t.cols[0] + t.cols[1])]:
            assert t(float(r), float(c)) == _numpy_2d(t, float(r), float(c))
    a = MODEL.cl_alpha
    for v in list(a.x) + [a.x[0] - 1, a.x[-1] + 1, float("nan")]:
        want = float(np.interp(v, a.x, a.y))
        got = a(float(v))
        assert got == want or (np.isnan(got) and np.isnan(want))


@settings(max_examples=200, deadline=None)
@given(v=FLOATS)
def test_cl_table_equals_numpy(v):
    assert MODEL.cl_alpha(v) == float(np.interp(v, MODEL.cl_alpha.x, MODEL.cl_alpha.y))


def test_unsorted_table_falls_back_to_numpy():
    t = Table1D(np.array([0.0, 2.0, 1.0]), np.array([0.0, 1.0, 2.0]))
    assert t._xy is None and t(0.5) == float(np.interp(0.5, t.x, t.y))
    t2 = Table2D(np.array([1.0, 0.0]), np.array([0.0, 1.0]), np.eye(2))
    assert t2._lists is None and t2(0.5, 0.5) == _numpy_2d(t2, 0.5, 0.5)
