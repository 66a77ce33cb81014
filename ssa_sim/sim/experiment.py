"""Experiment configuration: one YAML file describes one simulation run.

`load_experiment(path, overrides)` reads the file, applies command-line overrides ("dotted.key=value",
values parsed as YAML), fills in the mission preset and validates everything once, here at the
boundary. The result is a frozen `ExperimentConfig`; `experiment_to_dict` gives its resolved,
YAML/JSON-safe form (what `run` writes as config.yaml) and `config_hash` a stable hash of it.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import Field, PrivateAttr, field_validator, model_serializer

from ssa_sim.config import DATA_ROOT, StrictModel, parse_model, shipped_path
from ssa_sim.errors import ConfigError
from ssa_sim.estimation.config import EstimatorConfig
from ssa_sim.policies.config import SsaConfig
from ssa_sim.policies.registry import check_policy_fit, policy_class
from ssa_sim.rates import ticks_per
from ssa_sim.render.camera import CameraModel
from ssa_sim.render.camera_effects_config import CameraEffectsConfig
from ssa_sim.sensors import SensorsConfig
from ssa_sim.sensors.infrared import SkyPreset
from ssa_sim.sim.bases import is_file, read_with_bases
from ssa_sim.sim.mission import MissionConfig, resolve_mission_data
from ssa_sim.sim.overrides import SHORTHANDS, apply_overrides, blame_overrides
from ssa_sim.sim.presets import apply_defaults
from ssa_sim.vehicles.registry import VEHICLES, load_vehicle_params, vehicle_spec
from ssa_sim.vision.registry import SegmenterConfig, check_segmenter
from ssa_sim.world.wind import WindConfig

MAX_SEED = 2**32 - 1  # numpy's SeedSequence takes any non-negative int; a 32-bit range is plenty
MAX_SPEED_MPS = 100.0  # small UAVs: well above any of them, far below what diverges the dynamics
MAX_DURATION_S = 1e6  # eleven simulated days


class CameraConfig(StrictModel):
    """The onboard camera (see ssa_sim.render.camera.CameraModel); angles in degrees for readability."""

    width: int = Field(160, ge=8, le=4096)
    height: int = Field(120, ge=8, le=4096)
    hfov_deg: float = Field(90.0, gt=0.0, lt=180.0)
    tilt_deg: float = Field(0.0, ge=-90.0, le=90.0)
    offset_body_m: tuple[float, float, float] = (0.15, 0.0, 0.0)
    # The SSA side believes the camera is mounted untilted: with no state it then counts the top half of
    # the image, whatever the mount (the BlackFin of section 5.1). False: it knows tilt_deg.
    ssa_assumes_untilted: bool = False
    # The camera after rendering (ssa_sim.render.camera_effects): `ideal` (the renderer's frame, the paper
    # table), `uav_cmos`, `analog_link`, or a mapping with per-effect overrides.
    effects: CameraEffectsConfig = CameraEffectsConfig()

    @field_validator("effects", mode="before")
    @classmethod
    def _effects_shorthand(cls, v: Any) -> Any:
        return {"preset": v} if isinstance(v, str) else v

    def model(self) -> CameraModel:
        return CameraModel(
            width=self.width,
            height=self.height,
            hfov_rad=math.radians(self.hfov_deg),
            tilt_rad=math.radians(self.tilt_deg),
            offset_body_m=self.offset_body_m,
        )

    def ssa_model(self) -> CameraModel:
        """The camera as the SSA perception knows it (tilt dropped with ssa_assumes_untilted)."""
        cam = self.model()
        if self.ssa_assumes_untilted and cam.tilt_rad != 0.0:
            return CameraModel(cam.width, cam.height, cam.hfov_rad, 0.0, cam.offset_body_m)
        return cam


class RatesConfig(StrictModel):
    """Loop rates. physics_hz None = the vehicle's own rate; camera_hz must divide it."""

    physics_hz: float | None = Field(None, gt=0.0, le=10000.0)
    camera_hz: float = Field(30.0, gt=0.0, le=1000.0)


class StartConfig(StrictModel):
    """Initial state; None = at the mission's first waypoint, at its start height, facing the next one."""

    position_enu_m: tuple[float, float, float] | None = None
    yaw_rad: float | None = None
    speed_mps: float | None = Field(None, ge=0.0, le=MAX_SPEED_MPS)


class VehicleConfig(StrictModel):
    """Which vehicle (a kind of ssa_sim.vehicles.registry.VEHICLES) and its parameter overrides.

    `parsed_params()` is the kind's parameter file with the overrides, parsed once (at load)."""

    kind: str
    params: dict[str, Any] | None = None
    _parsed: Any = PrivateAttr(None)

    def parsed_params(self, source: str | Path | None = None):
        """The vehicle's parameters (its shipped file + `params`), parsed on the first call and kept; a
        bad override is a ConfigError naming `vehicle.params.<field>` in `source`."""
        if self._parsed is None:
            try:
                self._parsed = load_vehicle_params(
                    VEHICLES[self.kind].default_file, overrides=self.params or None, kind=self.kind
                )
            except ConfigError as exc:
                field = f"vehicle.params.{exc.field}" if exc.field else "vehicle.params"
                raise ConfigError(source or "experiment", field, exc.message) from None
        return self._parsed

    @field_validator("kind")
    @classmethod
    def _registered(cls, v: str) -> str:
        if v not in VEHICLES:
            raise ValueError(f"unknown vehicle {v!r} (known: {', '.join(sorted(VEHICLES))})")
        return v


class StopConfig(StrictModel):
    on_complete: bool = True  # stop when the last waypoint is reached
    max_height_m: float = Field(2000.0, gt=0.0, le=20000.0)  # runaway climbs end the run (logged)


class CrashConfig(StrictModel):
    """On a crash: record it; then stop, or put the vehicle `respawn_margin_m` above the obstacle."""

    stop_on_crash: bool = False
    respawn_margin_m: float = Field(5.0, ge=0.0, le=1000.0)
    # The respawn height clears the highest obstacle within this radius of the crash, not only the one
    # under the vehicle: a respawn beside a taller neighbour (the chimney cluster) would crash again at once.
    respawn_clear_radius_m: float = Field(30.0, ge=0.0, le=10000.0)


class OutputConfig(StrictModel):
    trajectory_hz: float = Field(10.0, gt=0.0, le=1000.0)
    plots: bool = True
    video_every: int = Field(1, ge=1, le=10000)  # with --video, write every n-th camera frame
    # The policy's signal plot (Figure 15: its signal vs the threshold, waypoint height), if it has one.
    signal_plot: str = "signal.png"
    # Formats of the figures: the PNG always, pdf / svg beside it (`run --figures pdf`).
    figures: tuple[Literal["png", "pdf", "svg"], ...] = ("png",)

    @field_validator("figures")
    @classmethod
    def _png_always(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        return tuple(dict.fromkeys(("png", *v)))

    @model_serializer(mode="wrap")
    def _without_default_figures(self, handler):
        # Left out at its default, so that the config hash (and resume) of a run is what it was before.
        data = handler(self)
        if tuple(data.get("figures", ())) == ("png",):
            data.pop("figures")
        elif "figures" in data:
            data["figures"] = list(data["figures"])  # YAML-safe in python mode too
        return data


class ExperimentConfig(StrictModel):
    """One simulation run. Paths are as written (relative to the project root or the working folder)."""

    name: str
    description: str = ""
    # What a key left out means (ssa_sim.sim.presets): `flown`, the settings validated in the loop, or
    # `paper`, the paper's literal model defaults.
    defaults: Literal["flown", "paper"] = "flown"
    seed: int = Field(0, ge=0, le=MAX_SEED)
    world: str
    vehicle: VehicleConfig
    condition: Literal["with_state", "no_state"] = "with_state"
    cruise_speed_mps: float = Field(10.0, gt=0.0, le=MAX_SPEED_MPS)
    avoidance: bool = True  # False: SSA never commands anything (crash tests, baselines)
    # SSA armed only after this much simulated time (the state estimate settles in the first seconds;
    # a real MAV would arm its avoidance after take-off). 0 = from the start.
    avoidance_after_s: float = Field(0.0, ge=0.0, le=MAX_DURATION_S)
    # a segmenter of ssa_sim.vision.registry: `bf_tree`, `{name: bf_tree, backend: c}`, `ground_truth`
    segmenter: SegmenterConfig = SegmenterConfig()
    sky: SkyPreset = "clear"  # the renderer's sky and the IR thermopiles' contrast
    # Seed of the sky's clouds; kept apart from `seed` so that runs over seeds share one scene (and one
    # cached renderer per process) while their sensor noise differs.
    sky_seed: int = Field(0, ge=0, le=MAX_SEED)
    mission: MissionConfig
    duration_s: float = Field(900.0, gt=0.0, le=MAX_DURATION_S)  # simulated time limit
    start: StartConfig = StartConfig()
    rates: RatesConfig = RatesConfig()
    stop: StopConfig = StopConfig()
    crash: CrashConfig = CrashConfig()
    camera: CameraConfig = CameraConfig()
    ssa: SsaConfig = SsaConfig()
    sensors: SensorsConfig = SensorsConfig()
    estimator: EstimatorConfig = EstimatorConfig()
    # Steady wind, gusts and turbulence (ssa_sim.world.wind); calm by default (the paper's still air).
    wind: WindConfig = WindConfig()
    output: OutputConfig = OutputConfig()

    @field_validator("name")
    @classmethod
    def _name_is_a_folder_name(cls, v: str) -> str:
        if not v or "/" in v or v.startswith("."):
            raise ValueError("name must be a plain folder name")
        return v

    def world_path(self) -> Path:
        return resolve_path(self.world)


def resolve_path(p: str) -> Path:
    """An absolute path, or relative to the working folder, else to the shipped data (DATA_ROOT: the
    checkout, or the copy a built wheel carries)."""
    path = Path(p)
    if path.is_absolute() or path.exists():
        return path
    return DATA_ROOT / path


# ---- loading ---------------------------------------------------------------------------------------
def load_experiment(path: str | Path, overrides: Sequence[str] = ()) -> ExperimentConfig:
    """Read an experiment YAML (and the `base:` experiments it names), apply overrides, resolve the
    mission preset and validate."""
    path = shipped_path(path)
    return experiment_from_dict(read_with_bases(path), path, overrides)


def experiment_from_dict(data: dict, source: str | Path, overrides: Sequence[str] = ()) -> ExperimentConfig:
    """The validated experiment of `data` with `overrides` applied; a bad value that an override set is
    reported against that `--set`, not against the file."""
    data = apply_overrides(data, overrides, ExperimentConfig)
    try:
        return _resolve(data, source)
    except ConfigError as exc:
        raise blame_overrides(exc, overrides) from None


def _resolve(data: dict, source: str | Path) -> ExperimentConfig:
    if "mission" not in data:
        raise ConfigError(source, "mission", "required key is missing")
    for key, inner in SHORTHANDS.items():
        if key != "mission" and isinstance(data.get(key), str):
            data[key] = {inner: data[key]}
    data = apply_defaults(data, source)
    data["mission"] = resolve_mission_data(data["mission"], source)
    _sync_condition(data, source)
    if data.get("sky") == "random":  # domain randomisation: one concrete sky per run seed
        from ssa_sim.render.sky_presets import resolve_sky

        seed = data.get("seed", 0)
        data["sky"] = resolve_sky("random", seed if isinstance(seed, int) and seed >= 0 else 0)
    _sync_sky(data, source)
    cfg = parse_model(ExperimentConfig, data, source)
    try:
        world = cfg.world_path()
    except (OSError, ValueError) as exc:
        raise ConfigError(source, "world", f"unusable path ({exc.__class__.__name__}: {exc})") from None
    if not is_file(world, source, "world"):
        raise ConfigError(source, "world", f"world file not found: {cfg.world}")
    return _check_parts(cfg, source)


def _check_parts(cfg: ExperimentConfig, source: str | Path) -> ExperimentConfig:
    """Values parsed by other packages, checked (once) at load so that a bad one names the experiment's
    field and a sweep fails before any run starts (not on the workers). Returns the config with the
    policy's settings parsed (`ssa.settings`); the vehicle's parsed params stay with cfg.vehicle."""
    check_segmenter(cfg.segmenter, source)
    cls = policy_class(cfg.ssa.policy, cfg.vehicle.kind, source)  # an unknown name before the params'
    if cfg.ssa.policy is None:  # the resolved config names the policy that flies
        name = vehicle_spec(cfg.vehicle.kind, source).default_policy
        cfg = cfg.model_copy(update={"ssa": cfg.ssa.model_copy(update={"policy": name})})
    params = cfg.vehicle.parsed_params(source)
    check_policy_fit(cfg, params, source)
    settings = cls.parse_settings(cfg.ssa.settings, source)
    if settings is not None:
        cfg = cfg.model_copy(update={"ssa": cfg.ssa.model_copy(update={"settings": settings})})
    physics_hz = cfg.rates.physics_hz or float(params.physics_hz)
    for field, rate in (
        ("rates.camera_hz", cfg.rates.camera_hz),
        ("output.trajectory_hz", cfg.output.trajectory_hz),
    ):
        ticks_per(rate, physics_hz, field, str(source))
    return cfg


def _sync_condition(data: dict, source: str | Path) -> None:
    """`condition` is the one switch; ssa.use_state follows it (a contradicting value is an error)."""
    cond = data.get("condition", "with_state")
    if cond not in ("with_state", "no_state"):
        return  # parse_model reports it
    ssa = data.get("ssa")
    if ssa is None:
        ssa = data["ssa"] = {}
    if not isinstance(ssa, dict):
        return
    want = cond == "with_state"
    if "use_state" in ssa and ssa["use_state"] is not want:
        raise ConfigError(source, "ssa.use_state", f"contradicts condition: {cond} (set condition only)")
    ssa["use_state"] = want


def _sync_sky(data: dict, source: str | Path) -> None:
    """`sky` is the one switch; the IR thermopiles' contrast preset (sensors.ir.sky_preset) follows it."""
    sky = data.get("sky", "clear")
    sensors = data.setdefault("sensors", {})
    if not isinstance(sensors, dict):
        return
    ir = sensors.setdefault("ir", {})
    if not isinstance(ir, dict):
        return
    if "sky_preset" in ir and ir["sky_preset"] != sky:
        raise ConfigError(source, "sensors.ir.sky_preset", f"contradicts sky: {sky} (set sky only)")
    ir["sky_preset"] = sky


def experiment_to_dict(cfg: ExperimentConfig) -> dict:
    """The resolved configuration as plain YAML/JSON-safe data (tuples become lists); `ssa.settings` and
    `segmenter.settings` only when set (so that the hash of a run without them is what it was before)."""
    data = json.loads(cfg.model_dump_json())
    if data.get("ssa", {}).get("settings") is None:
        data.get("ssa", {}).pop("settings", None)
    if not data.get("segmenter", {}).get("settings"):
        data.get("segmenter", {}).pop("settings", None)
    return data


def config_hash(cfg: ExperimentConfig) -> str:
    """Stable hash (sha256, 16 hex digits) of the resolved configuration."""
    text = json.dumps(experiment_to_dict(cfg), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def dump_experiment_yaml(cfg: ExperimentConfig) -> str:
    return yaml.safe_dump(experiment_to_dict(cfg), sort_keys=False)
