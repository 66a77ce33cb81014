
static void box_sum_rep(const uint8_t *restrict src, int w, int h, int r, int power, int32_t *restrict out, int32_t *restrict col,
                        box_row_fn row) {
    int32_t *restrict colp = col + w;  /* w + 2 r + 1 more int32 (BOXCOL holds both) */
    for (int x = 0; x < w; ++x) {
        int32_t s = 0;
        for (int dy = -r; dy <= r; ++dy) { int32_t v = src[clampi(dy, h) * w + x]; s += power == 1 ? v : v * v; }
        col[x] = s;
    }
    for (int y = 0; y < h; ++y) {
        int32_t *o = out + (size_t)y * (size_t)w;
        /* col padded by replicate into colp: the row's window sums without index clamps */
        for (int x = 0; x < r; ++x) { colp[x] = col[0]; colp[r + w + x] = col[w - 1]; }
        memcpy(colp + r, col, sizeof(int32_t) * (size_t)w);
        row(colp, w, o);
        if (y + 1 < h) {
            const uint8_t *a = src + (size_t)clampi(y + r + 1, h) * (size_t)w, *b = src + (size_t)clampi(y - r, h) * (size_t)w;
            if (power == 1) for (int x = 0; x < w; ++x) col[x] += (int32_t)a[x] - (int32_t)b[x];
            else for (int x = 0; x < w; ++x) col[x] += (int32_t)a[x] * a[x] - (int32_t)b[x] * b[x];
        }
    }
}
