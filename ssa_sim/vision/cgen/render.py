"""The complete C99 file of a tree and its features: `render(plan, walk)`.

The file is a prelude of helpers (templates/prelude.c, only the sections the plan uses), the
intermediates, one float plane per used whole-image feature, and the per-pixel tree walk (`Walk`,
optionally with its heaviest path peeled off: `Peel`). All buffers live in one caller-owned workspace (no
allocation per frame). The float32 operation order of every feature matches the numpy code
(features/spec.py is the contract), so results agree bit for bit when compiled without FP contraction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ssa_sim.vision.cgen import flight as cflight
from ssa_sim.vision.cgen.plan import LAZY, LAZY_FLAGS, Plan
from ssa_sim.vision.cgen.planes import plane_code
from ssa_sim.vision.cgen.source import c_double, c_float, template
from ssa_sim.vision.features.spec import BLUE_H_HI, BLUE_H_LO, BLUE_V_MIN, ENTROPY_TERM, FEATURE_NAMES, TAB


@dataclass
class Peel:
    """A root-to-leaf path peeled off the per-pixel walk: every pixel of a row first gets the leaf's (sky,
    unc); `code` (a vectorised C expression at pixel i, x) is 0 for the pixels that follow the whole path
    and j for those that leave it at its j-th test; those then walk `exits[j - 1]` (the subtree on the
    other side of that test), one pass over the row per exit, so no pixel re-tests the path."""

    sky: int
    unc: str
    code: str
    exits: list[str]
    exit_lazy: list[str | None] = field(default_factory=list)  # prepare() of an exit's first test if lazy
    comment: str = ""


@dataclass
class Walk:
    """The per-pixel tree: `body` (nested ifs setting sky, unc), optionally with a path peeled off; or, when
    its root tests one value per frame, `split` = (C condition, Walk if it holds, Walk if not), decided once
    per frame (each side with its own peel)."""

    body: str = ""
    peel: Peel | None = None
    split: tuple | None = None

    def walks(self) -> list:
        return [self] if self.split is None else self.split[1].walks() + self.split[2].walks()

    def peeled(self) -> bool:
        return any(wk.peel is not None for wk in self.walks())


def _prelude(need: set[str]) -> str:
    """templates/prelude.c with only the helper functions the plan uses (no unused-function warnings)."""
    parts = template("prelude.c").split("/*@")
    out = [parts[0]]
    for part in parts[1:]:
        tag, body = part.split("*/", 1)
        if tag in need or (tag == "s1" and need & {"s1", "s2", "s3"}):
            out.append(body)
    text = "".join(out)
    oh = [1 << (5 * min((10 * v) // 255, 9)) for v in range(256)]
    text = text.replace("@OH@", ", ".join(f"0x{v:x}ull" for v in oh))
    sq2 = [(v & 31) ** 2 + (v >> 5) ** 2 for v in range(1024)]
    text = text.replace("@SQ2@", ", ".join(str(v) for v in sq2))
    return text.replace("@ENT@", ", ".join(c_double(v) for v in _entropy_table()))


def _entropy_table() -> list[float]:
    return [float(v) for v in ENTROPY_TERM]


def _buffers(p: Plan, walk: Walk) -> list[tuple[str, str, str]]:
    """(C type, name, element count) of every workspace buffer the plan needs."""
    need = set(p.needs)
    names: list[tuple[str, str, str]] = []
    if "ycc" in need:
        names += [("uint8_t", "y8", "n"), ("uint8_t", "cb8", "n"), ("uint8_t", "cr8", "n")]
    if "hsv" in need:
        names += [("float", "Hh", "n"), ("float", "Ss", "n"), ("float", "Vv", "n")]
    if "pad2" in need:
        names += [("uint8_t", "P2", "(w + 4) * (h + 4)")]
    if need & {"s1", "s2", "s3"}:
        names += [("int32_t", "COL32", "w + 4")]
    for s in ("s1", "s2", "s3"):
        if s in need:
            names += [("int32_t", s.upper(), "n")]
    if "q" in need:
        names += [("int32_t", "Q", "n")]
    if "rbins" in need:
        names += [("uint64_t", "COLr", "w + 4"), ("uint8_t", "BBLK", "(w + 15) / 16")]
    if "rtex" in need:
        names += [("uint16_t", "Tr", "w"), ("uint8_t", "TBLK", "(w + 15) / 16")]
    if walk.peeled():
        names += [("uint8_t", "MASK", "w + 16")]
    if "dxy" in need:
        names += [("uint8_t", "DX8", "n"), ("uint8_t", "DY8", "n")]
    if "blue" in need:
        names += [("float", "J", "n")]
    if "struct" in need:
        names += [("int32_t", "PXX", "n"), ("int32_t", "PXY", "n"), ("int32_t", "PYY", "n")]
    names += cflight.buffers(p.flight, p.row_lazy)
    for i in p.float_planes:
        names += [("float", p.plane_of[i], "n")]
    return names


def render(p: Plan, walk: Walk | str, comment: str = "", debug_planes: bool = False) -> str:
    """The C file for the tree `walk` (a Walk, or the nested-if body alone). With `debug_planes`, a global
    `float *ssa_debug_planes` (k * n floats), when set, receives every feature plane in `p.ids` order
    (the tests compare them with the numpy features bit for bit)."""
    if isinstance(walk, str):
        walk = Walk(body=walk)
    L: list[str] = []
    need = set(p.needs)
    bufs = _buffers(p, walk)

    if "ycc" in need:
        L.append("    ycc_planes(rgb, n, y8, cb8, cr8);")
    if "hsv" in need:
        L.append("    hsv_planes(rgb, n, Hh, Ss, Vv);")
    if "pad2" in need:
        L.append("    pad_u8(y8, w, h, 2, P2);")
    for k, s in enumerate(("s1", "s2", "s3"), start=1):
        if s in need:
            L.append(f"    window_sums(P2, w, h, {k}, {s.upper()}, COL32);")
    if "q" in need:  # 25 S2 - S1^2 = L^2 * 255^2 * variance, exact (< 2^31)
        L.append("    for (int i = 0; i < n; ++i) Q[i] = 25 * S2[i] - S1[i] * S1[i];")
    if "dxy" in need:
        L.append(
            """    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int a = y8[y * w + refl(x - 1, w)] - y8[y * w + refl(x + 1, w)];
            int b = y8[refl(y - 1, h) * w + x] - y8[refl(y + 1, h) * w + x];
            DX8[y * w + x] = (uint8_t)(a < 0 ? -a : a);
            DY8[y * w + x] = (uint8_t)(b < 0 ? -b : b);
        }"""
        )
    if "blue" in need:
        L.append(
            f"""    for (int i = 0; i < n; ++i)
        J[i] = (Hh[i] > {c_float(BLUE_H_LO)} && Hh[i] < {c_float(BLUE_H_HI)} && Vv[i] > {c_float(BLUE_V_MIN)}) ? Ss[i] : 0.0f;"""
        )
    if "pct" in need:
        L.append(
            """    int p75 = 0, p0 = 0;
    {   /* lower order statistics of y8: sorted[(3 (n - 1)) / 4] and the minimum */
        long hist[256] = {0};
        for (int i = 0; i < n; ++i) hist[y8[i]]++;
        long k75 = (3L * (n - 1)) / 4, cum = 0;
        int got75 = 0, got0 = 0;
        for (int v = 0; v < 256; ++v) {
            cum += hist[v];
            if (!got0 && cum > 0) { p0 = v; got0 = 1; }
            if (!got75 && cum > k75) { p75 = v; got75 = 1; }
        }
    }"""
        )
    if "struct" in need:
        L.append(
            """    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {   /* 3x3 Sobel of y8, reflect-101 */
            int ym = refl(y - 1, h) * w, y0 = y * w, yp = refl(y + 1, h) * w;
            int xm = refl(x - 1, w), xp = refl(x + 1, w);
            int ix = (y8[ym + xp] - y8[ym + xm]) + 2 * (y8[y0 + xp] - y8[y0 + xm]) + (y8[yp + xp] - y8[yp + xm]);
            int iy = (y8[yp + xm] - y8[ym + xm]) + 2 * (y8[yp + x] - y8[ym + x]) + (y8[yp + xp] - y8[ym + xp]);
            PXX[y0 + x] = ix * ix; PXY[y0 + x] = ix * iy; PYY[y0 + x] = iy * iy;
        }"""
        )

    L += cflight.code(p.flight, p.row_lazy)
    for t in sorted(p.row_lazy):
        L.append(
            f"    int RD_{t.upper()} = 0, LAST_{t.upper()} = -2;  /* row y of {t} computed; last row computed */"
        )
    for i in p.ids:
        if i in cflight.CONSTANT:
            L.append(
                f"    const float FC{i} = {cflight.constant_expr(i)};  /* feature {i}: {FEATURE_NAMES[i]} */"
            )
    for (fid, thr), name in p.bounds.items():
        L.append(cflight.bound_code(name, fid, thr))

    # Whole-image feature planes.
    for i in p.float_planes:
        L.append(f"    /* feature {i}: {FEATURE_NAMES[i]} */")
        L.append(plane_code(i, p.plane_of[i]))

    flags = sorted({LAZY_FLAGS[i] for i in p.ids if i in LAZY})
    clear = "".join(f" memset({f}, 0, (size_t)((w + 15) / 16));" for f in flags)
    if debug_planes:
        for k, i in enumerate(p.ids):
            dst = f"ssa_debug_planes + (size_t){k} * (size_t)n"
            if i in LAZY:  # every pixel through the same lazy code the tree walk uses
                L.append(
                    f"    if (ssa_debug_planes) for (int y = 0; y < h; ++y) {{\n       {clear}\n"
                    f"        for (int x = 0; x < w; ++x) {{\n            {LAZY[i][0]}\n"
                    f"            ({dst})[y * w + x] = {LAZY[i][1]};\n        }}\n    }}"
                )
            elif i in cflight.CONSTANT:
                L.append(f"    if (ssa_debug_planes) for (int i = 0; i < n; ++i) ({dst})[i] = FC{i};")
            else:
                L.append(
                    f"    if (ssa_debug_planes) memcpy({dst}, {p.plane_of[i]}, sizeof(float) * (size_t)n);"
                )

    clear += "".join(f" RD_{t.upper()} = 0;" for t in sorted(p.row_lazy))
    row_start = [f"       {clear}  /* no lazy block of this row computed yet */"] if clear else []
    lines = _walk_lines(walk, row_start)
    sizes = "\n".join(f"    t += SSA_A(sizeof({c}) * (size_t)({cnt}));" for c, _, cnt in bufs)
    carve = "\n".join(
        f"    {c} *{name} = ({c} *)at; at += SSA_A(sizeof({c}) * (size_t)({cnt}));" for c, name, cnt in bufs
    )
    body = [
        f"/* {comment} */" if comment else "",
        "/* Generated by ssa_sim.vision.cgen; compile with -std=c99 -O3 -ffp-contract=off (no fast-math). */",
        _prelude(need | ({"peel"} if walk.peeled() else set())),
        cflight.helpers(p.flight, p.row_lazy) if p.flight else "",
    ]
    if debug_planes:
        body.append("float *ssa_debug_planes = NULL;")
    body.append(
        "/* Bytes of working memory ssa_segment_ws needs for a w x h image (0 if the size is invalid). */\n"
        "size_t ssa_workspace_bytes(int w, int h) {\n"
        "    if (w < 3 || h < 3) return 0;\n"
        "    const size_t n = (size_t)w * (size_t)h;\n"
        "    size_t t = 64;  /* room to align the start */\n"
        "    (void)n;\n"
        f"{sizes}\n"
        "    return t;\n"
        "}\n\n"
        "/* Segment with caller-owned working memory `ws` (ws_bytes >= ssa_workspace_bytes(w, h); any\n"
        "   alignment; one workspace per thread). No allocation. Returns 0, -2 (image below 3x3) or -3\n"
        "   (workspace too small). */\n"
        "int ssa_segment_ws(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out, void *ws, size_t ws_bytes) {\n"
        "    if (w < 3 || h < 3) return -2;\n"
        "    if (!ws || ws_bytes < ssa_workspace_bytes(w, h)) return -3;\n"
        "    const int n = w * h;\n"
        "    unsigned char *at = (unsigned char *)ws + ((64 - (size_t)((uintptr_t)ws & 63u)) & 63u);\n"
        "    (void)n; (void)at;\n"
        f"{carve}\n" + "\n".join(L) + "\n" + "\n".join(lines) + "\n    return 0;\n}\n\n"
        "/* Segment with working memory from malloc (one block per call). Returns 0, -1 if it could not be\n"
        "   allocated, -2 if the image is below 3x3. */\n"
        "int ssa_segment(const uint8_t *rgb, int w, int h, uint8_t *sky_out, float *uncert_out) {\n"
        "    size_t bytes = ssa_workspace_bytes(w, h);\n"
        "    if (bytes == 0) return -2;\n"
        "    void *ws = malloc(bytes);\n"
        "    if (!ws) return -1;\n"
        "    int rc = ssa_segment_ws(rgb, w, h, sky_out, uncert_out, ws, bytes);\n"
        "    free(ws);\n"
        "    return rc;\n"
        "}\n"
    )
    text = "\n".join(body)
    tabdef = ""
    if "tab(" in text:  # TAB[k] = (float)k / 255.0f, the numpy float32 division (a constant: thread-safe)
        tabdef = (
            "static const float TAB[256] = {"
            + ", ".join(c_float(v) for v in TAB)
            + "};\n#define tab(k) TAB[(k)]\n"
        )
    return text.replace("@TABDEF@", tabdef)


def _walk_lines(walk: Walk, row_start: list[str]) -> list[str]:
    """C lines of the row loop(s) of `walk`."""
    store = ["            sky_out[i] = (uint8_t)sky;", "            if (uncert_out) uncert_out[i] = unc;"]
    if walk.split is not None:
        cond, yes, no = walk.split
        return [
            f"    if ({cond}) {{  /* one value per frame: the frame walks one subtree */",
            *_walk_lines(yes, row_start),
            "    } else {",
            *_walk_lines(no, row_start),
            "    }",
        ]
    if walk.peel is None:
        lines = [
            "    for (int y = 0; y < h; ++y) {",
            *row_start,
            "        for (int x = 0; x < w; ++x) {",
            "            const int i = y * w + x;",
            "            int sky; float unc;",
            "            (void)i;",
            walk.body,
            *store,
            "        }",
            "    }",
        ]
    else:
        pe = walk.peel
        lines = [
            f"    /* {pe.comment} */",
            "    for (int y = 0; y < h; ++y) {",
            "        uint8_t *restrict so = sky_out + (size_t)y * (size_t)w;",
            f"        for (int x = 0; x < w; ++x) so[x] = {pe.sky};",
            "        if (uncert_out) {",
            "            float *restrict uo = uncert_out + (size_t)y * (size_t)w;",
            f"            for (int x = 0; x < w; ++x) uo[x] = {pe.unc};",
            "        }",
            "        for (int x = 0; x < w; ++x) {  /* where each pixel leaves the path, 0: it does not (vectorised) */",
            "            const int i = y * w + x;",
            "            (void)i;",
            f"            MASK[x] = (uint8_t)({pe.code});",
            "        }",
            "        memset(MASK + w, 0, 16);",
            *row_start,
        ]
        for j, (body_j, lazy_j) in enumerate(zip(pe.exits, pe.exit_lazy, strict=True), start=1):
            lines += [
                f"        for (int x0 = 0; x0 < w; x0 += 16) {{  /* pixels leaving at test {j}, by their bits */",
                f"            uint32_t bits = bits16(MASK + x0, {j});",
            ]
            if lazy_j:  # the subtree starts with a lazy test: its block, computed before the walk branches
                lines.append(f"            if (bits) {{ const int x = x0; {lazy_j} }}")
            lines += [
                "            while (bits) {",
                "                const int x = x0 + lowest_bit(bits);",
                "                bits &= bits - 1;",
                "                const int i = y * w + x;",
                "                int sky; float unc;",
                "                (void)i;",
                "\n".join("    " + ln for ln in body_j.split("\n")),
                *("    " + ln for ln in store),
                "            }",
                "        }",
            ]
        lines.append("    }")
    return lines
