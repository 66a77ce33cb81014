"""Experiment files that build on others (`base: other.yaml`) and worlds named relative to the file."""

from __future__ import annotations

from pathlib import Path

from ssa_sim.config import DATA_ROOT, deep_merge, load_yaml
from ssa_sim.errors import ConfigError


def is_file(p: Path, source, field: str) -> bool:
    """p.is_file(), with a path the OS refuses (too long, a NUL byte) as one ConfigError line."""
    try:
        return p.resolve().is_file()
    except (OSError, ValueError) as exc:
        raise ConfigError(source, field, f"unusable path ({exc.__class__.__name__}: {exc})") from None


def read_with_bases(path: Path, chain: tuple[Path, ...] = ()) -> dict:
    """The file's mapping over its base's (`base: other.yaml`, relative to this file), recursively."""
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(path, None, "expected a mapping")
    _anchor_world(data, path)
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ConfigError(path, "base", "expected the path of another experiment file")
    if not is_file(path.parent / base, path, "base"):
        raise ConfigError(path, "base", f"base experiment not found: {base}")
    bpath = (path.parent / base).resolve()
    if bpath in chain or bpath == path.resolve():
        raise ConfigError(path, "base", f"experiments name each other as base in a cycle ({base})")
    return deep_merge(read_with_bases(bpath, (*chain, path.resolve())), data)


def _anchor_world(data: dict, path: Path) -> None:
    """A relative `world:` that exists next to the experiment file is taken from there (written relative
    to the project root when it lies inside it, so shipped experiments keep their resolved form)."""
    world = data.get("world")
    if not isinstance(world, str) or not world or Path(world).is_absolute():
        return
    if is_file(path.parent / world, path, "world"):
        here = (path.parent / world).resolve()
        try:
            data["world"] = here.relative_to(DATA_ROOT).as_posix()
        except ValueError:
            data["world"] = str(here)
