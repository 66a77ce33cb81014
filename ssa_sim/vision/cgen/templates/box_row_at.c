
/* Row y of a window-sum plane alone (box_sum_rep's numbers): the 2 r + 1 rows' column sums, then `row`.
   For window features only some pixels' walks reach: computed for the rows where one does. */
static void box_row_at(const uint8_t *restrict src, int w, int h, int y, int r, int power, int32_t *restrict out,
                       int32_t *restrict col, box_row_fn row, int *last) {
    int32_t *restrict colp = col + w;
    if (*last == y - 1) {  /* the column sums of row y - 1 are in col: move them down one row */
        const uint8_t *a = src + (size_t)clampi(y + r, h) * (size_t)w, *b = src + (size_t)clampi(y - r - 1, h) * (size_t)w;
        if (power == 1) for (int x = 0; x < w; ++x) col[x] += (int32_t)a[x] - (int32_t)b[x];
        else for (int x = 0; x < w; ++x) col[x] += (int32_t)a[x] * a[x] - (int32_t)b[x] * b[x];
    } else {
        for (int x = 0; x < w; ++x) col[x] = 0;
        for (int dy = -r; dy <= r; ++dy) {
            const uint8_t *restrict s = src + (size_t)clampi(y + dy, h) * (size_t)w;
            if (power == 1) for (int x = 0; x < w; ++x) col[x] += s[x];
            else for (int x = 0; x < w; ++x) col[x] += (int32_t)s[x] * s[x];
        }
    }
    *last = y;
    for (int x = 0; x < r; ++x) { colp[x] = col[0]; colp[r + w + x] = col[w - 1]; }
    memcpy(colp + r, col, sizeof(int32_t) * (size_t)w);
    row(colp, w, out);
}
