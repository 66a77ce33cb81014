
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#if defined(__SSE2__) && !defined(SSA_NO_SIMD)
#include <emmintrin.h>
#define SSA_SSE2 1
#else
#define SSA_SSE2 0
#endif

static inline int refl(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }
@TABDEF@/* Workspace buffers start on 64-byte boundaries. */
#define SSA_A(x) (((size_t)(x) + (size_t)63) & ~(size_t)63)

/*@ycc*/
/* OpenCV / JPEG integer RGB -> YCbCr (features.py recipe 7-9), in 16-bit lanes. With 4899 = 64*76 + 35,
   9617 = 64*150 + 17, 1868 = 64*29 + 12 the sum s = 4899 r + 9617 g + 1868 b + 8192 is 64 hi + lo with
   hi = 76 r + 150 g + 29 b <= 65025 and lo = 35 r + 17 g + 12 b + 8192 < 2^15, so
   y = s >> 14 = (hi + (lo >> 6)) >> 8 (< 2^16 throughout). Likewise, for d = r - y (or b - y) in
   [-255, 255], (d * 11682 + 8192) >> 14 = (91 d + ((34 d + 8192) >> 7)) >> 7 (11682 = 128*91 + 34) and
   (d * 9241 + 8192) >> 14 = (72 d + ((25 d + 8192) >> 7)) >> 7 (9241 = 128*72 + 25), all in int16 with
   arithmetic (floor) shifts: every value is the exact integer of the 32-bit recipe (the tests compare
   all 2^24 colours). cr = clamp(128 + that, 0, 255), cb likewise. */
static void ycc_block(const uint8_t *restrict R, const uint8_t *restrict G, const uint8_t *restrict B, int m,
                      uint8_t *restrict y8, uint8_t *restrict cb8, uint8_t *restrict cr8) {
    for (int j = 0; j < m; ++j) {
        uint16_t r = R[j], g = G[j], b = B[j];
        uint16_t hi = (uint16_t)(76 * r + 150 * g + 29 * b);
        uint16_t lo = (uint16_t)(35 * r + 17 * g + 12 * b + 8192);
        uint16_t y = (uint16_t)((uint16_t)(hi + (lo >> 6)) >> 8);
        int16_t dr = (int16_t)((int16_t)r - (int16_t)y), db = (int16_t)((int16_t)b - (int16_t)y);
        int16_t cr = (int16_t)(128 + (int16_t)((int16_t)(91 * dr + ((int16_t)(34 * dr + 8192) >> 7)) >> 7));
        int16_t cb = (int16_t)(128 + (int16_t)((int16_t)(72 * db + ((int16_t)(25 * db + 8192) >> 7)) >> 7));
        cr = cr < 0 ? 0 : (cr > 255 ? 255 : cr);
        cb = cb < 0 ? 0 : (cb > 255 ? 255 : cb);
        y8[j] = (uint8_t)y;
        cr8[j] = (uint8_t)cr;
        cb8[j] = (uint8_t)cb;
    }
}
/* RGB de-interleaving, in blocks. Plain C, and on x86-64 (whose baseline includes SSE2; no -march
   flag needed) the SSE2 byte-unpack sequence OpenCV uses (v_load_deinterleave), which compilers do not
   find by themselves. Define SSA_NO_SIMD to build the plain C path only (tested bit-exact too). */
static void deinterleave(const uint8_t *restrict p, int m, uint8_t *restrict R, uint8_t *restrict G, uint8_t *restrict B) {
    int j = 0;
#if SSA_SSE2
    for (; j + 16 <= m; j += 16) {
        const uint8_t *q = p + 3 * j;
        __m128i t00 = _mm_loadu_si128((const __m128i *)q);
        __m128i t01 = _mm_loadu_si128((const __m128i *)(q + 16));
        __m128i t02 = _mm_loadu_si128((const __m128i *)(q + 32));
        __m128i t10 = _mm_unpacklo_epi8(t00, _mm_unpackhi_epi64(t01, t01));
        __m128i t11 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t00, t00), t02);
        __m128i t12 = _mm_unpacklo_epi8(t01, _mm_unpackhi_epi64(t02, t02));
        __m128i t20 = _mm_unpacklo_epi8(t10, _mm_unpackhi_epi64(t11, t11));
        __m128i t21 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t10, t10), t12);
        __m128i t22 = _mm_unpacklo_epi8(t11, _mm_unpackhi_epi64(t12, t12));
        __m128i t30 = _mm_unpacklo_epi8(t20, _mm_unpackhi_epi64(t21, t21));
        __m128i t31 = _mm_unpacklo_epi8(_mm_unpackhi_epi64(t20, t20), t22);
        __m128i t32 = _mm_unpacklo_epi8(t21, _mm_unpackhi_epi64(t22, t22));
        _mm_storeu_si128((__m128i *)(R + j), _mm_unpacklo_epi8(t30, _mm_unpackhi_epi64(t31, t31)));
        _mm_storeu_si128((__m128i *)(G + j), _mm_unpacklo_epi8(_mm_unpackhi_epi64(t30, t30), t32));
        _mm_storeu_si128((__m128i *)(B + j), _mm_unpacklo_epi8(t31, _mm_unpackhi_epi64(t32, t32)));
    }
#endif
    for (; j < m; ++j) { R[j] = p[3 * j]; G[j] = p[3 * j + 1]; B[j] = p[3 * j + 2]; }
}
static void ycc_planes(const uint8_t *restrict rgb, int n, uint8_t *restrict y8, uint8_t *restrict cb8, uint8_t *restrict cr8) {
    enum { BLK = 256 };
    uint8_t R[BLK], G[BLK], B[BLK];
    for (int i0 = 0; i0 < n; i0 += BLK) {
        int m = n - i0 < BLK ? n - i0 : BLK;
        deinterleave(rgb + 3 * (size_t)i0, m, R, G, B);
        ycc_block(R, G, B, m, y8 + i0, cb8 + i0, cr8 + i0);
    }
}

/*@hsv*/
/* HSV from integers (recipe 4-6): H as a fraction of the circle. */
static void hsv_planes(const uint8_t *rgb, int n, float *H, float *S, float *V) {
    for (int i = 0; i < n; ++i) {
        int r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
        int v = r > g ? r : g; v = v > b ? v : b;
        int m = r < g ? r : g; m = m < b ? m : b;
        int d = v - m;
        V[i] = tab(v);
        if (d == 0) { H[i] = 0.0f; S[i] = 0.0f; continue; }
        int num;
        if (v == r) num = g - b;
        else if (v == g) num = 2 * d + (b - r);
        else num = 4 * d + (r - g);
        if (num < 0) num += 6 * d;
        H[i] = (float)num / (float)(6 * d);
        S[i] = (float)d / (float)v;
    }
}

/*@pad2*/
/* y8 padded by p pixels with reflect-101 borders. */
static void pad_u8(const uint8_t *src, int w, int h, int p, uint8_t *dst) {
    int pw = w + 2 * p;
    for (int y = -p; y < h + p; ++y) {
        const uint8_t *row = src + refl(y, h) * w;
        uint8_t *out = dst + (y + p) * pw;
        memcpy(out + p, row, (size_t)w);
        for (int x = 1; x <= p; ++x) { out[p - x] = row[refl(-x, w)]; out[p + w - 1 + x] = row[refl(w - 1 + x, w)]; }
    }
}

/*@s1*/
/* 5x5 window sums of the padded grey image raised to `power` (exact integers): running column sums
   down the rows, then 5-wide horizontal sums (both loops vectorise). `col` is pw = w + 4 int32. */
static void window_sums(const uint8_t *restrict P, int w, int h, int power, int32_t *restrict out, int32_t *restrict col) {
    int pw = w + 4;
    int32_t pv[256];
    for (int v = 0; v < 256; ++v) pv[v] = power == 1 ? v : (power == 2 ? v * v : v * v * v);
    for (int x = 0; x < pw; ++x) col[x] = 0;
    for (int k = 0; k < 4; ++k)
        for (int x = 0; x < pw; ++x) col[x] += pv[P[k * pw + x]];
    for (int y = 0; y < h; ++y) {
        const uint8_t *add = P + (y + 4) * pw;
        for (int x = 0; x < pw; ++x) col[x] += pv[add[x]];
        int32_t *o = out + y * w;
        for (int x = 0; x < w; ++x) o[x] = col[x] + col[x + 1] + col[x + 2] + col[x + 3] + col[x + 4];
        const uint8_t *sub = P + y * pw;
        for (int x = 0; x < pw; ++x) col[x] -= pv[sub[x]];
    }
}

/*@rtex*/
/* Feature 16 for the pixels x0 .. x0 + 15 (clipped to w) of row y: T = sum over the 24 neighbours of
   |y8 - y8_centre| on the padded grey image (the centre term is |c - c| = 0). The sum of one pixel stays
   in a register (max 24 * 255 = 6120) and the x loop vectorises over contiguous loads of the 5 rows. */
static void block_texture(const uint8_t *restrict P, int w, int y, int x0, uint16_t *restrict T) {
    const int pw = w + 4, m = w - x0 < 16 ? w - x0 : 16;
    const uint8_t *restrict c0 = P + (size_t)(y + 2) * (size_t)pw + 2 + x0;
    const uint8_t *restrict r[5] = {c0 - 2 * pw, c0 - pw, c0, c0 + pw, c0 + 2 * pw};
    uint16_t *restrict acc = T + x0;
    for (int x = 0; x < m; ++x) {
        const int c = c0[x];
        unsigned s = 0;
        for (int k = 0; k < 5; ++k) {
            const uint8_t *restrict q = r[k] + x;
            int d0 = q[-2] - c, d1 = q[-1] - c, d2 = q[0] - c, d3 = q[1] - c, d4 = q[2] - c;
            s += (unsigned)(d0 < 0 ? -d0 : d0) + (unsigned)(d1 < 0 ? -d1 : d1) + (unsigned)(d2 < 0 ? -d2 : d2)
               + (unsigned)(d3 < 0 ? -d3 : d3) + (unsigned)(d4 < 0 ? -d4 : d4);
        }
        acc[x] = (uint16_t)s;
    }
}

/*@rbins*/
/* Packed 10-bin histograms of 5x5 windows. OH[v] = 1 << (5 b(v)), b(v) = min((10 v) / 255, 9), so a
   window's sum of OH holds every bin count c_b (<= 25 < 32) in its own 5-bit field (... >> (5 b) & 31).
   block_cols: the 5-row column sums of row y for the windows of pixels x0 .. x0 + 15 (padded columns
   x0 .. x0 + 19, clipped); window_bins: the window of pixel x (5 column sums). */
static const uint64_t OH[256] = {@OH@};
static void block_cols(const uint8_t *restrict P, int w, int y, int x0, uint64_t *restrict col) {
    const int pw = w + 4, e = (w - x0 < 16 ? w : x0 + 16) + 4;
    const uint8_t *restrict r0 = P + (size_t)y * (size_t)pw;
    for (int x = x0; x < e; ++x)
        col[x] = OH[r0[x]] + OH[r0[x + pw]] + OH[r0[x + 2 * pw]] + OH[r0[x + 3 * pw]] + OH[r0[x + 4 * pw]];
}
static inline uint64_t window_bins(const uint64_t *col, int x) { return col[x] + col[x + 1] + col[x + 2] + col[x + 3] + col[x + 4]; }

/*@ru*/
/* Feature 14's integer key at one pixel: U = sum_b c_b^2 (<= 625); SQ2[v] = (v & 31)^2 + (v >> 5)^2
   squares two 5-bit counts at once. */
static const uint16_t SQ2[1024] = {@SQ2@};
static inline int uniformity_at(const uint64_t *col, int x) {
    uint64_t k = window_bins(col, x);
    return SQ2[k & 1023u] + SQ2[(k >> 10) & 1023u] + SQ2[(k >> 20) & 1023u] + SQ2[(k >> 30) & 1023u] + SQ2[(k >> 40) & 1023u];
}

/*@re*/
/* Feature 15 at one pixel: f32 of the double sum over bins 0..9 in order of h[c_b] (features.py). */
static const double ENT[26] = {@ENT@};
static inline float entropy_at(const uint64_t *col, int x) {
    uint64_t k = window_bins(col, x);
    double acc = 0.0;
    for (int b = 0; b < 10; ++b) acc += ENT[(k >> (5 * b)) & 31u];
    return (float)acc;
}
/*@peel*/
/* Bit b set where m[b] == j, b = 0..15; and the index of the lowest set bit: the peeled walk visits the
   pixels of one exit by their bits (no per-pixel skip branch to mispredict). */
static inline uint32_t bits16(const uint8_t *m, int j) {
#if SSA_SSE2
    return (uint32_t)_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128((const __m128i *)m), _mm_set1_epi8((char)j)));
#else
    uint32_t b = 0;
    for (int k = 0; k < 16; ++k) b |= (uint32_t)(m[k] == j) << k;
    return b;
#endif
}
static inline int lowest_bit(uint32_t v) {
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz(v);
#else
    int n = 0;
    while (!(v & 1u)) { v >>= 1; ++n; }
    return n;
#endif
}
