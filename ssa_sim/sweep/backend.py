"""What a sweep needs from the experiment layer, behind one small interface.

The real backend is ssa_sim.sim (load_experiment, config_hash, experiment_to_dict, run_experiment);
tests swap in the toy backend of ssa_sim.sweep.testing to exercise the machinery in milliseconds.
A backend is named by "module:attribute" so Dask workers can import it, and its functions must be
top-level (picklable by reference).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ssa_sim.errors import InputError

DEFAULT_BACKEND = "ssa_sim.sweep.backend:SIM_BACKEND"


@dataclass(frozen=True)
class Backend:
    """load(path, overrides) -> cfg; config_hash(cfg) -> str; to_dict(cfg) -> dict;
    run(cfg, out_dir, *, video, progress) -> summary dict (writes out_dir atomically);
    warm() prepares a worker process once (imports, renderer) so the first run is not slower."""

    load: Callable[[Path, Sequence[str]], Any]
    config_hash: Callable[[Any], str]
    to_dict: Callable[[Any], dict]
    run: Callable[..., dict]
    warm: Callable[[], None] | None = None


def _load(path: Path, overrides: Sequence[str] = ()) -> Any:
    from ssa_sim.sim.experiment import load_experiment

    return load_experiment(path, overrides)


def _hash(cfg: Any) -> str:
    from ssa_sim.sim.experiment import config_hash

    return config_hash(cfg)


def _to_dict(cfg: Any) -> dict:
    from ssa_sim.sim.experiment import experiment_to_dict

    return experiment_to_dict(cfg)


def _run(cfg: Any, out_dir: Path, *, video: bool = False, progress: bool = False) -> dict:
    from ssa_sim.sim.run import run_experiment

    return run_experiment(cfg, out_dir, video=video, progress=progress)


def _warm() -> None:
    import ssa_sim.sim.run  # noqa: F401  (the heavy imports: pyrender, OpenGL, jsbsim)


SIM_BACKEND = Backend(load=_load, config_hash=_hash, to_dict=_to_dict, run=_run, warm=_warm)


def resolve_backend(name: str = DEFAULT_BACKEND) -> Backend:
    """The Backend named "module:attribute"."""
    mod_name, _, attr = name.partition(":")
    try:
        obj = getattr(importlib.import_module(mod_name), attr or "BACKEND")
    except (ImportError, AttributeError) as exc:
        raise InputError("--backend", None, f"cannot import {name}: {exc}") from None
    if not isinstance(obj, Backend):
        raise InputError("--backend", None, f"{name} is not a ssa_sim.sweep.backend.Backend")
    return obj
