/* backends/opencl/kernels/rgbdgmm.cl - the OpenCL entry points, as
 * stage_list.h lists them: each indexes its work-item's pixels and calls
 * include/rgbdgmm/kernel/ (stages.h, registration.h), the text the host
 * backends run. The engine appends the fusion rule (rgbdgmm_fuse_by_rule) and
 * passes the policy as -D defines (program.hpp). Frames arrive packed (row
 * stride = width): a pixel's index is its offset in every plane. */
#pragma OPENCL FP_CONTRACT OFF

#include "rgbdgmm/kernel/stages.h"
#include "rgbdgmm/kernel/registration.h"
#include "rgbdgmm/kernel/spatial.h"
#include "rgbdgmm/backends/opencl/stage_list.h"

#define RGBDGMM_G(t) __global t*
#define RGBDGMM_V(t) t
#define RGBDGMM_P(type, name) type name,
#define RGBDGMM_KERNEL(stage, list) __kernel void rgbdgmm_##stage(list(RGBDGMM_P, RGBDGMM_G, RGBDGMM_V) int items)
#define RGBDGMM_ITEM() ((int)get_global_id(0))
#define RGBDGMM_NAME(type, name) name,

#if RGBDGMM_HAS_COLOUR
/* RGBDGMM_LANES pixels per work-item (a lane count that divides the plane). */
RGBDGMM_KERNEL(colour_stage, RGBDGMM_COLOUR_STAGE)
{
    const int first = RGBDGMM_ITEM() * RGBDGMM_LANES;
    const rgbdgmm_mixture_planes m = {weight, variance, mean, modes_used, items};
    const rgbdgmm_colour_planes out = {RGBDGMM_COLOUR_PLANES(RGBDGMM_NAME, RGBDGMM_V)};
    rgbdgmm_lane_batch b;
    if (first >= items) return;
    for (int l = 0; l < RGBDGMM_LANES; ++l) {
        float obs[RGBDGMM_MAX_CHANNELS], mm = 0.0f;
        int reading = 0;
        RGBDGMM_LOAD_COLOUR(colour, first + l, obs);
#if RGBDGMM_AUGMENTED
        reading = RGBDGMM_DEPTH_TO_MM(depth[first + l], &mm);
#endif
        rgbdgmm_colour_lane(&b, l, obs, RGBDGMM_COLOUR_CHANNELS - RGBDGMM_AUGMENTED, RGBDGMM_AUGMENTED, reading, mm,
                            augmented_scale);
    }
    rgbdgmm_batch_update(&m, first, RGBDGMM_MODES, RGBDGMM_COLOUR_CHANNELS, p, &b);
    rgbdgmm_colour_store(&out, first, RGBDGMM_LANES, &b);
}
#endif

#if RGBDGMM_HAS_DEPTH
RGBDGMM_KERNEL(depth_stage, RGBDGMM_DEPTH_STAGE)
{
    const int first = RGBDGMM_ITEM() * RGBDGMM_LANES;
    const rgbdgmm_mixture_planes m = {weight, variance, mean, modes_used, items};
    const rgbdgmm_depth_planes out = {RGBDGMM_DEPTH_PLANES(RGBDGMM_NAME, RGBDGMM_V)};
    rgbdgmm_lane_batch b;
    if (first >= items) return;
    for (int l = 0; l < RGBDGMM_LANES; ++l) {
        float mm;
        const int reading = RGBDGMM_DEPTH_TO_MM(depth[first + l], &mm);
        rgbdgmm_depth_lane(&b, l, reading, mm);
    }
    rgbdgmm_batch_update(&m, first, RGBDGMM_MODES, 1, p, &b);
    rgbdgmm_depth_store(&out, first, RGBDGMM_LANES, &b);
}

/* Registration's pass 1, per_item depth pixels per work-item: the frame in
 * mm (into mm), the samples, and with scatter the atomic minima. */
RGBDGMM_KERNEL(reg_sample_stage, RGBDGMM_REG_SAMPLE_STAGE)
{
    const int first = RGBDGMM_ITEM() * per_item, end = rgbdgmm_mini(first + per_item, items);
    for (int i = first; i < end; ++i) {
        float v;
        RGBDGMM_DEPTH_TO_MM(depth[i], &v);
        mm[i] = v;
    }
    rgbdgmm_reg_sample_range(&p, first, end, dir_x, dir_y, dir_z, mm, target, zbits);
    for (int i = first; i < end && scatter; ++i) rgbdgmm_reg_lower(i, target, zbits, zkey);
}

RGBDGMM_KERNEL(reg_claim_stage, RGBDGMM_REG_CLAIM_STAGE)
{
    if (RGBDGMM_ITEM() < items) rgbdgmm_reg_claim(RGBDGMM_ITEM(), target, zbits, zkey, winner);
}

/* Banded passes 1-2 (a CPU device): each depth row's reach, then each band's
 * nearest samples, band b's spare slot at zkey[colour pixels + stride b]. */
RGBDGMM_KERNEL(reg_row_range_stage, RGBDGMM_REG_ROW_RANGE_STAGE)
{
    const int y = RGBDGMM_ITEM();
    if (y < items) rgbdgmm_reg_row_range(target + y * depth_width, depth_width, row_first + y, row_end + y);
}

RGBDGMM_KERNEL(reg_nearest_stage, RGBDGMM_REG_NEAREST_STAGE)
{
    const int b = RGBDGMM_ITEM(), y0 = b * band_rows, y1 = rgbdgmm_mini(y0 + band_rows, p.colour_height);
    if (b < items) rgbdgmm_reg_nearest_rows(&p, y0, y1, p.colour_width * p.colour_height + RGBDGMM_REG_SPARE_STRIDE * b,
                                            row_first, row_end, target, zbits, zkey, winner, with_winner);
}

/* Pass 3 per colour pixel: the registered depth, label and margin, or the
 * depth alone (in mm, then in the policy's layout). */
RGBDGMM_KERNEL(reg_resolve_stage, RGBDGMM_REG_RESOLVE_STAGE)
{
    const int j = RGBDGMM_ITEM();
    if (j < items) rgbdgmm_reg_resolve(&p, j % p.colour_width, j / p.colour_width, fill, zkey, winner, label_in,
                                       margin_in, depth_out, label_out, margin_out);
}

RGBDGMM_KERNEL(reg_resolve_depth_stage, RGBDGMM_REG_RESOLVE_DEPTH_STAGE)
{
    const int j = RGBDGMM_ITEM();
    if (j >= items) return;
    rgbdgmm_reg_resolve_depth(&p, j % p.colour_width, j / p.colour_width, fill, zkey, mm_out);
    depth_out[j] = RGBDGMM_DEPTH_FROM_MM(mm_out[j]);
}
#endif

#if RGBDGMM_FUSES
int rgbdgmm_fuse_by_rule(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state);

/* Stream s's counts into counts[2 s] and [2 s + 1], zeroed by the host:
 * `stride` work-items per stream, one atomic per counter and work-item. */
RGBDGMM_KERNEL(fusion_count_stage, RGBDGMM_FUSION_COUNT_STAGE)
{
    const int s = RGBDGMM_ITEM() / stride;
    unsigned colour_only = 0u, readings = 0u;
    if (RGBDGMM_ITEM() >= items) return;
    rgbdgmm_fusion_count(s * stream_plane + RGBDGMM_ITEM() % stride, (s + 1) * stream_plane, stride, colour_mask,
                         depth_margin, &colour_only, &readings);
    if (colour_only) atomic_add(&counts[2 * s], colour_only);
    if (readings) atomic_add(&counts[2 * s + 1], readings);
}

/* A pixel's fusion with its stream's share, its depth from the registered
 * depth_mm or the input frame. */
RGBDGMM_KERNEL(fuse_stage, RGBDGMM_FUSE_STAGE)
{
    const int pixel = RGBDGMM_ITEM(), s = pixel / stream_plane;
    const rgbdgmm_fusion_planes f = {colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask,
                                     depth_margin, counter, output, fused};
    rgbdgmm_fusion_input in;
    rgbdgmm_fusion_state state;
    float mm = 0.0f;
    if (pixel >= items) return;
    if (registered) mm = depth_mm[pixel];
    else RGBDGMM_DEPTH_TO_MM(depth[pixel], &mm);
    rgbdgmm_fusion_load(&f, pixel, mm, rgbdgmm_fusion_share(counts[2 * s], counts[2 * s + 1]), &in, &state);
    rgbdgmm_fusion_store(&f, pixel, &state, rgbdgmm_fuse_by_rule(&in, &state));
}
#endif

/* Band b % per_stream of stream b / per_stream, with row b of the scratch. */
RGBDGMM_KERNEL(spatial_stage, RGBDGMM_SPATIAL_STAGE)
{
    const int b = RGBDGMM_ITEM(), k = b % per_stream, top = b / per_stream * stream_rows;
    if (b < items) rgbdgmm_spatial_rows(answer, fused, width, top, top + stream_rows, top + (int)((long)stream_rows * k / per_stream),
                                        top + (int)((long)stream_rows * (k + 1) / per_stream), radius, keep,
                                        column + b * width);
}
