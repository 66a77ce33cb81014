"""Wind, gusts and turbulence (issue 14): the `wind:` block, the seeded field, and both vehicles in it.

Calm air must leave every run as it was (nothing drawn, no JSBSim property written); a wind drifts the
helicopter and the fixed wing, flying its pitot, keeps its airspeed; the same seed flies the same air.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ssa_sim.errors import ConfigError
from ssa_sim.frames import rot_enu_from_body
from ssa_sim.sim.experiment import load_experiment
from ssa_sim.state import NavCommand
from ssa_sim.vehicles import make_vehicle
from ssa_sim.world.wind import W20_MPS, DrydenLite, WindConfig, make_wind, steady_wind_enu

ROOT = Path(__file__).resolve().parents[2]
SIMPLE = ROOT / "experiments" / "simple_path.yaml"
DT = 1.0 / 120.0


# ---- the experiment keys ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("wind.speed_mps=-1", "wind.speed_mps"),
        ("wind.turbulence=stormy", "wind.turbulence"),
        ("wind.gust_mps=-0.5", "wind.gust_mps"),
        ("wind.from_deg=720", "wind.from_deg"),
        ("wind.speed_mps=.nan", "wind.speed_mps"),
        ("estimator.inject.attitude_noise_deg=-1", "estimator.inject.attitude_noise_deg"),
        ("estimator.inject.attitude_lag_s=-0.1", "estimator.inject.attitude_lag_s"),
        ("estimator.inject.height_noise_m=-2", "estimator.inject.height_noise_m"),
        ("sensors.ir.contrast_loss=1.5", "sensors.ir.contrast_loss"),
    ],
)
def test_out_of_range_wind_or_injection_names_the_field(override, field):
    with pytest.raises(ConfigError) as e:
        load_experiment(SIMPLE, [override])
    # the value came from the command line, so the error names that --set (issue 30, item 11)
    assert e.value.field == field and e.value.source == f"--set {override}"


@pytest.mark.parametrize("text", ["wind: {speed_mps: -3}", "wind: {turbulence: gale}",
                                  "estimator: {inject: {attitude_bias_deg: 90}}"])  # fmt: skip
def test_cli_one_error_line_exit_2(tmp_path, text):
    exp = tmp_path / "mine.yaml"
    exp.write_text(f"base: {SIMPLE}\n{text}\n", encoding="utf-8")
    p = subprocess.run([sys.executable, "-m", "ssa_sim", "run", str(exp), "--out", str(tmp_path / "o"),
                        "--no-progress"], capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    key = text.split(":")[0]
    assert len(lines) == 1 and lines[0].startswith(f"error: {exp}: ") and key in lines[0]
    assert sorted(x.name for x in tmp_path.iterdir()) == ["mine.yaml"]


def test_defaults_are_calm_and_keys_reach_the_config():
    cfg = load_experiment(SIMPLE)
    assert cfg.wind.calm and not cfg.estimator.inject.active and not cfg.sensors.pitot.enabled
    cfg = load_experiment(
        SIMPLE, ["wind.speed_mps=5", "wind.turbulence=light", "estimator.inject.attitude_bias_deg=2"]
    )
    assert cfg.wind.speed_mps == 5.0 and cfg.wind.turbulence == "light"
    assert cfg.estimator.inject.attitude_bias_deg == 2.0 and cfg.estimator.inject.active


# ---- the field ---------------------------------------------------------------------------------------
def test_calm_air_builds_no_field():
    assert make_wind(WindConfig(), 0, DT) is None
    assert make_wind(WindConfig(from_deg=90), 0, DT) is None  # a direction alone is no wind


def test_steady_wind_blows_from_where_it_is_named():
    assert np.allclose(steady_wind_enu(5.0, math.radians(270.0)), [5.0, 0.0, 0.0])  # westerly -> east
    assert np.allclose(steady_wind_enu(5.0, 0.0), [0.0, -5.0, 0.0])  # northerly -> south


def test_gusts_have_their_std_and_repeat_per_seed():
    def gusts(seed):
        w = make_wind(WindConfig(gust_mps=2.0, gust_tau_s=2.0), seed, DT)
        return np.array([w.next_gust()[:2].copy() for _ in range(120 * 600)])

    a, b, c = gusts(3), gusts(3), gusts(4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a.std(axis=0) == pytest.approx([2.0, 2.0], rel=0.15)


def test_dryden_lite_intensity_follows_mil_f_8785c():
    turb = DrydenLite("moderate", 0, DT)
    s_h, s_w, l_h, l_w = turb.intensities(250.0)
    assert s_w == pytest.approx(0.1 * W20_MPS["moderate"])
    assert s_h > s_w and l_h > l_w == pytest.approx(250.0)
    v = np.array([turb.step(250.0, 12.0).copy() for _ in range(120 * 1200)])
    assert v[:, 2].std() == pytest.approx(s_w, rel=0.2)


# ---- the vehicles in it ------------------------------------------------------------------------------
def _hover_drift(wind_cfg, seconds=20.0):
    h = make_vehicle("helicopter")
    h.set_wind(make_wind(wind_cfg, 0, DT))
    s = h.reset(h.initial_state(np.array([0.0, 0.0, 50.0]), 0.0, 0.0))
    # the target is where it starts, as nav is the truth: the position loop holds it against the wind
    cmd = NavCommand(np.array([0.0, 0.0, 50.0]), 0.0)
    for _ in range(int(seconds * 120)):
        s = h.step(cmd, s, DT)
    return s


def test_helicopter_drifts_then_holds_and_leans_into_the_wind():
    s = _hover_drift(WindConfig(speed_mps=5.0, from_deg=270.0), 40.0)
    # blown east at first, then the velocity loop's wind integral stops the drift
    assert 1.0 < s.position_enu_m[0] < 6.0 and abs(s.position_enu_m[1]) < 1.0
    assert np.linalg.norm(s.velocity_enu_mps) < 0.05
    # thrust tilted west, into the wind, by the angle that balances the drag: atan(drag x wind / g)
    thrust_dir = -rot_enu_from_body(s.roll_rad, s.pitch_rad, s.yaw_rad)[:, 2]
    want = math.atan(0.12 * 5.0 / 9.80665)
    assert math.asin(-thrust_dir[0]) == pytest.approx(want, abs=math.radians(0.2))
    assert s.airspeed_mps == pytest.approx(5.0, abs=0.1)  # still in the air mass's frame: airspeed = wind
    calm = _hover_drift(WindConfig())
    assert np.allclose(calm.position_enu_m, [0.0, 0.0, 50.0], atol=1e-9)


def test_helicopter_turbulence_repeats_per_seed():
    a = _hover_drift(WindConfig(turbulence="severe"), 10.0)
    b = _hover_drift(WindConfig(turbulence="severe"), 10.0)
    assert np.array_equal(a.position_enu_m, b.position_enu_m) and abs(a.position_enu_m[0]) > 0.01


class _Nav:
    """Truth as the autopilot's estimate, with a perfect pitot."""

    def __init__(self, s):
        self.__dict__.update(vars(s))
        self.pitot_airspeed_mps = s.airspeed_mps


def _fw_track(wind_cfg, pitot: bool, seconds=40.0, seed=0):
    fw = make_vehicle("fixed_wing")
    fw.set_wind(make_wind(wind_cfg, seed, DT))
    s = fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 100.0]), math.pi / 2))  # east
    cmd = NavCommand(np.array([20000.0, 0.0, 100.0]), 12.0)
    out = []
    for _ in range(int(seconds * 120)):
        s = fw.step(cmd, _Nav(s) if pitot else s, DT)
        out.append((s.airspeed_mps, float(np.linalg.norm(s.velocity_enu_mps[:2])), s.position_enu_m[2]))
    return fw, np.array(out)


def test_fixed_wing_starts_at_its_airspeed_and_flies_the_pitot_downwind():
    fw, tr = _fw_track(WindConfig(speed_mps=5.0, from_deg=270.0), pitot=True)
    assert tr[0, 0] == pytest.approx(12.0, abs=1e-6)  # the start keeps the trim AIRSPEED
    last = tr[-120 * 10 :]
    assert last[:, 0].mean() == pytest.approx(12.0, abs=0.5)  # airspeed held
    assert last[:, 1].mean() == pytest.approx(17.0, abs=0.8)  # ground speed = airspeed + tailwind
    assert np.abs(last[:, 2] - 100.0).max() < 3.0
    _, ground = _fw_track(WindConfig(speed_mps=5.0, from_deg=270.0), pitot=False)
    assert ground[-120 * 10 :, 0].mean() < 10.0  # on ground speed, the tailwind slows it in the air


def test_fixed_wing_turbulence_is_jsbsims_and_repeats_per_seed():
    w = WindConfig(speed_mps=5.0, from_deg=0.0, turbulence="moderate")
    fw, a = _fw_track(w, pitot=True, seconds=10.0, seed=1)
    total = fw.fdm.total_wind_enu()
    assert (
        abs(total[1] + 5.0) < 5.0 and np.linalg.norm(total - [0.0, -5.0, 0.0]) > 1e-3
    )  # steady + turbulence
    _, b = _fw_track(w, pitot=True, seconds=10.0, seed=1)
    _, c = _fw_track(w, pitot=True, seconds=10.0, seed=2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_fixed_wing_same_seed_again_on_the_same_vehicle():
    fw = make_vehicle("fixed_wing")
    cmd = NavCommand(np.array([0.0, 20000.0, 100.0]), 12.0)
    ends = []
    for _ in range(2):
        fw.set_wind(make_wind(WindConfig(speed_mps=3.0, gust_mps=1.0, turbulence="light"), 5, DT))
        s = fw.reset(fw.trimmed_state(np.array([0.0, 0.0, 100.0]), 0.0))
        for _ in range(600):
            s = fw.step(cmd, s, DT)
        ends.append(s.position_enu_m.copy())
    assert np.array_equal(ends[0], ends[1])


def test_calm_set_wind_leaves_jsbsim_untouched():
    a, b = make_vehicle("fixed_wing"), make_vehicle("fixed_wing")
    a.set_wind(None)
    cmd = NavCommand(np.array([0.0, 20000.0, 100.0]), 12.0)
    ends = []
    for v in (a, b):
        s = v.reset(v.trimmed_state(np.array([0.0, 0.0, 100.0]), 0.0))
        for _ in range(600):
            s = v.step(cmd, s, DT)
        ends.append(s.position_enu_m.copy())
    assert np.array_equal(ends[0], ends[1])
