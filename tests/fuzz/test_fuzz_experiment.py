"""Fuzz the experiment boundary (load_experiment): the file, its mission (inline and preset), vehicle
params overrides and command-line `--set` values."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from fuzz_helpers import ROOT, check_boundary, dump_yaml, examples, mutated, raw_texts, wild_values
from hypothesis import given, settings
from hypothesis import strategies as st

from ssa_sim.sim.experiment import load_experiment
from ssa_sim.sim.mission import MISSIONS_DIR

SHIPPED = ["simple_path", "complex_path_fixed_wing", "control_250m_no_state", "park_trees"]
BASES = {n: yaml.safe_load((ROOT / "experiments" / f"{n}.yaml").read_text()) for n in SHIPPED}
WORLD = str(ROOT / "worlds" / "open_field.yaml")
INLINE = {
    "name": "fuzz_inline",
    "world": WORLD,
    "vehicle": {"kind": "helicopter", "params": {"climb_max_mps": 2.0}},
    "seed": 4,
    "cruise_speed_mps": 8.0,
    "duration_s": 30,
    "mission": {
        "waypoints": [
            {"x_m": 0, "y_m": 0, "height_m": 10, "label": "A"},
            {"x_m": 200, "y_m": 10, "leg_height_m": 12},
        ],
        "reach_radius_m": 10,
        "settle": True,
        "settle_tolerance_m": 1,
        "settle_timeout_s": 60,
    },
    "rates": {"camera_hz": 30, "physics_hz": 120},
    "camera": {"width": 160, "height": 120, "hfov_deg": 90, "tilt_deg": 0},
    "ssa": {"tau_b_px": 20, "filter_tau_s": 0.5},
    "crash": {"respawn_margin_m": 5},
    "output": {"plots": False, "trajectory_hz": 10},
}
SOURCES = (str(MISSIONS_DIR),)


def _check(workdir: Path, text: str, overrides: list[str] = ()) -> str:
    f = workdir / "exp.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    return check_boundary("experiment", lambda: load_experiment(f, overrides), f, workdir=workdir,
                          sources=SOURCES)  # fmt: skip


def test_bases_load(tmp_path):
    for doc in [INLINE, *BASES.values()]:
        assert _check(tmp_path, dump_yaml(doc)) == "ok"


@settings(max_examples=examples(250))
@given(doc=mutated(INLINE))
def test_mutated_inline_experiment(tmp_path_factory, doc):
    _check(tmp_path_factory.mktemp("e"), dump_yaml(doc))


@settings(max_examples=examples(250))
@given(data=st.data(), name=st.sampled_from(SHIPPED))
def test_mutated_shipped_experiment(tmp_path_factory, data, name):
    doc = data.draw(mutated(BASES[name]))
    _check(tmp_path_factory.mktemp("e"), dump_yaml(doc))


@settings(max_examples=examples(50))
@given(text=raw_texts())
def test_broken_experiment_file(tmp_path_factory, text):
    _check(tmp_path_factory.mktemp("e"), text)


# --set KEY=VALUE: keys from the experiment's real dotted paths (and near misses), values as typed.
SET_KEYS = [
    "seed",
    "duration_s",
    "cruise_speed_mps",
    "condition",
    "sky",
    "segmenter",
    "vehicle",
    "mission",
    "mission.reach_radius_m",
    "mission.waypoints",
    "mission.all_heights_m",
    "rates.camera_hz",
    "rates.physics_hz",
    "camera.hfov_deg",
    "camera.width",
    "ssa.tau_b_px",
    "ssa.tau_all_px",
    "ssa.filter_tau_s",
    "ssa.n_bins",
    "ssa.clearance_m",
    "sensors.gps.noise_std_horizontal_m",
    "sensors.imu.gyro_noise_std_rad_s",
    "sensors.gps.rate_hz",
    "estimator.kind",
    "start.speed_mps",
    "start.position_enu_m",
    "vehicle.params.climb_max_mps",
    "crash.respawn_margin_m",
    "output.trajectory_hz",
    "avoidance_after_s",
    "name",
    "world",
    "ssa",
    "ssa.tau_b_px.x",
    "nope",
    "ssa.nope",
    "",
    ".",
    "seed.",
    "..x",
    "sensors.gps.bias_std_vertical_m",
    # issue 14: wind and estimate injection (ranges in ssa_sim.world.wind / ssa_sim.estimation.inject)
    "wind.speed_mps",
    "wind.from_deg",
    "wind.gust_mps",
    "wind.turbulence",
    "wind",
    "estimator.inject.attitude_bias_deg",
    "estimator.inject.attitude_noise_deg",
    "estimator.inject.attitude_lag_s",
    "estimator.inject.height_bias_m",
    "estimator.inject.height_noise_m",
    "sensors.ir.contrast_loss",
    "sensors.pitot.enabled",
]
SET_VALUES = st.one_of(
    st.sampled_from(
        [
            "-1",
            "0",
            "7",
            "1e308",
            "-1e308",
            ".inf",
            ".nan",
            "null",
            "[]",
            "{}",
            "[1, 2",
            "yes",
            "bf_tree",
            "no_state",
            "2**70",
            "99999999999999999999999",
            "'10'",
            "0x10",
            "1_000",
            "{a: 1}",
            "worlds/park.yaml",
            "/nonexistent.yaml",
            "simple",
            "complex",
            "light",
            "severe",
            "stormy",
            "c",
            ": :",
        ]
    ),
    wild_values(0).map(
        lambda v: yaml.safe_dump(v, default_flow_style=True).strip().removesuffix("...").strip()
    ),
)


@settings(max_examples=examples(300))
@given(
    pairs=st.lists(st.tuples(st.sampled_from(SET_KEYS), SET_VALUES), min_size=1, max_size=3),
    sep=st.sampled_from(["=", "=", "=", " = ", ":", ""]),
)
def test_set_overrides(tmp_path_factory, pairs, sep):
    d = tmp_path_factory.mktemp("e")
    f = d / "exp.yaml"
    f.write_text(dump_yaml(INLINE), encoding="utf-8")
    overrides = [f"{k}{sep}{v}" for k, v in pairs]
    check_boundary("--set", lambda: load_experiment(f, overrides), f, workdir=d,
                   sources=(*SOURCES, "--set"))  # fmt: skip


# ---- a cheap subset runs: numeric fields scaled around their values, then 0.2 s of flight ------------
RUN_FIXED = ["duration_s=0.2", f"world={WORLD}", "segmenter=ground_truth", "output.plots=false"]


def numeric_paths(doc, prefix=()):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from numeric_paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from numeric_paths(v, (*prefix, i))
    elif isinstance(doc, (int, float)) and not isinstance(doc, bool):
        yield prefix


KNOWN_BAD_ROOTS = ("duration_s",)  # pinned short by RUN_FIXED
RUN_PATHS = [p for p in numeric_paths(INLINE) if p[0] not in KNOWN_BAD_ROOTS]


@st.composite
def numeric_mutations(draw):
    import copy

    from fuzz_helpers import scaled_number

    doc = copy.deepcopy(INLINE)
    for _ in range(draw(st.integers(1, 2))):
        path = draw(st.sampled_from(RUN_PATHS))
        node = doc
        for p in path[:-1]:
            node = node[p]
        node[path[-1]] = draw(scaled_number(node[path[-1]]))
    return doc


def run_cheaply(f: Path, out: Path) -> None:
    from ssa_sim.sim.run import run_experiment

    cfg = load_experiment(f, RUN_FIXED)
    run_experiment(cfg, out, progress=False)


@settings(max_examples=examples(40))
@given(doc=numeric_mutations())
def test_loaded_experiments_run(tmp_path_factory, doc):
    d = tmp_path_factory.mktemp("r")
    f = d / "exp.yaml"
    f.write_text(dump_yaml(doc), encoding="utf-8")
    out = d / "out"
    res = check_boundary_run(d, f, out)
    if res == "ok":
        assert (out / "summary.json").is_file()


def check_boundary_run(d: Path, f: Path, out: Path) -> str:
    from fuzz_helpers import COUNTS, listing

    from ssa_sim.errors import InputError

    before = listing(d)
    try:
        run_cheaply(f, out)
        outcome = "ok"
    except InputError as exc:
        assert exc.source == str(f) and exc.field and "\n" not in exc.one_line(), exc.one_line()
        assert listing(d) == before, "files written on rejection"
        outcome = "rejected"
    c = COUNTS.setdefault("experiment (runs)", {"ok": 0, "rejected": 0})
    c[outcome] += 1
    return outcome


# Issue #16's named inputs (and the physics rate) give one line naming the file and the field; the
# physics rate may be reported on the camera rate it must be a multiple of.
ISSUE16 = ["seed=-1", "cruise_speed_mps=1e308", "rates.camera_hz=7", "rates.physics_hz=1"]


@pytest.mark.parametrize("override", ISSUE16)
def test_issue16_named_inputs(tmp_path, override):
    f = tmp_path / "exp.yaml"
    f.write_text(dump_yaml(INLINE), encoding="utf-8")
    from ssa_sim.errors import InputError
    from ssa_sim.sim.run import run_experiment

    with pytest.raises(InputError) as info:
        cfg = load_experiment(f, [override, *RUN_FIXED])
        run_experiment(cfg, tmp_path / "out", progress=False)
    key = override.split("=")[0]
    # a field the --set gave is blamed on that --set (issue 30, item 11); a rate that clashes with it
    # (camera_hz against a --set physics_hz) stays the file's
    blamed = f"--set {override}" if info.value.field == key else str(f)
    assert info.value.source == blamed, info.value.one_line()
    assert info.value.field == key or (key.startswith("rates.") and info.value.field.startswith("rates.")), (
        info.value.one_line()
    )
    assert not (tmp_path / "out").exists() and [p.name for p in tmp_path.iterdir()] == ["exp.yaml"]


@pytest.mark.parametrize("key", ["world", "base"])
@pytest.mark.parametrize("value", ["a" * 300, "x\x00y"])
def test_unusable_world_or_base_path(tmp_path, key, value):
    f = tmp_path / "exp.yaml"
    f.write_text(dump_yaml({**INLINE, key: value}), encoding="utf-8")
    from ssa_sim.errors import InputError

    with pytest.raises(InputError) as info:
        load_experiment(f)
    assert info.value.source == str(f) and info.value.field == key
