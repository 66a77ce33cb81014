"""Bad vehicle parameter files: one ConfigError naming the file and the field; exit 2 via the CLI."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from ssa_sim.cli import main
from ssa_sim.errors import ConfigError
from ssa_sim.vehicles import make_vehicle, vehicle_from_file
from ssa_sim.vehicles.registry import AIRCRAFT_DIR, VEHICLES, load_vehicle_params

DEFAULT_FILES = {kind: spec.default_file for kind, spec in VEHICLES.items()}


def write_yaml(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def fw_data() -> dict:
    return yaml.safe_load(DEFAULT_FILES["fixed_wing"].read_text(encoding="utf-8"))


def copy_aircraft(tmp_path: Path, edit=None) -> Path:
    """A copy of the shipped aircraft folder (params.yaml + easystar.xml), optionally edited XML."""
    d = tmp_path / "easystar"
    shutil.copytree(AIRCRAFT_DIR / "easystar", d)
    if edit is not None:
        xml = d / "easystar.xml"
        xml.write_text(edit(xml.read_text(encoding="utf-8")), encoding="utf-8")
    return d / "params.yaml"


def test_shipped_files_parse():
    assert load_vehicle_params(DEFAULT_FILES["fixed_wing"]).vehicle == "fixed_wing"
    assert load_vehicle_params(DEFAULT_FILES["helicopter"]).vehicle == "helicopter"


def test_unknown_vehicle_kind():
    with pytest.raises(ConfigError, match="unknown vehicle 'blimp'") as e:
        make_vehicle("blimp")
    assert e.value.field == "vehicle.kind"


def test_unknown_vehicle_in_file(tmp_path):
    p = write_yaml(tmp_path / "v.yaml", {"vehicle": "blimp"})
    with pytest.raises(ConfigError) as e:
        vehicle_from_file(p)
    assert e.value.source == str(p) and e.value.field == "vehicle"
    assert "known: fixed_wing, helicopter" in str(e.value)


def test_missing_aircraft_xml(tmp_path):
    params = copy_aircraft(tmp_path)
    (params.parent / "easystar.xml").unlink()
    with pytest.raises(ConfigError) as e:
        make_vehicle("fixed_wing", params=params)
    assert e.value.source == str(params) and e.value.field == "aircraft_xml"
    assert "not found" in e.value.message


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        (
            '<emptywt unit="KG"> 0.70 </emptywt>',
            '<emptywt unit="KG"> -0.70 </emptywt>',
            "mass_balance.emptywt",
        ),
        ('<iyy unit="SLUG*FT2"> 0.038 </iyy>', '<iyy unit="SLUG*FT2"> 0 </iyy>', "mass_balance.iyy"),
        ('<wingarea unit="M2"> 0.26 </wingarea>', '<wingarea unit="M2"> abc </wingarea>', "metrics.wingarea"),
        ('<emptywt unit="KG">', '<emptywt unit="STONE">', "mass_balance.emptywt"),
    ],
)
def test_non_physical_aircraft_file(tmp_path, old, new, field):
    params = copy_aircraft(tmp_path, lambda s: s.replace(old, new))
    with pytest.raises(ConfigError) as e:
        make_vehicle("fixed_wing", params=params)
    assert e.value.source.endswith("easystar.xml") and e.value.field == field


def test_broken_aircraft_xml(tmp_path):
    params = copy_aircraft(tmp_path, lambda s: s.replace("</metrics>", "", 1))
    with pytest.raises(ConfigError, match="invalid XML") as e:
        make_vehicle("fixed_wing", params=params)
    assert e.value.field.startswith("line ")


@pytest.mark.parametrize(
    ("kind", "override", "field"),
    [
        ("helicopter", {"climb_max_mps": -1.0}, "climb_max_mps"),
        ("helicopter", {"descent_max_mps": 0.0}, "descent_max_mps"),
        ("helicopter", {"tilt_max_rad": 2.0}, "tilt_max_rad"),
        ("helicopter", {"arrive_radius_m": 0.0}, "arrive_radius_m"),
        ("helicopter", {"physics_hz": -120}, "physics_hz"),
        ("helicopter", {"yaw_rate_max_radps": -0.1}, "yaw_rate_max_radps"),
        ("helicopter", {"rotor_count": 4}, "rotor_count"),
        ("fixed_wing", {"autopilot": {"lateral": {"bank_max_rad": -0.3}}}, "autopilot.lateral.bank_max_rad"),
        (
            "fixed_wing",
            {"autopilot": {"altitude": {"climb_max_mps": -2}}},
            "autopilot.altitude.climb_max_mps",
        ),
        ("fixed_wing", {"physics_hz": 0}, "physics_hz"),
        ("fixed_wing", {"autopilot": {"stall": {"v_min_mps": 13.0}}}, "autopilot.stall.v_min_mps"),
    ],
)
def test_bad_values_name_the_field(tmp_path, kind, override, field):
    data = yaml.safe_load(DEFAULT_FILES[kind].read_text(encoding="utf-8"))
    from ssa_sim.config import deep_merge

    target = tmp_path / ("easystar/params.yaml" if kind == "fixed_wing" else "helicopter.yaml")
    if kind == "fixed_wing":
        copy_aircraft(tmp_path)
    target.parent.mkdir(exist_ok=True)
    p = write_yaml(target, deep_merge(data, override))
    with pytest.raises(ConfigError) as e:
        make_vehicle(kind, params=p)
    assert e.value.source == str(p)
    assert e.value.field == field
    # The same override given as a dict (an experiment's vehicle.params) names the field too.
    with pytest.raises(ConfigError) as e2:
        make_vehicle(kind, params=override)
    assert e2.value.field == field


def test_file_of_the_other_kind(tmp_path):
    with pytest.raises(ConfigError, match="expected 'fixed_wing'"):
        make_vehicle("fixed_wing", params=DEFAULT_FILES["helicopter"])


def test_overrides_apply():
    h = make_vehicle("helicopter", params={"climb_max_mps": 1.0})
    assert h.params.climb_max_mps == 1.0 and h.params.descent_max_mps == 1.5


def test_cli_bad_params_exit_2_one_line(tmp_path, capsys):
    p = write_yaml(tmp_path / "h.yaml", {"vehicle": "helicopter", "attitude_tau_s": -0.1})
    rc = main(["bench", "dynamics", "--heli-params", str(p), "--seconds", "0.1", "--repeats", "1"])
    out, err = capsys.readouterr()
    assert rc == 2
    assert out == ""  # nothing printed before the error
    lines = err.strip().splitlines()
    assert len(lines) == 1 and re.match(rf"error: {re.escape(str(p))}: attitude_tau_s: ", lines[0])


def test_cli_bench_dynamics_prints_figures(capsys):
    rc = main(["bench", "dynamics", "--seconds", "2", "--repeats", "1"])
    out = capsys.readouterr().out.strip().splitlines()
    assert rc == 0
    assert out[-2].startswith("helicopter_steps_per_s ") and float(out[-2].split()[1]) > 0
    assert out[-1].startswith("jsbsim_steps_per_s ") and float(out[-1].split()[1]) > 0
