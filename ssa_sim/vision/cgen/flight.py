"""C99 code of the flight features 35-70 (recipes in features/spec.py), used by render.render.

Frame statistics (Otsu threshold and separability, top-row median, y8 percentiles) are integers or one
double per frame; window sums are exact int32 running sums with a replicate border; each feature plane
is then one double operation rounded to float32, as the numpy code does it, so they agree bit for bit.
"""

from __future__ import annotations

from ssa_sim.vision.cgen.source import c_double, template
from ssa_sim.vision.features import spec

CHANNEL = {"b": "B8", "y": "y8", "cb": "cb8", "d": "D8"}
# Features that are one value per frame: tested as a scalar, no plane.
CONSTANT = (*spec.PERCENTILE, *spec.OTSU_ETA, *spec.OTSU_STRAIGHT)

# A row of window sums with the radius a compile-time constant: the 2 R + 1 adds stay in registers and
# the x loop vectorises (a running sum is one serial add chain per row).
_BOX_ROW = """static void box_row_{r}(const int32_t *restrict c, int w, int32_t *restrict o) {{
    for (int x = 0; x < w; ++x) {{ int32_t s = c[x]; for (int j = 1; j <= {d}; ++j) s += c[x + j]; o[x] = s; }}
}}
"""


def helpers(tokens: set[str], row_lazy: set[str] = frozenset()) -> str:
    """templates/flight_helpers.c plus one box_row_R per window radius the tokens sum over (and box_row_at if needed)."""
    radii = sorted({int(t.rsplit("_", 1)[1]) // 2 for t in tokens if t.startswith(("sum_", "sq_"))})
    rows = "".join(_BOX_ROW.format(r=r, d=2 * r) for r in radii)
    full = any(is_sum(t) and t not in row_lazy for t in tokens)
    return (
        template("flight_helpers.c")
        + (
            "typedef void (*box_row_fn)(const int32_t *restrict colp, int w, int32_t *restrict o);\n"
            if radii
            else ""
        )
        + (template("box_sum.c") if full else "")
        + rows
        + (template("box_row_at.c") if row_lazy else "")
    )


def needs(fid: int) -> set[str]:
    """Flight intermediates of feature fid (tokens read by buffers / code)."""
    if fid in spec.OTSU_REL:
        c = spec.OTSU_REL[fid]
        return {f"ch_{c}", f"otsu_{c}"}
    if fid in spec.TOP_REL:
        c = spec.TOP_REL[fid]
        return {f"ch_{c}", f"top_{c}"}
    if fid in spec.PERCENTILE or fid == 44:
        return {"ch_y", "ypct"}
    if fid in spec.MEANS:
        c, k = spec.MEANS[fid]
        return {f"ch_{c}", f"sum_{c}_{k}"}
    if fid in spec.OTSU_MEANS:
        c, k = spec.OTSU_MEANS[fid]
        return {f"ch_{c}", f"sum_{c}_{k}", f"otsu_{c}"}
    if fid == 56:
        return {"ch_y", "sum_y_9", "sq_y_9"}
    if fid == 57:
        return {"ch_d"}
    if fid == 59:
        return {"ch_y", "sum_y_33"}
    if fid in spec.OTSU_ABOVE:
        c = spec.OTSU_ABOVE[fid]
        return {f"ch_{c}", f"otsu_{c}", f"above_{c}"}
    if fid in spec.OTSU_ETA:
        c = spec.OTSU_ETA[fid]
        return {f"ch_{c}", f"otsu_{c}"}
    if fid in spec.OTSU_HORIZON:
        c = spec.OTSU_HORIZON[fid]
        return {f"ch_{c}", f"otsu_{c}", f"hcol_{c}"}
    if fid in spec.OTSU_STRAIGHT:
        c = spec.OTSU_STRAIGHT[fid]
        return {f"ch_{c}", f"otsu_{c}", f"straight_{c}"}
    raise KeyError(f"no C code for feature {fid}")


def _with_hist(tokens: set[str]) -> set[str]:
    out = set(tokens)
    for t in tokens:
        if t.startswith("otsu_"):
            out.add("hist_" + t[5:])
        if t == "ypct":
            out.add("hist_y")
    return out


def _sorted(tokens: set[str]) -> list[str]:
    tokens = _with_hist(tokens)
    order = {
        "ch": 0,
        "hist": 1,
        "otsu": 1.5,
        "top": 2,
        "ypct": 3,
        "sum": 4,
        "sq": 5,
        "hcol": 6,
        "above": 7,
        "straight": 8,
    }
    return sorted(tokens, key=lambda t: (order[t.split("_")[0]], t))


def is_sum(token: str) -> bool:
    return token.startswith(("sum_", "sq_"))


def row_prepare(token: str) -> str:
    """C statement making row y of a row-lazy window sum (TOKEN_R) available, once per row."""
    kind, _, rest = token.partition("_")
    c, k = rest.rsplit("_", 1)
    r, up = int(k) // 2, token.upper()
    return (
        f"if (!RD_{up}) {{ box_row_at({CHANNEL[c]}, w, h, y, {r}, {1 if kind == 'sum' else 2}, {up}_R, {up}_C, box_row_{r},"
        f" &LAST_{up}); RD_{up} = 1; }}"
    )


def row_lazy_key(expr: str, row_lazy: set[str]) -> str:
    """A key expression at pixel i with the row-lazy sums read from their row buffers."""
    for t in row_lazy:
        expr = expr.replace(f"{t.upper()}[i]", f"{t.upper()}_R[x]")
    return expr


def buffers(tokens: set[str], row_lazy: set[str] = frozenset()) -> list[tuple[str, str, str]]:
    out = []
    if "ch_b" in tokens:
        out.append(("uint8_t", "B8", "n"))
    if "ch_d" in tokens:
        out.append(("uint8_t", "D8", "n"))
    sums = [t for t in _sorted(tokens) if t.startswith(("sum_", "sq_"))]
    if any(t not in row_lazy for t in sums):
        out.append(("int32_t", "BOXCOL", "2 * w + 2 * 16 + 1"))  # col and its padded copy; r <= 16
    for t in sums:
        if t in row_lazy:  # the row, and its own column sums (kept from row to row)
            out += [("int32_t", t.upper() + "_R", "w"), ("int32_t", t.upper() + "_C", "2 * w + 2 * 16 + 1")]
        else:
            out.append(("int32_t", t.upper(), "n"))
    for t in _sorted(tokens):
        if t.startswith("hcol_"):
            out += [("int32_t", t.upper(), "w"), ("int32_t", t.upper() + "_CNT", "w")]
        if t.startswith("above_"):
            out.append(("int16_t", t.upper(), "n"))
        if t.startswith("straight_"):
            out.append(("int32_t", t.upper() + "_CNT", "w"))
    return out


def code(tokens: set[str], row_lazy: set[str] = frozenset()) -> list[str]:
    """C statements computing the intermediates (after ycc), in dependency order (row-lazy sums: none)."""
    L = []
    for t in _sorted(tokens):
        kind, _, rest = t.partition("_")
        if t in row_lazy:
            continue
        if t == "ch_b":
            L.append("    for (int i = 0; i < n; ++i) B8[i] = rgb[3 * i + 2];")
        elif t == "ch_d":
            L.append(
                "    for (int i = 0; i < n; ++i) {\n"
                "        int r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];\n"
                "        int v = r > g ? r : g; v = v > b ? v : b;\n"
                "        int m = r < g ? r : g; m = m < b ? m : b;\n"
                "        D8[i] = (uint8_t)(v - m);\n    }"
            )
        elif kind == "ch":
            continue  # y8, cb8 come from ycc
        elif kind == "hist":
            L.append(f"    long long HIST_{rest}[256]; histogram({CHANNEL[rest]}, n, HIST_{rest});")
        elif kind == "otsu":
            L.append(
                f"    int OT_{rest}; double ETA_{rest}; otsu_stats(HIST_{rest}, n, &OT_{rest}, &ETA_{rest}); (void)ETA_{rest};"
            )
        elif kind == "top":
            den = spec.TOP_FRACTION_DEN
            L.append(
                f"    int TOP_{rest};\n    {{ int rows = h / {den} > 1 ? h / {den} : 1; long long th[256]; "
                f"histogram({CHANNEL[rest]}, rows * w, th); TOP_{rest} = order_stat(th, ((long long)rows * w - 1) / 2); }}"
            )
        elif t == "ypct":
            L.append(
                "    int P10 = order_stat(HIST_y, (10LL * (n - 1)) / 100), P50 = order_stat(HIST_y, (50LL * (n - 1)) / 100),"
                " P90 = order_stat(HIST_y, (90LL * (n - 1)) / 100);\n    (void)P10; (void)P50; (void)P90;"
            )
        elif kind == "sum":
            c, k = rest.rsplit("_", 1)
            L.append(
                f"    box_sum_rep({CHANNEL[c]}, w, h, {int(k) // 2}, 1, {t.upper()}, BOXCOL, box_row_{int(k) // 2});"
            )
        elif kind == "hcol":
            r = spec.HORIZON_COLS // 2
            cnt, out = f"{t.upper()}_CNT", t.upper()
            L.append(
                f"    for (int x = 0; x < w; ++x) {cnt}[x] = 0;\n"
                f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {cnt}[x] += {CHANNEL[rest]}[y * w + x] > OT_{rest};\n"
                f"    for (int x = 0; x < w; ++x) {{ int32_t s = 0; for (int d = -{r}; d <= {r}; ++d) s += {cnt}[clampi(x + d, w)]; {out}[x] = s; }}"
            )
        elif kind == "above":  # count of c8 <= t in the rows above, row by row (vectorises)
            A, src = t.upper(), CHANNEL[rest]
            L.append(
                f"    for (int x = 0; x < w; ++x) {A}[x] = 0;\n"
                f"    for (int y = 1; y < h; ++y) for (int x = 0; x < w; ++x)\n"
                f"        {A}[y * w + x] = (int16_t)({A}[(y - 1) * w + x] + ({src}[(y - 1) * w + x] <= OT_{rest}));"
            )
        elif kind == "straight":  # features/flight.py straight_line_rms: exact int64 sums, then doubles
            cnt, src = f"{t.upper()}_CNT", CHANNEL[rest]
            L.append(
                f"    double STR_{rest};\n    {{\n"
                f"        for (int x = 0; x < w; ++x) {cnt}[x] = 0;\n"
                f"        for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {cnt}[x] += {src}[y * w + x] > OT_{rest};\n"
                f"        long long N = w, sx = N * (N - 1) / 2, sxx = (N - 1) * N * (2 * N - 1) / 6, sc = 0, sxc = 0, scc = 0;\n"
                f"        for (int x = 0; x < w; ++x) {{ long long v = {cnt}[x]; sc += v; sxc += x * v; scc += v * v; }}\n"
                f"        long long d = N * sxx - sx * sx, p = N * sxc - sx * sc, q = N * scc - sc * sc;\n"
                f"        double r2 = d == 0 ? 0.0 : ((double)q - (double)p * (double)p / (double)d) / ((double)N * (double)N);\n"
                f"        STR_{rest} = sqrt(r2 > 0.0 ? r2 : 0.0) / (double)h;\n    }}"
            )
        elif kind == "sq":
            c, k = rest.rsplit("_", 1)
            L.append(
                f"    box_sum_rep({CHANNEL[c]}, w, h, {int(k) // 2}, 2, {t.upper()}, BOXCOL, box_row_{int(k) // 2});"
            )
    return L


def _lut_plane(src: str, ref: str, out: str) -> str:
    return (
        f"    {{\n        float lut[256];\n        for (int k = 0; k < 256; ++k) lut[k] = (float)((double)(k - {ref}) / 255.0);\n"
        f"        for (int i = 0; i < n; ++i) {out}[i] = lut[{src}[i]];\n    }}"
    )


def constant_expr(fid: int) -> str:
    """C float expression of a per-frame feature (CONSTANT)."""
    if fid in spec.PERCENTILE:
        return f"(float)((double)P{spec.PERCENTILE[fid]} / 255.0)"
    if fid in spec.OTSU_STRAIGHT:
        return f"(float)STR_{spec.OTSU_STRAIGHT[fid]}"
    return f"(float)ETA_{spec.OTSU_ETA[fid]}"


def plane_code(fid: int, out: str) -> str:
    loop = "    for (int i = 0; i < n; ++i) "
    if fid in spec.OTSU_REL:
        c = spec.OTSU_REL[fid]
        return _lut_plane(CHANNEL[c], f"OT_{c}", out)
    if fid in spec.TOP_REL:
        c = spec.TOP_REL[fid]
        return _lut_plane(CHANNEL[c], f"TOP_{c}", out)
    if fid == 44:
        return _lut_plane("y8", "P90", out)
    if fid in spec.MEANS:
        c, k = spec.MEANS[fid]
        return f"{loop}{out}[i] = (float)((double)SUM_{c.upper()}_{k}[i] / {c_double(k * k * 255.0)});"
    if fid in spec.OTSU_MEANS:
        c, k = spec.OTSU_MEANS[fid]
        return f"{loop}{out}[i] = (float)((double)((long long)SUM_{c.upper()}_{k}[i] - {k * k}LL * OT_{c}) / {c_double(k * k * 255.0)});"
    if fid == 56:
        return (
            f"{loop}{{\n        long long s1 = SUM_Y_9[i], num = 81LL * SQ_Y_9[i] - s1 * s1;\n"
            f"        {out}[i] = (float)sqrt((double)num / {c_double(81.0 * 81.0 * 255.0 * 255.0)});\n    }}"
        )
    if fid == 57:
        return f"{loop}{out}[i] = (float)((double)D8[i] / 255.0);"
    if fid == 59:
        return f"{loop}{out}[i] = (float)((double)(1089 * (int32_t)y8[i] - SUM_Y_33[i]) / {c_double(1089 * 255.0)});"
    if fid in spec.OTSU_ABOVE:
        return f"{loop}{out}[i] = (float)((double)ABOVE_{spec.OTSU_ABOVE[fid].upper()}[i] / (double)h);"
    if fid in spec.OTSU_HORIZON:
        c = spec.OTSU_HORIZON[fid]
        k = spec.HORIZON_COLS
        return (
            f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x)\n"
            f"        {out}[y * w + x] = (float)((double)(HCOL_{c.upper()}[x] - {k} * y) / ({float(k).hex()} * (double)h));"
        )
    raise KeyError(fid)


def key(fid: int) -> tuple[str, str, str, str]:
    """Every per-pixel flight feature is a non-decreasing function f of an exact integer key: the tree tests
    key <= bound, the bound found once per frame by bisection on f (its C expression in `k`). Returns (C key
    at pixel i / (x, y), smallest key, largest key, f(k) as the float32 the numpy code computes)."""
    if fid in spec.OTSU_REL or fid in spec.TOP_REL or fid == 44:
        if fid == 44:
            c, ref = "y", "P90"
        elif fid in spec.OTSU_REL:
            c = spec.OTSU_REL[fid]
            ref = f"OT_{c}"
        else:
            c = spec.TOP_REL[fid]
            ref = f"TOP_{c}"
        return f"{CHANNEL[c]}[i]", "0", "255", f"(float)((double)(k - {ref}) / 255.0)"
    if fid in spec.MEANS:
        c, w = spec.MEANS[fid]
        return (
            f"SUM_{c.upper()}_{w}[i]",
            "0",
            str(w * w * 255),
            f"(float)((double)k / {c_double(w * w * 255.0)})",
        )
    if fid in spec.OTSU_MEANS:
        c, w = spec.OTSU_MEANS[fid]
        return (
            f"SUM_{c.upper()}_{w}[i]",
            "0",
            str(w * w * 255),
            f"(float)((double)(k - {w * w}LL * OT_{c}) / {c_double(w * w * 255.0)})",
        )
    if fid == 56:
        return (
            "(81 * SQ_Y_9[i] - SUM_Y_9[i] * SUM_Y_9[i])",
            "0",
            str(81 * 81 * 255 * 255),
            f"(float)sqrt((double)k / {c_double(81.0 * 81.0 * 255.0 * 255.0)})",
        )
    if fid == 57:
        return "D8[i]", "0", "255", "(float)((double)k / 255.0)"
    if fid == 59:
        return (
            "(1089 * (int32_t)y8[i] - SUM_Y_33[i])",
            str(-1089 * 255),
            str(1089 * 255),
            f"(float)((double)k / {c_double(1089 * 255.0)})",
        )
    if fid in spec.OTSU_ABOVE:
        return f"ABOVE_{spec.OTSU_ABOVE[fid].upper()}[i]", "0", "h", "(float)((double)k / (double)h)"
    if fid in spec.OTSU_HORIZON:
        c, n = spec.OTSU_HORIZON[fid], spec.HORIZON_COLS
        return (
            f"(HCOL_{c.upper()}[x] - {n} * y)",
            f"(-{n}LL * h)",
            f"({n}LL * h)",
            f"(float)((double)k / ({float(n).hex()} * (double)h))",
        )
    raise KeyError(fid)


def bound_code(name: str, fid: int, thr_literal: str) -> str:
    """C block setting `int name` to the largest key k with f(k) <= threshold (smallest key - 1 if none).
    Every key range fits an int (at most 81^2 255^2 or +-9 H), so the walk and masks compare in 32 bits."""
    _, lo, hi, f = key(fid)
    return (
        f"    int {name};\n"
        f"    {{   /* feature {fid} <= {thr_literal}: largest key k with f(k) <= t (f non-decreasing) */\n"
        f"        long long lo = {lo}, hi = {hi}, k = lo;\n"
        f"        if (!({f} <= {thr_literal})) {name} = (int)(lo - 1);\n"
        f"        else {{\n"
        f"            while (lo < hi) {{ k = lo + (hi - lo + 1) / 2; if ({f} <= {thr_literal}) lo = k; else hi = k - 1; }}\n"
        f"            {name} = (int)lo;\n"
        f"        }}\n"
        f"    }}"
    )
