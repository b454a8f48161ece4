/* rgbdgmm/kernel/stages.h - each stage's glue, once: what a backend does
 * with a batch of RGBDGMM_LANES neighbouring pixels of a mixture stage, or
 * with one pixel of fusion, once it has indexed them. The host row functions
 * (rgbdgmm/host/rows.hpp) and the OpenCL entry points (rgbdgmm.cl) call these
 * and add only their indexing: which pixels, and how an input pixel is read
 * (the host's frames have a row stride, the device's are packed).
 *
 * A mixture stage, per batch at pixel `first`:
 *   rgbdgmm_colour_lane / rgbdgmm_depth_lane  each lane's observations in
 *   rgbdgmm_batch_update                      the mixture update (mixture.h)
 *   rgbdgmm_colour_store / rgbdgmm_depth_store the first n lanes' outputs
 * Fusion, per pixel p: rgbdgmm_fusion_count over the frame, then
 * rgbdgmm_fusion_load, the policy's rule and rgbdgmm_fusion_store. */
#ifndef RGBDGMM_KERNEL_STAGES_H
#define RGBDGMM_KERNEL_STAGES_H

#include "compat.h"
#include "fusion.h"
#include "mixture.h"
#include "params.h"
#include "planes.h"
#include "pixel.h"
#include "state.h"

/* A mixture's planes (state.h): `plane` pixels each. */
typedef struct rgbdgmm_mixture_planes {
    RGBDGMM_GLOBAL float* weight;
    RGBDGMM_GLOBAL float* variance;
    RGBDGMM_GLOBAL float* mean;
    RGBDGMM_GLOBAL rgbdgmm_u8* modes_used;
    int plane;
} rgbdgmm_mixture_planes;

/* A batch's lanes, lane l being pixel first + l: observations and whether a
 * lane learns, in, filled lane by lane; its label, margin and colour
 * evidence, out, as lane vectors (stored whole where the batch is). Lanes not
 * filled must be zero (a zero-initialised batch): they neither learn nor
 * change a byte. */
typedef struct rgbdgmm_lane_batch {
    float x[RGBDGMM_MAX_CHANNELS][RGBDGMM_LANES];
    int learn[RGBDGMM_LANES]; /* -1: the lane updates its model; 0: it keeps it */
    rgbdgmm_vi label;
    rgbdgmm_vf margin;
    rgbdgmm_vf chroma;
    rgbdgmm_vf hue;
} rgbdgmm_lane_batch;

/* The colour and the depth stage's output planes (planes.h). */
#define RGBDGMM_PLANE_FIELD(type, name) type name;
#define RGBDGMM_PLANE_POINTER(t) RGBDGMM_GLOBAL t*
typedef struct rgbdgmm_colour_planes {
    RGBDGMM_COLOUR_PLANES(RGBDGMM_PLANE_FIELD, RGBDGMM_PLANE_POINTER)
} rgbdgmm_colour_planes;
typedef struct rgbdgmm_depth_planes {
    RGBDGMM_DEPTH_PLANES(RGBDGMM_PLANE_FIELD, RGBDGMM_PLANE_POINTER)
} rgbdgmm_depth_planes;
#undef RGBDGMM_PLANE_FIELD
#undef RGBDGMM_PLANE_POINTER

/* Lane l of a colour batch: the layout's observations obs[0 .. channels-1]
 * (kernel/pixel.h's loaders), with the augmented mixture's depth after them. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_colour_lane(rgbdgmm_lane_batch* b, int l, const float* obs, int channels,
                                                    int augmented, int reading, float mm, float augmented_scale)
{
    for (int c = 0; c < channels; ++c) b->x[c][l] = obs[c];
    if (augmented) b->x[channels][l] = rgbdgmm_augmented_depth(reading, mm, augmented_scale);
    b->learn[l] = -1;
}

/* Lane l of a depth batch: a pixel with no reading keeps its model. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_depth_lane(rgbdgmm_lane_batch* b, int l, int reading, float mm)
{
    b->x[0][l] = mm;
    b->learn[l] = reading ? -1 : 0;
}

/* The mixture update of the batch at pixel `first` of m, every lane. A batch
 * where no lane learns reads and writes no state (what the update does
 * then), and reports background with the no-reading margin. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_batch_update(const rgbdgmm_mixture_planes* m, int first, int modes, int channels,
                                                     rgbdgmm_mixture_params p, rgbdgmm_lane_batch* b)
{
    const rgbdgmm_vi learn = rgbdgmm_vload_i(b->learn);
    b->label = rgbdgmm_splati(RGBDGMM_LABEL_BACKGROUND);
    b->margin = rgbdgmm_splatf(RGBDGMM_MARGIN_NO_READING);
    b->chroma = rgbdgmm_splatf(0.0f);
    b->hue = rgbdgmm_splatf(0.0f);
    if (rgbdgmm_any(learn)) {
        rgbdgmm_vf x[RGBDGMM_MAX_CHANNELS];
        for (int c = 0; c < channels; ++c) x[c] = rgbdgmm_vload(b->x[c]);
        rgbdgmm_mixture_update(m->weight, m->variance, m->mean, m->modes_used, first, m->plane, modes, channels, x, learn,
                               p, &b->label, &b->margin, &b->chroma, &b->hue);
    }
}

/* Pixels first .. first + n - 1 of the colour stage's planes, from lanes
 * 0 .. n - 1: lane vectors stored whole for a whole batch, else (a host
 * row's last pixels) lane by lane. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_colour_store(const rgbdgmm_colour_planes* o, int first, int n,
                                                     const rgbdgmm_lane_batch* b)
{
    if (n == RGBDGMM_LANES) {
        rgbdgmm_vstore_u8(o->colour_mask + first, b->label);
        rgbdgmm_vstore(o->colour_margin + first, b->margin);
        rgbdgmm_vstore(o->colour_chroma + first, b->chroma);
        rgbdgmm_vstore(o->colour_hue + first, b->hue);
        return;
    }
    int label[RGBDGMM_LANES];
    float margin[RGBDGMM_LANES], chroma[RGBDGMM_LANES], hue[RGBDGMM_LANES];
    rgbdgmm_vstore_i(label, b->label);
    rgbdgmm_vstore(margin, b->margin);
    rgbdgmm_vstore(chroma, b->chroma);
    rgbdgmm_vstore(hue, b->hue);
    for (int l = 0; l < n; ++l) {
        o->colour_mask[first + l] = (rgbdgmm_u8)label[l];
        o->colour_margin[first + l] = margin[l];
        o->colour_chroma[first + l] = chroma[l];
        o->colour_hue[first + l] = hue[l];
    }
}

/* Pixels first .. first + n - 1 of the depth stage's planes (pixel.h: a
 * pixel with no reading is background with the no-reading margin). */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_depth_store(const rgbdgmm_depth_planes* o, int first, int n,
                                                    const rgbdgmm_lane_batch* b)
{
    int label[RGBDGMM_LANES];
    float margin[RGBDGMM_LANES];
    rgbdgmm_vstore_i(label, b->label);
    rgbdgmm_vstore(margin, b->margin);
    for (int l = 0; l < n; ++l) {
        const int reading = b->learn[l] != 0;
        o->depth_mask[first + l] = (rgbdgmm_u8)rgbdgmm_depth_label(reading, label[l]);
        o->depth_margin[first + l] = rgbdgmm_depth_margin(reading, margin[l]);
    }
}

/* ---- Fusion ---- */

/* What fusion reads and writes, in the colour grid: the colour stage's
 * planes, the depth evidence (the depth stage's planes, or registration's),
 * the rule state and the fused mask. */
typedef struct rgbdgmm_fusion_planes {
    RGBDGMM_GLOBAL const rgbdgmm_u8* colour_mask;
    RGBDGMM_GLOBAL const float* colour_margin;
    RGBDGMM_GLOBAL const float* colour_chroma;
    RGBDGMM_GLOBAL const float* colour_hue;
    RGBDGMM_GLOBAL const rgbdgmm_u8* depth_mask;
    RGBDGMM_GLOBAL const float* depth_margin;
    RGBDGMM_GLOBAL rgbdgmm_i8* counter;
    RGBDGMM_GLOBAL rgbdgmm_u8* output;
    RGBDGMM_GLOBAL rgbdgmm_u8* fused;
} rgbdgmm_fusion_planes;

/* Adds pixels first, first + stride, ... below end to the frame context's
 * counts (fusion.h): integers, so any split of the pixels gives the same sums. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_fusion_count(int first, int end, int stride,
                                                     RGBDGMM_GLOBAL const rgbdgmm_u8* colour_mask,
                                                     RGBDGMM_GLOBAL const float* depth_margin, unsigned* colour_only,
                                                     unsigned* readings)
{
    for (int p = first; p < end; p += stride) {
        *readings += (unsigned)rgbdgmm_fusion_has_reading(depth_margin[p]);
        *colour_only += (unsigned)rgbdgmm_fusion_colour_only(colour_mask[p], depth_margin[p]);
    }
}

/* Pixel p's rule input (its depth in mm, the frame's share) and rule state. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_fusion_load(const rgbdgmm_fusion_planes* f, int p, float depth_mm, float share,
                                                    rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state)
{
    *in = rgbdgmm_fusion_make_input(f->colour_mask[p], f->colour_margin[p], f->colour_chroma[p], f->colour_hue[p],
                                    f->depth_mask[p], f->depth_margin[p], depth_mm, share);
    state->counter = f->counter[p];
    state->output = f->output[p];
}

/* Pixel p's new rule state and fused mask value (the rule's 0 or 1 as a label). */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_fusion_store(const rgbdgmm_fusion_planes* f, int p,
                                                     const rgbdgmm_fusion_state* state, int fused)
{
    f->counter[p] = (rgbdgmm_i8)state->counter;
    f->output[p] = (rgbdgmm_u8)state->output;
    f->fused[p] = (rgbdgmm_u8)(fused ? RGBDGMM_LABEL_FOREGROUND : RGBDGMM_LABEL_BACKGROUND);
}

#endif /* RGBDGMM_KERNEL_STAGES_H */
