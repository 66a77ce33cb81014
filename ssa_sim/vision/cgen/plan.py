"""Which C a tree's features need: the intermediates (`plan`), and each test `feature <= t` as C.

`plan(ids)` works out the intermediates the requested features need (YCbCr, HSV, padded grey, window
sums, ...); `condition(plan, fid, t)` is the C test of one tree node. Integer-key features compare their
key with a bound (features/keys.py, the rule the numpy walk uses too); the window features 14-16 are
lazy (`LAZY`): computed in 16-pixel blocks of a row only where the walk reaches a test on them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ssa_sim.vision.cgen import flight as cflight
from ssa_sim.vision.cgen.source import c_float
from ssa_sim.vision.features.keys import INT_KEYS, int_bound
from ssa_sim.vision.features.spec import FEATURE_NAMES, FISHER_WEIGHTS

# Intermediates each feature needs (besides its own plane).
_NEEDS: dict[int, tuple[str, ...]] = {
    **{i: () for i in (1, 2, 3)},
    **{i: ("hsv",) for i in (4, 5, 6)},
    **{i: ("ycc",) for i in (7, 8, 9, 29, 33, 34)},
    10: ("ycc", "pad2", "s1"),
    11: ("ycc", "pad2", "s1", "s2", "q"),
    12: ("ycc", "pad2", "s1", "s2", "q"),
    13: ("ycc", "pad2", "s1", "s2", "s3"),
    14: ("ycc", "pad2", "rbins", "ru"),
    15: ("ycc", "pad2", "rbins", "re"),
    16: ("ycc", "pad2", "rtex"),
    17: (),
    **{i: ("ycc", "dxy") for i in (18, 19, 20, 21)},
    **{i: ("hsv", "blue") for i in (22, 23, 24)},
    25: ("ycc", "pct"),
    26: ("ycc", "pct"),
    27: ("ycc", "struct"),
    28: ("ycc", "struct"),
    30: (),
    31: ("hsv",),
    32: ("hsv",),
}
_ORDER = (
    "ycc",
    "hsv",
    "pad2",
    "s1",
    "s2",
    "s3",
    "q",
    "rbins",
    "ru",
    "re",
    "rtex",
    "dxy",
    "blue",
    "pct",
    "struct",
)

# The C integer key at pixel i = y * w + x of each integer-key feature (features/keys.py INT_KEYS): the tree
# compares k <= bound(t) instead of f(k) <= t (same decision, no float division or sqrt per pixel). 14 and
# 16 are lazy (LAZY below): their keys are computed at pixel x of the current row.
C_KEYS = {
    10: "S1[i]",
    11: "Q[i]",
    12: "Q[i]",
    14: "uniformity_at(COLr, x)",
    16: "Tr[x]",
    **{i: f"rgb[3 * i + {i - 1}]" for i in (1, 2, 3)},
    **{i: f"{c}[i]" for i, c in ((7, "y8"), (8, "cb8"), (9, "cr8"), (18, "DX8"), (19, "DY8"))},
}
assert set(C_KEYS) == set(INT_KEYS)


def condition(p: Plan, fid: int, threshold: float) -> str:
    """C expression of the test `feature fid <= threshold` for pixel i."""
    if fid in INT_KEYS:
        return f"{C_KEYS[fid]} <= {int_bound(fid, threshold)}"
    if fid in LAZY:
        return f"{LAZY[fid][1]} <= {c_float(threshold)}"
    if fid in cflight.CONSTANT:
        return f"FC{fid} <= {c_float(threshold)}"
    if fid > 34:  # an integer key against a bound found once per frame (cflight.key)
        name = p.bounds.setdefault((fid, c_float(threshold)), f"KB{len(p.bounds)}")
        return f"{cflight.row_lazy_key(cflight.key(fid)[0], p.row_lazy)} <= {name}"
    if fid in p.float_planes:
        return f"{p.plane_of[fid]}[i] <= {c_float(threshold)}"
    return f"({inline_expr(fid)}) <= {c_float(threshold)}"


_U8_SRC = {
    "r": "rgb[3 * i]",
    "g": "rgb[3 * i + 1]",
    "b": "rgb[3 * i + 2]",
    "y": "y8[i]",
    "cb": "cb8[i]",
    "cr": "cr8[i]",
}


def inline_expr(fid: int) -> str | None:
    """Feature fid at pixel i as one C float expression (the plane code's arithmetic, in its order), for the
    pointwise features that need no plane: evaluated only where a walk reaches the test (or vectorised in a
    peeled mask)."""
    if fid in (4, 5, 6):
        return f"{['Hh', 'Ss', 'Vv'][fid - 4]}[i]"
    if fid == 17:
        return "((float)y / (float)h)"
    if fid == 20:
        return "((float)(DX8[i] + DY8[i]) / 255.0f)"
    if fid == 29:
        return "((tab(cb8[i]) - 0.5f) * (tab(cb8[i]) - 0.5f) + (tab(cr8[i]) - 0.5f) * (tab(cr8[i]) - 0.5f))"
    if 30 <= fid <= 34:
        chans, weights, bias = FISHER_WEIGHTS[FEATURE_NAMES[fid]]
        src = {c: f"((float){v} / 255.0f)" for c, v in _U8_SRC.items()} | {
            "h": "Hh[i]",
            "s": "Ss[i]",
            "v": "Vv[i]",
        }
        f = f"{c_float(weights[0])} * {src[chans[0]]}"
        for c, w in zip(chans[1:], weights[1:], strict=True):
            f = f"({f} + {c_float(w)} * {src[c]})"
        return f"({f} + {c_float(bias)})"
    return None


@dataclass
class Plan:
    ids: list[int]
    needs: list[str] = field(default_factory=list)
    plane_of: dict[int, str] = field(default_factory=dict)
    float_planes: list[int] = field(default_factory=list)  # features that need a float plane
    flight: set[str] = field(default_factory=set)  # intermediates of features 35+ (cgen/flight.py)
    bounds: dict = field(default_factory=dict)  # (feature, threshold literal) -> C name of its key bound
    row_lazy: set[str] = field(default_factory=set)  # window sums computed per row, where the walk needs them


def plan(ids: list[int], debug_planes: bool = False, planes_for: tuple[int, ...] = ()) -> Plan:
    """The intermediates of features `ids`. Window sums of features 35+ are row-lazy (computed in the walk,
    for the rows where a pixel reaches their test) unless a feature of `planes_for` (the peeled tests,
    evaluated as one vectorised mask) needs them, or with debug planes."""
    needs: set[str] = set()
    flight: set[str] = set()
    keep: set[str] = set()
    for i in ids:
        if i in _NEEDS:
            needs.update(_NEEDS[i])
        else:
            flight |= cflight.needs(i)  # KeyError for an unknown feature
            needs.add("ycc")
            if i in planes_for or debug_planes:
                keep |= cflight.needs(i)
    floats = [
        i
        for i in ids
        if i not in LAZY
        and i not in cflight.CONSTANT
        and (debug_planes or (i not in INT_KEYS and i <= 34 and inline_expr(i) is None))
    ]
    return Plan(
        ids=list(ids),
        needs=[n for n in _ORDER if n in needs],
        plane_of={i: f"F{i}" for i in ids},
        float_planes=floats,
        flight=flight,
        row_lazy={t for t in flight if cflight.is_sum(t) and t not in keep},
    )


# Lazy features: computed only where some pixel's tree walk reaches a test on them (on the bench's CamVid
# frames 84 % of the pixels leave the BF tree at its root, before its texture and uniformity tests), in
# blocks of 16 pixels of one row so that the window loops still vectorise. TBLK / BBLK flag, per block
# of the current row, whether its texture / column sums are computed. feature: (statement making the
# value of pixel (x, y) available, C expression of the feature value as the numpy float32).
_BINS_READY = "if (!BBLK[x >> 4]) { block_cols(P2, w, y, x & ~15, COLr); BBLK[x >> 4] = 1; }"
LAZY: dict[int, tuple[str, str]] = {
    14: (_BINS_READY, "(float)((double)uniformity_at(COLr, x) / 625.0)"),
    15: (_BINS_READY, "entropy_at(COLr, x)"),
    16: (
        "if (!TBLK[x >> 4]) { block_texture(P2, w, y, x & ~15, Tr); TBLK[x >> 4] = 1; }",
        "(float)((double)Tr[x] / 6120.0)",
    ),
}
LAZY_FLAGS = {14: "BBLK", 15: "BBLK", 16: "TBLK"}


def prepare(p: Plan, fid: int) -> str | None:
    """C statement to run before testing feature `fid` at pixel (x, y) (lazy features), else None."""
    if fid in LAZY:
        return LAZY[fid][0]
    if fid > 34 and p.row_lazy:
        rows = sorted(t for t in cflight.needs(fid) if t in p.row_lazy)
        return " ".join(cflight.row_prepare(t) for t in rows) or None
    return None
