"""C of the whole-image float plane of each feature 1-34 (35-70: cgen/flight.py), for `render`."""

from __future__ import annotations

from ssa_sim.vision.cgen import flight as cflight
from ssa_sim.vision.cgen.source import c_float
from ssa_sim.vision.features.spec import FEATURE_NAMES, FISHER_WEIGHTS


def _fisher_code(name: str, out: str) -> str:
    chans, weights, bias = FISHER_WEIGHTS[name]
    # (float)k / 255.0f is TAB[k] exactly; dividing (vectorised) is faster here than gathering TAB.
    src = {
        "r": "((float)rgb[3 * i] / 255.0f)",
        "g": "((float)rgb[3 * i + 1] / 255.0f)",
        "b": "((float)rgb[3 * i + 2] / 255.0f)",
        "h": "Hh[i]",
        "s": "Ss[i]",
        "v": "Vv[i]",
        "y": "((float)y8[i] / 255.0f)",
        "cb": "((float)cb8[i] / 255.0f)",
        "cr": "((float)cr8[i] / 255.0f)",
    }
    lines = [
        "    for (int i = 0; i < n; ++i) {",
        f"        float f = {c_float(weights[0])} * {src[chans[0]]};",
    ]
    for c, w in zip(chans[1:], weights[1:], strict=True):
        lines.append(f"        f = f + {c_float(w)} * {src[c]};")
    lines.append(f"        {out}[i] = f + {c_float(bias)};")
    lines.append("    }")
    return "\n".join(lines)


def plane_code(i: int, out: str) -> str:
    """C statements filling the float plane `out` with feature i (the numpy arithmetic, in its order)."""
    loop = "    for (int i = 0; i < n; ++i) "
    if i in (1, 2, 3):
        return f"{loop}{out}[i] = tab(rgb[3 * i + {i - 1}]);"
    if i in (4, 5, 6):
        return f"    memcpy({out}, {['Hh', 'Ss', 'Vv'][i - 4]}, sizeof(float) * (size_t)n);"
    if i in (7, 8, 9):
        return f"{loop}{out}[i] = tab({['y8', 'cb8', 'cr8'][i - 7]}[i]);"
    if i == 10:
        return f"{loop}{out}[i] = (float)((double)S1[i] / 6375.0);"
    if i in (11, 12):  # var = Q / 40640625 in double, as the numpy code
        expr = (
            "sqrt((double)Q[i] / 40640625.0)" if i == 11 else "1.0 - 1.0 / (1.0 + (double)Q[i] / 40640625.0)"
        )
        return f"{loop}{out}[i] = (float)({expr});"
    if i == 13:
        return (
            f"{loop}{{\n        double s1 = (double)S1[i], s2 = (double)S2[i], s3 = (double)S3[i];\n"
            f"        double num = 625.0 * s3 - 75.0 * s1 * s2 + 2.0 * (s1 * s1 * s1);\n"
            f"        {out}[i] = (float)(num / 259083984375.0);\n    }}"
        )
    if i == 17:
        return f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {out}[y * w + x] = (float)y / (float)h;"
    if i == 18:
        return f"{loop}{out}[i] = tab(DX8[i]);"
    if i == 19:
        return f"{loop}{out}[i] = tab(DY8[i]);"
    if i == 20:
        return (
            f"    {{\n        float lut[511];\n        for (int k = 0; k < 511; ++k) lut[k] = (float)k / 255.0f;\n"
            f"        {loop}{out}[i] = lut[DX8[i] + DY8[i]];\n    }}"
        )
    if i == 21:
        return (
            f"    {{\n        int top = 0;\n        for (int i = 0; i < n; ++i) {{ int g = DX8[i] + DY8[i]; if (g > top) top = g; }}\n"
            f"        float lut[511];\n        for (int k = 0; k < 511; ++k) lut[k] = top == 0 ? 0.0f : (float)k / (float)top;\n"
            f"        {loop}{out}[i] = lut[DX8[i] + DY8[i]];\n    }}"
        )
    if i in (22, 23, 24):
        ax = "J[y * w + refl(x - 1, w)] - J[y * w + refl(x + 1, w)]"
        ay = "J[refl(y - 1, h) * w + x] - J[refl(y + 1, h) * w + x]"
        expr = {22: ax, 23: ay, 24: f"fabsf({ax}) + fabsf({ay})"}[i]
        return f"    for (int y = 0; y < h; ++y) for (int x = 0; x < w; ++x) {out}[y * w + x] = {expr};"
    if i in (25, 26):
        pv = "p75" if i == 25 else "p0"
        return (
            f"    {{\n        float lut[256];\n        for (int k = 0; k < 256; ++k) lut[k] = (float)k / (float)({pv} > 1 ? {pv} : 1);\n"
            f"        {loop}{out}[i] = lut[y8[i]];\n    }}"
        )
    if i in (27, 28):
        if i == 27:
            fin = "(float)(a * c - b * b - 0.04 * (a + c) * (a + c))"
        else:
            fin = "(float)((a * 0.5 + c * 0.5) - sqrt((a * 0.5 - c * 0.5) * (a * 0.5 - c * 0.5) + b * b))"
        return f"""    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {{   /* 3x3 sums of the Sobel products (reflect-101) */
            long sxx = 0, sxy = 0, syy = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {{
                    int j = refl(y + dy, h) * w + refl(x + dx, w);
                    sxx += PXX[j]; sxy += PXY[j]; syy += PYY[j];
                }}
            double a = (double)sxx / 9363600.0, b = (double)sxy / 9363600.0, c = (double)syy / 9363600.0;
            {out}[y * w + x] = {fin};
        }}"""
    if i == 29:
        return f"{loop}{{ float dcb = tab(cb8[i]) - 0.5f, dcr = tab(cr8[i]) - 0.5f; {out}[i] = dcb * dcb + dcr * dcr; }}"
    if 30 <= i <= 34:
        return _fisher_code(FEATURE_NAMES[i], out)
    return cflight.plane_code(i, out)
