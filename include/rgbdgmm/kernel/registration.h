/* rgbdgmm/kernel/registration.h - depth-to-colour registration, one pixel at
 * a time, in the dialect of compat.h (C++17 and OpenCL C 1.2 compile this
 * very text; results agree bit for bit).
 *
 * The host (rgbdgmm::Registration, registration.hpp) computes once, in
 * double, and hands every backend the same float bits:
 *   - rgbdgmm_reg_params: translation (mm), colour intrinsics and
 *     distortion, a field-of-view bound, crack-fill tolerances;
 *   - dir_x, dir_y, dir_z (depth grid): R * (rx, ry, 1), the depth pixel's
 *     undistorted ray (rx, ry) = (X/Z, Y/Z) already rotated into the colour
 *     camera. A sample of depth z (mm) is then at z * dir + t there: three
 *     multiply-adds, no undistortion iterations, no matrix product per
 *     frame. NaN in a plane marks a pixel that is never mapped.
 *
 * Passes and buffers (Nd = depth_width*depth_height depth pixels, Nc =
 * colour_width*colour_height colour pixels; index i = y*width + x):
 *
 *   0. host fill   zkey[Nc] = winner[Nc] = RGBDGMM_REG_NONE
 *   1. scatter(i)  per depth pixel (rgbdgmm_reg_sample, rgbdgmm_reg_lower):
 *                  project; target[i] = colour index or RGBDGMM_REG_NONE;
 *                  zbits[i] = bits of the sample's depth in the colour camera
 *                  (float Zc mm > 0; RGBDGMM_REG_NONE with no target); atomic
 *                  min(zkey[target], zbits).
 *   2. claim(i)    per depth pixel: if zkey[target[i]] == zbits[i], atomic
 *                  min(winner[target], i).
 *   3. resolve(x,y) per colour pixel: the source colour pixel s is the pixel
 *                  itself, or with crack fill on an empty pixel, a neighbour
 *                  (rgbdgmm_reg_crack_source); depth = float(zkey[s]),
 *                  label = label_in[winner[s]], margin = margin_in[winner[s]];
 *                  no source: depth 0, label 0, margin
 *                  RGBDGMM_MARGIN_NO_READING. Reads only the
 *                  buffers of passes 1-2, so the crack fill is a pure
 *                  function of them.
 * Each pass must finish before the next starts (one kernel launch each, or
 * a join of the threads). Registering depth alone skips pass 2 and uses
 * rgbdgmm_reg_resolve_depth.
 *
 * Why two atomic passes instead of one packed key: a positive float's bit
 * pattern read as an unsigned integer orders exactly like the float, so
 * pass 1 keeps the nearest sample at full float precision (no depth
 * quantisation, and no limit on the image size such as packing a pixel
 * index next to a depth in 32 bits would impose; OpenCL 1.2 has no portable
 * 64-bit atomics). Pass 2 breaks exact depth ties by the smallest depth-pixel
 * index and, since the index names the source pixel, pass 3 gathers the label
 * and margin of the very sample that won. Every step is a minimum or a pure
 * function, so the result does not depend on the order in which pixels are
 * processed. A single-threaded loop in ascending i may fuse passes 1 and 2
 * (update the winner whenever the key strictly decreases): same result. The
 * CPU backends, and the OpenCL backend on a CPU device, do so per band of
 * colour rows, without atomics (rgbdgmm_reg_row_range and
 * rgbdgmm_reg_nearest_band after pass 1's samples).
 */
#ifndef RGBDGMM_KERNEL_REGISTRATION_H
#define RGBDGMM_KERNEL_REGISTRATION_H

#include "atomic.h"
#include "compat.h"

#ifndef __OPENCL_C_VERSION__
#include <cstring>
#endif

/* "No sample": initial value of zkey and winner, and the target of a depth
 * pixel that lands nowhere. Larger than the bits of any finite float. */
#define RGBDGMM_REG_NONE 0xFFFFFFFFu

/* Samples projected per block (rgbdgmm_reg_sample_range): a loop of this
 * constant count without branches, which the host's compiler and the
 * device's (one block per work-item of the banded sample stage) vectorise. */
#define RGBDGMM_REG_SAMPLES 16

/* Distance between two bands' spare slots past the image (in zkey and
 * winner; rgbdgmm_reg_nearest_band): one 64-byte cache line of u32, so bands
 * on different threads never contend for one line. */
#define RGBDGMM_REG_SPARE_STRIDE 16

/* Every member is 4 bytes (int or float), so the struct has one layout in
 * C++ and OpenCL C and can be passed by value as a kernel argument. Kernels
 * take a pointer to a private copy (in OpenCL: the address of the by-value
 * argument). Built by rgbdgmm::Registration; do not fill it by hand unless
 * you mirror registration.hpp's derivation exactly. */
typedef struct rgbdgmm_reg_params {
    int depth_width, depth_height;
    int colour_width, colour_height;
    /* Depth camera -> colour camera translation in mm (the rotation is in
     * the dir_* planes). */
    float tx_mm, ty_mm, tz_mm;
    /* Colour camera. */
    float fx, fy, cx, cy;
    float k1, k2, p1, p2, k3;
    /* Samples whose normalised radius^2 in the colour camera exceeds this are
     * dropped before distortion: outside the field of view the distortion
     * polynomial may fold back into the image. */
    float max_r2;
    /* Crack fill bridges two opposite neighbours a, b when
     * |a - b| <= crack_abs_mm + crack_rel * min(a, b). */
    float crack_abs_mm, crack_rel;
} rgbdgmm_reg_params;

/* ---- bit casts (a positive float orders like its bits as unsigned) ---- */
#ifdef __OPENCL_C_VERSION__
RGBDGMM_INLINE rgbdgmm_u32 rgbdgmm_reg_float_bits(float f) { return as_uint(f); }
RGBDGMM_INLINE float rgbdgmm_reg_bits_float(rgbdgmm_u32 u) { return as_float(u); }
#else
RGBDGMM_INLINE rgbdgmm_u32 rgbdgmm_reg_float_bits(float f)
{
    rgbdgmm_u32 u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}
RGBDGMM_INLINE float rgbdgmm_reg_bits_float(rgbdgmm_u32 u)
{
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}
#endif

/* THE rounding of a continuous pixel coordinate to a pixel index, used by
 * every pass and every backend: pixel k covers [k - 0.5, k + 0.5), computed
 * as floor(u + 0.5f) with the sum rounded in float. Returns -1 outside
 * [0, size) and for NaN. size <= 16384, so (float)size is exact. Written
 * without branches (and converting only in-range values) so loops over it
 * vectorise. */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_reg_round_pixel(float u, int size)
{
    float s = u + 0.5f;
    int ok = (s >= 0.0f) & (s < (float)size);
    /* Clamped into [0, size] (NaN -> 0) before converting, so the
     * conversion is always defined and need not sit behind a branch. */
    float c = rgbdgmm_minf(rgbdgmm_maxf(0.0f, s), (float)size);
    int i = (int)c; /* c >= 0: truncation is floor */
    return ok ? i : -1;
}

/* True when a depth reading is usable: positive and finite (0 = none). */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_reg_has_depth(float z_mm) { return (z_mm > 0.0f) & (z_mm <= RGBDGMM_FLT_MAX); }

/* Brown-Conrady distortion of a normalised point, in the written order. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_distort(const rgbdgmm_reg_params* p, float xn, float yn, float* xd, float* yd)
{
    float r2 = xn * xn + yn * yn;
    float radial = 1.0f + r2 * (p->k1 + r2 * (p->k2 + r2 * p->k3));
    float xy = xn * yn;
    *xd = (xn * radial + 2.0f * p->p1 * xy) + p->p2 * (r2 + 2.0f * xn * xn);
    *yd = (yn * radial + p->p1 * (r2 + 2.0f * yn * yn)) + 2.0f * p->p2 * xy;
}

/* Maps one depth sample to a colour pixel index: (dx, dy, dz) is its
 * rotated ray (the dir_* planes), z_mm its reading. Returns -1 when there is
 * no reading, or the sample falls behind the colour camera, outside its
 * field of view or outside the image. *zc_mm receives the sample's depth in
 * the colour camera. Branch-free. */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_reg_project(const rgbdgmm_reg_params* p, float dx, float dy, float dz, float z_mm,
                                                    float* zc_mm)
{
    float xc = dx * z_mm + p->tx_mm;
    float yc = dy * z_mm + p->ty_mm;
    float zc = dz * z_mm + p->tz_mm;
    *zc_mm = zc;
    /* zc > 0 also rejects NaN (an unmapped ray, or a NaN reading). */
    int ok = rgbdgmm_reg_has_depth(z_mm) & (zc > 0.0f);
    /* Unconditional: where !ok the quotient (maybe inf or NaN) is unused. */
    float inv = 1.0f / zc;
    float xn = xc * inv;
    float yn = yc * inv;
    ok = ok & (xn * xn + yn * yn <= p->max_r2);
    float xd, yd;
    rgbdgmm_reg_distort(p, xn, yn, &xd, &yd);
    int u = rgbdgmm_reg_round_pixel(p->fx * xd + p->cx, p->colour_width);
    int v = rgbdgmm_reg_round_pixel(p->fy * yd + p->cy, p->colour_height);
    ok = ok & (u >= 0) & (v >= 0);
    return ok ? v * p->colour_width + u : -1;
}

/* Pass 1's sample of depth pixel i: writes target[i] and zbits[i] (depth
 * grid; RGBDGMM_REG_NONE for both where it lands nowhere) and returns the
 * colour pixel, or -1. */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_reg_sample(const rgbdgmm_reg_params* p, int i, RGBDGMM_GLOBAL const float* dir_x,
                                      RGBDGMM_GLOBAL const float* dir_y, RGBDGMM_GLOBAL const float* dir_z,
                                      RGBDGMM_GLOBAL const float* depth_mm, RGBDGMM_GLOBAL rgbdgmm_u32* target,
                                      RGBDGMM_GLOBAL rgbdgmm_u32* zbits)
{
    float zc;
    int j = rgbdgmm_reg_project(p, dir_x[i], dir_y[i], dir_z[i], depth_mm[i], &zc);
    target[i] = j < 0 ? RGBDGMM_REG_NONE : (rgbdgmm_u32)j;
    zbits[i] = j < 0 ? RGBDGMM_REG_NONE : rgbdgmm_reg_float_bits(zc);
    return j;
}

/* Pass 1's samples of depth pixels [i0, i1): blocks of RGBDGMM_REG_SAMPLES,
 * loops of a constant count without branches over planes that do not alias,
 * which compilers vectorise, then the rest. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_sample_range(const rgbdgmm_reg_params* p, int i0, int i1,
                                                         RGBDGMM_GLOBAL const float* RGBDGMM_RESTRICT dir_x,
                                                         RGBDGMM_GLOBAL const float* RGBDGMM_RESTRICT dir_y,
                                                         RGBDGMM_GLOBAL const float* RGBDGMM_RESTRICT dir_z,
                                                         RGBDGMM_GLOBAL const float* RGBDGMM_RESTRICT depth_mm,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* RGBDGMM_RESTRICT target,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* RGBDGMM_RESTRICT zbits)
{
    const rgbdgmm_reg_params q = *p;
    int i = i0;
    for (; i + RGBDGMM_REG_SAMPLES <= i1; i += RGBDGMM_REG_SAMPLES)
        for (int k = 0; k < RGBDGMM_REG_SAMPLES; ++k) rgbdgmm_reg_sample(&q, i + k, dir_x, dir_y, dir_z, depth_mm, target, zbits);
    for (; i < i1; ++i) rgbdgmm_reg_sample(&q, i, dir_x, dir_y, dir_z, depth_mm, target, zbits);
}

/* The rest of pass 1 for depth pixel i, after its sample: zkey[target]
 * (colour grid) lowered atomically. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_lower(int i, RGBDGMM_GLOBAL const rgbdgmm_u32* target,
                                                  RGBDGMM_GLOBAL const rgbdgmm_u32* zbits,
                                                  RGBDGMM_ATOMIC_GLOBAL rgbdgmm_u32* zkey)
{
    if (target[i] != RGBDGMM_REG_NONE) rgbdgmm_atomic_min_u32(zkey + target[i], zbits[i]);
}

/* Pass 2 for depth pixel i: among the samples at the nearest depth of their
 * colour pixel, the smallest depth-pixel index wins. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_claim(int i, RGBDGMM_GLOBAL const rgbdgmm_u32* target,
                                      RGBDGMM_GLOBAL const rgbdgmm_u32* zbits, RGBDGMM_ATOMIC_GLOBAL rgbdgmm_u32* zkey,
                                      RGBDGMM_ATOMIC_GLOBAL rgbdgmm_u32* winner)
{
    rgbdgmm_u32 j = target[i];
    if (j == RGBDGMM_REG_NONE) return;
    if (zkey[j] == zbits[i]) rgbdgmm_atomic_min_u32(winner + j, (rgbdgmm_u32)i);
}

/* ---- passes 1-2 without atomics (a CPU's threads) ----
 * Each thread owns a band of colour rows and visits, in ascending index, the
 * samples of the depth rows that reach it: plain loads and stores leave the
 * bits of the atomic scatter + claim (a minimum does not depend on order),
 * where the atomic version pays two locked compare-and-swaps per sample,
 * contended wherever samples collide. */

/* The colour indices [*first, *end) the samples of one depth row reach
 * (t: the row's `width` targets of pass 1); RGBDGMM_REG_NONE and 0 when none
 * lands anywhere. Plain unsigned minima and maxima, which vectorise:
 * RGBDGMM_REG_NONE never lowers first, and NONE + 1 wraps to 0, which never
 * raises end. */
RGBDGMM_INLINE void rgbdgmm_reg_row_range(RGBDGMM_GLOBAL const rgbdgmm_u32* t, int width,
                                          RGBDGMM_GLOBAL rgbdgmm_u32* first, RGBDGMM_GLOBAL rgbdgmm_u32* end)
{
    rgbdgmm_u32 lo = RGBDGMM_REG_NONE;
    rgbdgmm_u32 hi = 0u;
    for (int x = 0; x < width; ++x) {
        lo = t[x] < lo ? t[x] : lo;
        rgbdgmm_u32 past = t[x] + 1u;
        hi = past > hi ? past : hi;
    }
    *first = lo;
    *end = hi;
}

/* Passes 1-2 for the colour pixels [lo, lo + span) of one band, from pass 1's
 * samples (target, zbits: depth grid) and every depth row's range
 * (rgbdgmm_reg_row_range): each sample landing there, in ascending index,
 * lowers zkey when strictly nearer and then, with_winner, names itself the
 * winner. That is the minimum key and, among equal keys, the smallest index:
 * what the scatter and claim leave. The band's zkey must hold
 * RGBDGMM_REG_NONE first. Samples landing elsewhere (another band, or
 * nowhere: RGBDGMM_REG_NONE wraps to >= span) go to the band's own spare
 * slot, zkey[spare] and winner[spare] past the image, instead of behind a
 * branch: holes and occlusions are irregular, and mispredictions would
 * dominate the loop. Depth rows whose samples all land elsewhere are
 * skipped. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_nearest_band(int depth_width, int depth_height,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* row_first,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* row_end,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* target,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* zbits,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* zkey,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* winner, rgbdgmm_u32 lo,
                                                         rgbdgmm_u32 span, rgbdgmm_u32 spare, int with_winner)
{
    RGBDGMM_GLOBAL rgbdgmm_u32* zk = zkey + lo;
    RGBDGMM_GLOBAL rgbdgmm_u32* wn = winner + lo;
    rgbdgmm_u32 spare_at = spare - lo;
    for (int y = 0; y < depth_height; ++y) {
        if (row_first[y] >= lo + span || row_end[y] <= lo) continue; /* no sample of this row lands here */
        int i1 = (y + 1) * depth_width;
        for (int i = y * depth_width; i < i1; ++i) {
            rgbdgmm_u32 t = target[i] - lo;
            rgbdgmm_u32 j = t < span ? t : spare_at;
            rgbdgmm_u32 k = zk[j];
            int take = zbits[i] < k;
            zk[j] = take ? zbits[i] : k;
            if (with_winner) {
                rgbdgmm_u32 v = wn[j];
                wn[j] = take ? (rgbdgmm_u32)i : v;
            }
        }
    }
}

/* Passes 1-2 for colour rows [y0, y1): their zkey emptied, then
 * rgbdgmm_reg_nearest_band with the band's spare slot. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_nearest_rows(const rgbdgmm_reg_params* p, int y0, int y1, rgbdgmm_u32 spare,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* row_first,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* row_end,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* target,
                                                         RGBDGMM_GLOBAL const rgbdgmm_u32* zbits,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* zkey,
                                                         RGBDGMM_GLOBAL rgbdgmm_u32* winner, int with_winner)
{
    rgbdgmm_u32 lo = (rgbdgmm_u32)(y0 * p->colour_width);
    rgbdgmm_u32 span = (rgbdgmm_u32)((y1 - y0) * p->colour_width);
    for (rgbdgmm_u32 j = lo; j < lo + span; ++j) zkey[j] = RGBDGMM_REG_NONE;
    if (span == 0u) return; /* an empty band owns no spare slot */
    rgbdgmm_reg_nearest_band(p->depth_width, p->depth_height, row_first, row_end, target, zbits, zkey, winner, lo, span,
                             spare, with_winner);
}

/* One candidate pair for crack fill: colour pixels ja and jb on opposite
 * sides. If both have samples within the tolerance, the nearer of them (ja
 * on a tie) replaces *best when strictly nearer than *best_key. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_crack_pair(const rgbdgmm_reg_params* p, RGBDGMM_GLOBAL const rgbdgmm_u32* zkey, int ja,
                                           int jb, int* best, rgbdgmm_u32* best_key)
{
    rgbdgmm_u32 a = zkey[ja];
    rgbdgmm_u32 b = zkey[jb];
    if (a == RGBDGMM_REG_NONE || b == RGBDGMM_REG_NONE) return;
    float za = rgbdgmm_reg_bits_float(a);
    float zb = rgbdgmm_reg_bits_float(b);
    float lo = rgbdgmm_minf(za, zb);
    if (!(rgbdgmm_maxf(za, zb) - lo <= p->crack_abs_mm + p->crack_rel * lo)) return;
    rgbdgmm_u32 k = b < a ? b : a;
    if (k < *best_key) {
        *best = b < a ? jb : ja;
        *best_key = k;
    }
}

/* The source of colour pixel (x, y) after passes 1-2: the pixel itself when
 * it has a sample, else -1, or with fill != 0 the crack fill's choice. An
 * empty pixel looks at four pairs of opposite neighbours, in this order:
 * left/right, up/down, up-left/down-right, up-right/down-left. A pair
 * qualifies when both have samples at depths within the tolerance; the
 * empty pixel takes the nearest sample among qualifying pairs (on a tie, the
 * earlier pair, and within a pair the first-named side). The diagonal pairs
 * close the pixel where an empty row crosses an empty column. Gaps wider
 * than one pixel and depth edges beyond the tolerance (occlusion shadows)
 * stay empty; an isolated sensor dropout inside a surface is closed too. */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_reg_crack_source(const rgbdgmm_reg_params* p, int x, int y, int fill,
                                            RGBDGMM_GLOBAL const rgbdgmm_u32* zkey)
{
    int w = p->colour_width;
    int h = p->colour_height;
    int j = y * w + x;
    if (zkey[j] != RGBDGMM_REG_NONE) return j;
    if (!fill) return -1;
    int best = -1;
    rgbdgmm_u32 best_key = RGBDGMM_REG_NONE;
    int inx = (x > 0) & (x + 1 < w);
    int iny = (y > 0) & (y + 1 < h);
    if (inx) rgbdgmm_reg_crack_pair(p, zkey, j - 1, j + 1, &best, &best_key);
    if (iny) rgbdgmm_reg_crack_pair(p, zkey, j - w, j + w, &best, &best_key);
    if (inx & iny) {
        rgbdgmm_reg_crack_pair(p, zkey, j - w - 1, j + w + 1, &best, &best_key);
        rgbdgmm_reg_crack_pair(p, zkey, j - w + 1, j + w - 1, &best, &best_key);
    }
    return best;
}

/* Colour pixel j's registered outputs from its source's sample: depth (mm,
 * 0 = none), the winning depth pixel's label (0 if none) and margin
 * (RGBDGMM_MARGIN_NO_READING if none). has = 0: no sample; src must still be
 * a valid depth index (it is read, then dropped, so that no branch decides). */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_store(int j, int has, rgbdgmm_u32 key, rgbdgmm_u32 src,
                                                  RGBDGMM_GLOBAL const rgbdgmm_u8* label_in,
                                                  RGBDGMM_GLOBAL const float* margin_in, RGBDGMM_GLOBAL float* depth_out,
                                                  RGBDGMM_GLOBAL rgbdgmm_u8* label_out, RGBDGMM_GLOBAL float* margin_out)
{
    rgbdgmm_u8 label = label_in[src];
    float margin = margin_in[src];
    depth_out[j] = has ? rgbdgmm_reg_bits_float(key) : 0.0f;
    label_out[j] = has ? label : (rgbdgmm_u8)0;
    margin_out[j] = has ? margin : RGBDGMM_MARGIN_NO_READING;
}

/* Pass 3 for colour pixel (x, y) (rgbdgmm_reg_store's outputs). fill: 0 or 1. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_resolve(const rgbdgmm_reg_params* p, int x, int y, int fill,
                                        RGBDGMM_GLOBAL const rgbdgmm_u32* zkey,
                                        RGBDGMM_GLOBAL const rgbdgmm_u32* winner,
                                        RGBDGMM_GLOBAL const rgbdgmm_u8* label_in,
                                        RGBDGMM_GLOBAL const float* margin_in, RGBDGMM_GLOBAL float* depth_out,
                                        RGBDGMM_GLOBAL rgbdgmm_u8* label_out, RGBDGMM_GLOBAL float* margin_out)
{
    int s = rgbdgmm_reg_crack_source(p, x, y, fill, zkey);
    int has = s >= 0;
    rgbdgmm_reg_store(y * p->colour_width + x, has, has ? zkey[s] : 0u, has ? winner[s] : 0u, label_in, margin_in,
                      depth_out, label_out, margin_out);
}

/* Colour pixel j's registered depth alone. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_store_depth(int j, int has, rgbdgmm_u32 key, RGBDGMM_GLOBAL float* depth_out)
{
    depth_out[j] = has ? rgbdgmm_reg_bits_float(key) : 0.0f;
}

/* Pass 3 when only depth is registered (pass 2 skipped). */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_reg_resolve_depth(const rgbdgmm_reg_params* p, int x, int y, int fill,
                                              RGBDGMM_GLOBAL const rgbdgmm_u32* zkey, RGBDGMM_GLOBAL float* depth_out)
{
    int s = rgbdgmm_reg_crack_source(p, x, y, fill, zkey);
    rgbdgmm_reg_store_depth(y * p->colour_width + x, s >= 0, s >= 0 ? zkey[s] : 0u, depth_out);
}

#endif /* RGBDGMM_KERNEL_REGISTRATION_H */
