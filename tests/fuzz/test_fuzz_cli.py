"""The same boundaries through the command line, in subprocesses (a bounded sample: each costs a Python
start): a rejected input is exactly one `error: FILE: FIELD: ...` line on stderr, exit status 2, no
traceback, and no output folder."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import yaml
from fuzz_helpers import COUNTS, ROOT, dump_yaml, examples, listing, mutated
from hypothesis import given, settings
from hypothesis import strategies as st
from test_fuzz_experiment import INLINE
from test_fuzz_sweep import BASE_SWEEP

ENV = {**os.environ, "LP_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "PYOPENGL_PLATFORM": "egl"}


def _cli(d: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ssa_sim", *args], cwd=d, env=ENV, capture_output=True,
                          text=True, timeout=300)  # fmt: skip


def _expect(
    boundary: str,
    res: subprocess.CompletedProcess,
    f: Path,
    d: Path,
    before: set[str],
    also: tuple[str, ...] = (),
) -> None:
    assert "Traceback" not in res.stderr, res.stderr
    if res.returncode == 2:
        lines = res.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith(tuple(f"error: {s}" for s in (str(f), *also))), (
            res.stderr
        )
        assert listing(d) == before, f"files written: {sorted(listing(d) ^ before)}"
        outcome = "rejected"
    else:
        assert res.returncode == 0, res.stderr
        outcome = "ok"
    c = COUNTS.setdefault(f"cli {boundary}", {"ok": 0, "rejected": 0})
    c[outcome] += 1


@settings(max_examples=examples(10))
@given(doc=mutated(INLINE))
def test_run_command(tmp_path_factory, doc):
    d = tmp_path_factory.mktemp("c")
    f = d / "exp.yaml"
    f.write_text(dump_yaml(doc), encoding="utf-8")
    before = listing(d)
    # A valid mutant flies 0.1 s over the open field (world and segmenter pinned: cheap).
    res = _cli(d, "run", str(f), "--out", str(d / "out"), "--no-progress", "--set", "duration_s=0.1",
               "--set", "segmenter=ground_truth", "--set", f"world={ROOT / 'worlds' / 'open_field.yaml'}")  # fmt: skip
    _expect("run", res, f, d, before)
    if res.returncode == 0:
        assert (d / "out" / "summary.json").is_file()


@settings(max_examples=examples(10))
@given(
    doc=mutated(BASE_SWEEP),
    seeds=st.sampled_from([None, "0,1", "-1", "0,0", "x", "", "99999999999999999999"]),
)
def test_sweep_dry_run(tmp_path_factory, doc, seeds):
    d = tmp_path_factory.mktemp("c")
    f = d / "sweep.yaml"
    f.write_text(dump_yaml(doc), encoding="utf-8")
    before = listing(d)
    extra = [] if seeds is None else ["--seeds", seeds]
    res = _cli(d, "sweep", str(f), "--dry-run", "--out", str(d / "out"), *extra)
    _expect("sweep", res, f, d, before, also=("--seeds",))


def test_yaml_loader_is_safe(tmp_path):
    # A YAML tag that would run code under an unsafe loader is a one-line error, not an import.
    f = tmp_path / "exp.yaml"
    f.write_text("!!python/object/apply:os.system ['touch pwned']\n")
    res = _cli(tmp_path, "run", str(f))
    assert res.returncode == 2 and res.stderr.startswith(f"error: {f}") and len(res.stderr.splitlines()) == 1
    assert not (tmp_path / "pwned").exists()
    assert yaml.safe_load("a: 1") == {"a": 1}
