/* rgbdgmm/kernel/pixel.h - turning input pixels into model observations.
 *
 * Depth is modelled in millimetres whatever its layout, so one set of depth
 * parameters (in mm^2) serves every layout. A depth layout's "no reading"
 * (0 for 16-bit millimetres; for float metres 0, NaN, negative, infinite,
 * beyond RGBDGMM_DEPTH_METRES_MAX or below 1 mm once converted)
 * yields valid = 0 and 0 mm: such a pixel neither updates its model nor
 * claims foreground. Each layout of rgbdgmm/layout.hpp names its functions
 * here, which every backend then calls. */
#ifndef RGBDGMM_KERNEL_PIXEL_H
#define RGBDGMM_KERNEL_PIXEL_H

#include "compat.h"
#include "mixture.h"

/* Largest float depth in metres taken as a reading (beyond any range sensor,
 * and far from where metres * 1000 could overflow). */
#define RGBDGMM_DEPTH_METRES_MAX 1.0e6f

/* Smallest float depth taken as a reading, once in millimetres: Depth16's
 * smallest reading. Below it (0.4 mm, a denormal such as 1e-42 m) no sensor
 * measured a distance, and the mixture would learn a surface at 0 mm. The test
 * is on the product, so a device that flushes denormals to zero agrees. */
#define RGBDGMM_DEPTH_MIN_MM 1.0f

/* ---- Colour loaders: a row of a layout's pixels -> observations ----
 * Every colour layout is observed in blue, green, red order (or grey alone),
 * so that one scene gives one model whatever order its pixels come in. */
RGBDGMM_INLINE void rgbdgmm_load_bgr8(RGBDGMM_GLOBAL const rgbdgmm_u8* row, int x, float* out)
{
    out[0] = (float)row[3 * x + 0];
    out[1] = (float)row[3 * x + 1];
    out[2] = (float)row[3 * x + 2];
}

RGBDGMM_INLINE void rgbdgmm_load_rgb8(RGBDGMM_GLOBAL const rgbdgmm_u8* row, int x, float* out)
{
    out[0] = (float)row[3 * x + 2];
    out[1] = (float)row[3 * x + 1];
    out[2] = (float)row[3 * x + 0];
}

/* The fourth byte (alpha or padding) is not observed. */
RGBDGMM_INLINE void rgbdgmm_load_bgra8(RGBDGMM_GLOBAL const rgbdgmm_u8* row, int x, float* out)
{
    out[0] = (float)row[4 * x + 0];
    out[1] = (float)row[4 * x + 1];
    out[2] = (float)row[4 * x + 2];
}

RGBDGMM_INLINE void rgbdgmm_load_rgba8(RGBDGMM_GLOBAL const rgbdgmm_u8* row, int x, float* out)
{
    out[0] = (float)row[4 * x + 2];
    out[1] = (float)row[4 * x + 1];
    out[2] = (float)row[4 * x + 0];
}

RGBDGMM_INLINE void rgbdgmm_load_gray8(RGBDGMM_GLOBAL const rgbdgmm_u8* row, int x, float* out)
{
    out[0] = (float)row[x];
}

/* ---- Depth layouts: a pixel <-> millimetres ---- */
RGBDGMM_INLINE int rgbdgmm_depth16_to_mm(rgbdgmm_u16 v, float* mm)
{
    *mm = (float)v;
    return v != 0;
}

RGBDGMM_INLINE int rgbdgmm_depth_metres_to_mm(float metres, float* mm)
{
    float v = metres * 1000.0f;
    /* NaN fails both comparisons. */
    int valid = v >= RGBDGMM_DEPTH_MIN_MM && metres <= RGBDGMM_DEPTH_METRES_MAX;
    *mm = valid ? v : 0.0f;
    return valid;
}

/* Millimetres (0 = no reading) back into a layout, as registered depth is
 * handed to the depth mixture: whole millimetres for 16-bit, metres for float. */
RGBDGMM_INLINE rgbdgmm_u16 rgbdgmm_depth16_from_mm(float mm) { return (rgbdgmm_u16)rgbdgmm_round_clamp(mm, 0, 65535); }

RGBDGMM_INLINE float rgbdgmm_depth_metres_from_mm(float mm) { return mm * 0.001f; }

/* ---- Observations of the mixtures ---- */

/* The augmented B,G,R,D mixture's fourth observation: the depth scaled into
 * colour units, 0 where there is no reading. */
RGBDGMM_INLINE float rgbdgmm_augmented_depth(int reading, float mm, float scale) { return reading ? mm * scale : 0.0f; }

/* The depth mixture's outputs: a pixel with no reading keeps its model, is
 * labelled background and reports the no-reading margin. */
RGBDGMM_INLINE int rgbdgmm_depth_label(int reading, int label) { return reading ? label : RGBDGMM_LABEL_BACKGROUND; }
RGBDGMM_INLINE float rgbdgmm_depth_margin(int reading, float margin) { return reading ? margin : RGBDGMM_MARGIN_NO_READING; }

#endif /* RGBDGMM_KERNEL_PIXEL_H */
