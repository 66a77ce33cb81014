"""The help of every `--sky` option of the render commands lists the real sky presets (issue 30): read
from ssa_sim.render.sky_presets.PRESETS when the parser is built, so a new preset shows up by itself."""

from __future__ import annotations

import argparse
import re

import pytest

from ssa_sim.cli import render
from ssa_sim.render.sky_presets import PRESETS, RANDOM_POOL

RANDOM_OK = {"render-set"}  # the commands whose --sky accepts `random` (resolve_sky)


def _sky_helps() -> dict[str, str]:
    """command -> help of its --sky option, over the render commands and benches."""
    out = {}
    for kind in ("register", "register_bench"):
        sub = argparse.ArgumentParser().add_subparsers()
        getattr(render, kind)(sub)
        for name, parser in sub.choices.items():
            for action in parser._actions:
                if "--sky" in action.option_strings:
                    parser.format_help()  # a stray % in the help would fail here
                    out[name] = action.help
    return out


def _listed(text: str) -> set[str]:
    return {w for w in re.findall(r"[a-z][a-z0-9_]*", text) if w in PRESETS or w == "random"}


def test_every_sky_help_lists_every_preset():
    helps = _sky_helps()
    assert {"view", "flythrough", "render-set", "render", "camera"} <= set(helps)
    for name, text in helps.items():
        want = set(PRESETS) | ({"random"} if name in RANDOM_OK else set())
        assert _listed(text) == want, (name, text)


def test_random_is_listed_where_it_is_accepted():
    assert set(RANDOM_POOL) <= set(PRESETS)
    assert "random" in _sky_helps()["render-set"]


def test_help_follows_presets(monkeypatch):
    # generated, not hand-written: a preset added to the table appears in every --sky help
    monkeypatch.setitem(PRESETS, "test_only_sky", PRESETS["clear"])
    for name, text in _sky_helps().items():
        assert "test_only_sky" in text, name


@pytest.mark.parametrize("argv", [["view", "--help"], ["render-set", "--help"]])
def test_help_prints(argv, capsys):
    from ssa_sim.cli import main

    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "grey_overcast" in out and "low_clouds" in out
