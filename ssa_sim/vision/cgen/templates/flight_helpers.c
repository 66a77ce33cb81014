
/* Flight features (flight_features.py). Otsu threshold t and separability eta of a uint8 plane:
   integer histogram sums, the score (S n1 - N s1)^2 / (n1 n2) in double, the first maximum. */
static void histogram(const uint8_t *restrict p, int n, long long *restrict hist) {
    uint32_t h4[4][256];  /* four interleaved counts: no store-to-load stall on runs of equal values */
    memset(h4, 0, sizeof h4);
    int i = 0;
    for (; i + 4 <= n; i += 4) { h4[0][p[i]]++; h4[1][p[i + 1]]++; h4[2][p[i + 2]]++; h4[3][p[i + 3]]++; }
    for (; i < n; ++i) h4[0][p[i]]++;
    for (int v = 0; v < 256; ++v) hist[v] = (long long)h4[0][v] + h4[1][v] + h4[2][v] + h4[3][v];
}
static void otsu_stats(const long long *restrict hist, int n, int *t_out, double *eta_out) {
    long long N = n, S = 0, Q = 0;
    for (int v = 0; v < 256; ++v) { S += (long long)v * hist[v]; Q += (long long)v * v * hist[v]; }
    long long n1 = 0, s1 = 0;
    double best = -1.0;
    int t = -1;
    for (int v = 0; v < 256; ++v) {
        n1 += hist[v];
        s1 += (long long)v * hist[v];
        long long n2 = N - n1;
        if (n1 > 0 && n2 > 0) {
            double d = (double)(S * n1 - N * s1);
            double sc = d * d / ((double)n1 * (double)n2);
            if (sc > best) { best = sc; t = v; }
        }
    }
    if (t < 0) {  /* one value: t is it, eta 0 */
        int v = 0;
        while (v < 255 && hist[v] == 0) ++v;
        *t_out = v; *eta_out = 0.0;
        return;
    }
    *t_out = t;
    *eta_out = best / (double)(N * Q - S * S);
}
/* sorted(values)[k] from their histogram. */
static int order_stat(const long long *restrict hist, long long k) {
    long long cum = 0;
    for (int v = 0; v < 256; ++v) { cum += hist[v]; if (cum > k) return v; }
    return 255;
}
static inline int clampi(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
/* Exact (2r+1)^2 window sums of src (power 1) or src^2 (power 2), replicate border: running column
   sums down the rows, then `row` (box_row_R) along each row. col: 2 w + 2 r + 1 int32. */
