"""Shared pieces of the fuzz suite: mutation strategies over YAML/JSON documents and the one check every
boundary must pass (loads, or one InputError line naming the file and the field; nothing written).

Profiles (conftest.py): `ci` (default; derandomised, bounded examples) and `nightly` (HYPOTHESIS_PROFILE=
nightly: random, NIGHTLY_FACTOR x the examples). `examples(n)` scales a test's budget by profile.
"""

from __future__ import annotations

import copy
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
from hypothesis import strategies as st

from ssa_sim.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
NIGHTLY_FACTOR = 25
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "ci")

# Generated inputs per boundary, counted by `check_boundary` and printed at the end of the session.
COUNTS: dict[str, dict[str, int]] = {}


def examples(n: int) -> int:
    return n * NIGHTLY_FACTOR if PROFILE == "nightly" else n


# ---- values -------------------------------------------------------------------------------------------
# Numbers at and beyond physical edges: signs, zero, tiny, huge, non-finite, integer overflow, bools
# (YAML's `yes`), numeric strings.
EDGE_NUMBERS = [
    0,
    -1,
    1,
    0.0,
    -0.0,
    1e-300,
    -1e-9,
    0.5,
    7,
    1e6,
    -1e6,
    1e308,
    -1e308,
    2**63,
    -(2**63),
    10**30,
    math.inf,
    -math.inf,
    math.nan,
]


def wild_values(depth: int = 1) -> st.SearchStrategy:
    leaves = st.one_of(
        st.sampled_from(EDGE_NUMBERS),
        st.none(),
        st.booleans(),
        st.integers(min_value=-(10**12), max_value=10**12),
        st.floats(allow_nan=True, allow_infinity=True),
        st.text(max_size=12),
        st.sampled_from(
            [
                "",
                "10",
                "1e3",
                "nan",
                "yes",
                "..",
                "/",
                "../../etc/passwd",
                "bf_tree",
                "helicopter",
                "fixed_wing",
                "with_state",
                "clear",
                "simple_path",
                "\x00",
                "a" * 300,
            ]
        ),
    )
    if depth <= 0:
        return leaves
    return st.one_of(
        leaves,
        st.lists(leaves, max_size=4),
        st.dictionaries(st.sampled_from(["x", "name", "kind", "value", "0", "height"]), leaves, max_size=3),
    )


def scaled_number(original: float) -> st.SearchStrategy:
    """A number near a field's current value: scaled by powers of ten, negated, or an edge value."""
    base = float(original) if original not in (0, 0.0) else 1.0
    scaled = st.builds(lambda k, s: s * base * 10.0**k, st.integers(-12, 300), st.sampled_from([1.0, -1.0]))
    if isinstance(original, int):
        scaled = st.one_of(scaled, st.integers(-(2**70), 2**70))
    return st.one_of(scaled, st.sampled_from(EDGE_NUMBERS))


# ---- documents ----------------------------------------------------------------------------------------
def node_paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path (tuple of keys / indices) to a node of a nested dict/list document, the root excluded."""
    out: list[tuple] = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append((*prefix, k))
            out.extend(node_paths(v, (*prefix, k)))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out.append((*prefix, i))
            out.extend(node_paths(v, (*prefix, i)))
    return out


def _get(doc: Any, path: tuple) -> Any:
    for p in path:
        doc = doc[p]
    return doc


@st.composite
def mutated(draw, base: dict, max_mutations: int = 3) -> Any:
    """`base` with 1..max_mutations edits: a node set to a wild, a scaled or a nudged (x 0.5-2) value,
    deleted, an unknown key added, a list grown; now and then the whole document replaced by a non-mapping."""
    if draw(st.integers(0, 40)) == 0:
        return draw(wild_values())
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, max_mutations))):
        paths = node_paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _get(doc, path[:-1])
        key = path[-1]
        node = parent[key]
        op = draw(
            st.sampled_from(["set", "set", "scale", "scale", "nudge", "nudge", "delete", "unknown", "dup"])
        )
        number = isinstance(node, (int, float)) and not isinstance(node, bool)
        if op == "scale" and number:
            parent[key] = draw(scaled_number(node))
        elif op == "nudge" and number:  # a plausible neighbour value: mostly loads, exercises what follows
            f = draw(st.floats(0.5, 2.0))
            v = node * f
            parent[key] = v if isinstance(node, float) or not math.isfinite(v) else int(round(v))
        elif op == "delete":
            del parent[key]
        elif op == "unknown" and isinstance(node, dict):
            node[draw(st.sampled_from(["colour_x", "hight", "extra", "1"]))] = draw(wild_values(0))
        elif op == "dup" and isinstance(node, list) and node:
            node.append(copy.deepcopy(node[-1]))  # duplicate names, repeated entries
        else:
            parent[key] = draw(wild_values())
    return doc


def dump_yaml(doc: Any) -> str:
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)


def dump_json(doc: Any) -> str:
    return json.dumps(doc, allow_nan=True)


def raw_texts() -> st.SearchStrategy:
    """Broken files: YAML/JSON syntax errors, binary, non-UTF-8, empty, deep nesting."""
    return st.one_of(
        st.sampled_from(
            [
                "",
                "\n",
                "{",
                "[1, 2",
                "a: b: c",
                "- a\nb: 1",
                "key: [unclosed",
                "\t- tab",
                "!!python/object:os.system x",
                "&a [*a]",
                "a: &x 1\nb: *y",
                "{" * 200,
                "? complex\n: key",
                "%YAML 9.9\n---\na: 1",
            ]
        ),
        st.text(max_size=60),
        st.binary(max_size=60).map(lambda b: b.decode("latin-1")),
    )


# ---- the check ----------------------------------------------------------------------------------------
def listing(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def check_boundary(
    boundary: str,
    fn: Callable[[], Any],
    source: str | Path,
    *,
    workdir: Path,
    need_field: bool = True,
    sources: tuple[str, ...] = (),
) -> str:
    """Run `fn` (a loader on a generated input in `workdir`); 'ok' if it returns, 'rejected' if it raises
    an InputError whose one line names `source` (or one of `sources`) and, with `need_field`, a field
    (whole-file problems, e.g. bad YAML syntax, name a line instead). Any other exception propagates to
    Hypothesis as a failure. Nothing may be added to or removed from `workdir`."""
    before = listing(workdir)
    try:
        fn()
        outcome = "ok"
    except InputError as exc:
        line = exc.one_line()
        assert "\n" not in line, f"not one line: {line!r}"
        allowed = (str(source), *sources)
        assert exc.source is not None and any(exc.source.startswith(s) for s in allowed), (
            f"error does not name the file {source}: {line!r}"
        )
        whole_file = exc.message.startswith(
            (
                "invalid YAML",
                "not a UTF-8",
                "expected a mapping",
                "file not found",
                "invalid JSON",
                "not valid JSON",
                "cannot read",
            )
        )
        if need_field and not whole_file:
            assert exc.field, f"error names no field: {line!r}"
        outcome = "rejected"
    after = listing(workdir)
    assert after == before, f"files written or removed: {sorted(after ^ before)}"
    c = COUNTS.setdefault(boundary, {"ok": 0, "rejected": 0})
    c[outcome] += 1
    return outcome
