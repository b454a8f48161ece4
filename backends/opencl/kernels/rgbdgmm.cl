/* backends/opencl/kernels/rgbdgmm.cl - the OpenCL backend's entry points,
 * one work-item per pixel (per RGBDGMM_LANES pixels in the mixture stages):
 * each indexes its planes and calls the shared per-pixel code of
 * include/rgbdgmm/kernel/ (the very text the host backends run).
 *
 * The includes below are the whole program's headers, in their one order;
 * the build's embedding step (cmake/embed_kernels.cmake) resolves them into
 * a generated header, so nothing is read from disk at run time. The engine
 * appends the fusion rule's kernel_source() (defining RGBDGMM_FUSE) and the
 * definition of rgbdgmm_fuse_by_rule, declared below. The policy arrives as
 * -D defines, each taken from the policy or its layouts (layout.hpp):
 *   RGBDGMM_MODES            M
 *   RGBDGMM_LANES            pixels per work-item of the mixture stages
 *   RGBDGMM_HAS_COLOUR       1 with a colour stream
 *   RGBDGMM_COLOUR_T         the colour layout's element type
 *   RGBDGMM_LOAD_COLOUR      its loader (kernel/pixel.h)
 *   RGBDGMM_COLOUR_CHANNELS  observations per colour pixel, with depth when augmented
 *   RGBDGMM_AUGMENTED        1 when colour carries depth as its last observation
 *   RGBDGMM_HAS_DEPTH        1 with a depth stream
 *   RGBDGMM_DEPTH_T          the depth layout's element type
 *   RGBDGMM_DEPTH_TO_MM      its conversion to millimetres, and back:
 *   RGBDGMM_DEPTH_FROM_MM
 *   RGBDGMM_FUSES            1 when colour and depth masks are fused
 * Frames arrive packed (row stride = width), so a pixel's index is its
 * offset in every plane and input.
 */
#pragma OPENCL FP_CONTRACT OFF

#include "rgbdgmm/kernel/compat.h"
#include "rgbdgmm/kernel/params.h"
#include "rgbdgmm/kernel/state.h"
#include "rgbdgmm/kernel/mixture.h"
#include "rgbdgmm/kernel/fusion.h"
#include "rgbdgmm/kernel/pixel.h"
#include "rgbdgmm/kernel/atomic.h"
#include "rgbdgmm/kernel/registration.h"

/* The mixture stages run RGBDGMM_LANES neighbouring pixels per work-item
 * (kernel/compat.h's lane vectors), from pixel first = id * RGBDGMM_LANES;
 * the engine picks a lane count that divides the plane, so every batch is
 * whole. Inputs are read a pixel at a time into private rows of lanes, and
 * outputs written a lane vector at a time. */
#define RGBDGMM_FIRST_PIXEL() ((int)get_global_id(0) * RGBDGMM_LANES)

#if RGBDGMM_HAS_COLOUR
/* Colour (or augmented) mixture stage. */
__kernel void rgbdgmm_colour_stage(__global float* weight, __global float* variance, __global float* mean,
                                   __global uchar* modes_used, __global const RGBDGMM_COLOUR_T* colour,
                                   __global const RGBDGMM_DEPTH_T* depth, int plane, rgbdgmm_mixture_params p,
                                   float augmented_scale, __global uchar* mask, __global float* margin,
                                   __global float* chroma, __global float* hue)
{
    const int first = RGBDGMM_FIRST_PIXEL();
    if (first >= plane) return;
    float lanes[RGBDGMM_MAX_CHANNELS][RGBDGMM_LANES];
    for (int l = 0; l < RGBDGMM_LANES; ++l) {
        float obs[RGBDGMM_MAX_CHANNELS];
        RGBDGMM_LOAD_COLOUR(colour, first + l, obs);
#if RGBDGMM_AUGMENTED
        float mm;
        const int reading = RGBDGMM_DEPTH_TO_MM(depth[first + l], &mm);
        obs[RGBDGMM_COLOUR_CHANNELS - 1] = rgbdgmm_augmented_depth(reading, mm, augmented_scale);
#endif
        for (int c = 0; c < RGBDGMM_COLOUR_CHANNELS; ++c) lanes[c][l] = obs[c];
    }
#if !RGBDGMM_AUGMENTED
    (void)depth;
    (void)augmented_scale;
#endif
    rgbdgmm_vf x[RGBDGMM_MAX_CHANNELS];
    for (int c = 0; c < RGBDGMM_COLOUR_CHANNELS; ++c) x[c] = rgbdgmm_vload(lanes[c]);
    rgbdgmm_vi label;
    rgbdgmm_vf m, c, h;
    rgbdgmm_mixture_update(weight, variance, mean, modes_used, first, plane, RGBDGMM_MODES, RGBDGMM_COLOUR_CHANNELS, x,
                           rgbdgmm_splati(-1), p, &label, &m, &c, &h);
    rgbdgmm_vstore_u8(mask + first, label);
    rgbdgmm_vstore(margin + first, m);
    rgbdgmm_vstore(chroma + first, c);
    rgbdgmm_vstore(hue + first, h);
}
#endif

#if RGBDGMM_HAS_DEPTH
/* Depth mixture stage (kernel/pixel.h: rgbdgmm_depth_label for a pixel
 * with no reading, which keeps its model: its lane does not learn). */
__kernel void rgbdgmm_depth_stage(__global float* weight, __global float* variance, __global float* mean,
                                  __global uchar* modes_used, __global const RGBDGMM_DEPTH_T* depth, int plane,
                                  rgbdgmm_mixture_params p, __global uchar* mask, __global float* margin)
{
    const int first = RGBDGMM_FIRST_PIXEL();
    if (first >= plane) return;
    float mm[RGBDGMM_LANES];
    int reading[RGBDGMM_LANES];
    int label[RGBDGMM_LANES];
    float m[RGBDGMM_LANES];
    for (int l = 0; l < RGBDGMM_LANES; ++l) {
        reading[l] = RGBDGMM_DEPTH_TO_MM(depth[first + l], &mm[l]) ? -1 : 0;
        label[l] = RGBDGMM_LABEL_BACKGROUND;
        m[l] = RGBDGMM_MARGIN_NO_READING;
    }
    const rgbdgmm_vi update = rgbdgmm_vload(reading);
    if (rgbdgmm_any(update)) {
        const rgbdgmm_vf x = rgbdgmm_vload(mm);
        rgbdgmm_vi label_lanes;
        rgbdgmm_vf margin_lanes, unused_chroma, unused_hue;
        rgbdgmm_mixture_update(weight, variance, mean, modes_used, first, plane, RGBDGMM_MODES, 1, &x, update, p,
                               &label_lanes, &margin_lanes, &unused_chroma, &unused_hue);
        rgbdgmm_vstore(label, label_lanes);
        rgbdgmm_vstore(m, margin_lanes);
    }
    for (int l = 0; l < RGBDGMM_LANES; ++l) {
        mask[first + l] = (uchar)rgbdgmm_depth_label(reading[l], label[l]);
        margin[first + l] = rgbdgmm_depth_margin(reading[l], m[l]);
    }
}
#endif

#if RGBDGMM_FUSES
/* The policy's rule: RGBDGMM_FUSE(in, state), defined after this file. */
int rgbdgmm_fuse_by_rule(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* state);

/* The frame context's counts of each stream (the grid's planes hold
 * streams of stream_plane pixels back to back; one stream but for a
 * StreamBatch), added into counts[2 s] (colour only) and counts[2 s + 1]
 * (readings), which the host zeroes first. Work-items come `stride` per
 * stream; item i of stream s visits its pixels i, i + stride, ...:
 * neighbouring items read neighbouring bytes, and one atomic per counter and
 * item suffices. */
__kernel void rgbdgmm_fusion_count_stage(__global const uchar* colour_mask, __global const float* depth_margin,
                                         volatile __global uint* counts, int stream_plane, int stride)
{
    const int s = (int)get_global_id(0) / stride;
    const int end = (s + 1) * stream_plane;
    uint colour_only = 0u;
    uint readings = 0u;
    for (int p = s * stream_plane + (int)get_global_id(0) % stride; p < end; p += stride)
        rgbdgmm_fusion_count(p, colour_mask, depth_margin, &colour_only, &readings);
    if (colour_only) atomic_add(&counts[2 * s], colour_only);
    if (readings) atomic_add(&counts[2 * s + 1], readings);
}

/* One pixel of fusion, given its depth in mm in the colour grid; its
 * stream's counts give the frame's share. */
RGBDGMM_INLINE void rgbdgmm_fuse_pixel(int pixel, __global const uchar* colour_mask, __global const float* colour_margin,
                                       __global const float* colour_chroma, __global const float* colour_hue,
                                       __global const uchar* depth_mask, __global const float* depth_margin,
                                       float depth_mm, __global const uint* counts, int stream_plane,
                                       __global char* counter, __global uchar* output, __global uchar* fused)
{
    rgbdgmm_fusion_input in;
    rgbdgmm_fusion_state state;
    const int s = pixel / stream_plane;
    rgbdgmm_fusion_load(pixel, colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin, depth_mm,
                        rgbdgmm_fusion_share(counts[2 * s], counts[2 * s + 1]), counter, output, &in, &state);
    const int out = rgbdgmm_fuse_by_rule(&in, &state);
    rgbdgmm_fusion_store(pixel, &state, out, counter, output, fused);
}

/* Fusion stage, depth on the colour grid: its depth from the input frame. */
__kernel void rgbdgmm_fuse_stage(__global const uchar* colour_mask, __global const float* colour_margin,
                                 __global const float* colour_chroma, __global const float* colour_hue,
                                 __global const uchar* depth_mask, __global const float* depth_margin,
                                 __global const RGBDGMM_DEPTH_T* depth, __global const uint* counts,
                                 int stream_plane, __global char* counter, __global uchar* output,
                                 __global uchar* fused, int plane)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    float mm;
    RGBDGMM_DEPTH_TO_MM(depth[pixel], &mm);
    rgbdgmm_fuse_pixel(pixel, colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin, mm,
                       counts, stream_plane, counter, output, fused);
}

/* Fusion stage after registering the depth foreground: the registered
 * planes (resolve's output) in the colour grid. */
__kernel void rgbdgmm_fuse_registered_stage(__global const uchar* colour_mask, __global const float* colour_margin,
                                            __global const float* colour_chroma, __global const float* colour_hue,
                                            __global const uchar* depth_mask, __global const float* depth_margin,
                                            __global const float* depth_mm, __global const uint* counts,
                                            int stream_plane, __global char* counter, __global uchar* output,
                                            __global uchar* fused, int plane)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    rgbdgmm_fuse_pixel(pixel, colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin,
                       depth_mm[pixel], counts, stream_plane, counter, output, fused);
}
#endif

#if RGBDGMM_HAS_DEPTH
/* ---- Registration (kernel/registration.h) ----
 * The host fills zkey (and winner) with RGBDGMM_REG_NONE before the scatter;
 * each pass is its own launch on an in-order queue. */

/* Pass 1 over the depth grid: the input frame as millimetres (0 where no
 * reading; kept in mm[] for this work-item's own read), then the scatter. */
__kernel void rgbdgmm_reg_scatter_stage(rgbdgmm_reg_params p, __global const float* dir_x, __global const float* dir_y,
                                        __global const float* dir_z, __global const RGBDGMM_DEPTH_T* depth,
                                        __global float* mm, __global uint* target, __global uint* zbits,
                                        volatile __global uint* zkey, int depth_pixels)
{
    const int i = (int)get_global_id(0);
    if (i >= depth_pixels) return;
    float v;
    RGBDGMM_DEPTH_TO_MM(depth[i], &v);
    mm[i] = v;
    rgbdgmm_reg_scatter(&p, i, dir_x, dir_y, dir_z, mm, target, zbits, zkey);
}

/* Pass 2 over the depth grid. */
__kernel void rgbdgmm_reg_claim_stage(__global const uint* target, __global const uint* zbits,
                                      volatile __global uint* zkey, volatile __global uint* winner, int depth_pixels)
{
    const int i = (int)get_global_id(0);
    if (i >= depth_pixels) return;
    rgbdgmm_reg_claim(i, target, zbits, zkey, winner);
}

/* Passes 1-2 in bands (a CPU device; kernel/registration.h), first the
 * samples alone over the depth grid, as the scatter stage takes them,
 * RGBDGMM_REG_SAMPLES neighbouring ones per work-item: a whole block is a
 * loop of a constant count without branches, which the device compiler
 * vectorises as the host's compiler does RegistrationPasses::project_range... */
__kernel void rgbdgmm_reg_sample_stage(rgbdgmm_reg_params p, __global const float* dir_x, __global const float* dir_y,
                                       __global const float* dir_z, __global const RGBDGMM_DEPTH_T* depth,
                                       __global float* mm, __global uint* target, __global uint* zbits, int depth_pixels)
{
    const int first = (int)get_global_id(0) * RGBDGMM_REG_SAMPLES;
    if (first >= depth_pixels) return;
    if (first + RGBDGMM_REG_SAMPLES <= depth_pixels) {
        for (int k = 0; k < RGBDGMM_REG_SAMPLES; ++k) {
            float v;
            RGBDGMM_DEPTH_TO_MM(depth[first + k], &v);
            mm[first + k] = v;
        }
        for (int k = 0; k < RGBDGMM_REG_SAMPLES; ++k) rgbdgmm_reg_sample(&p, first + k, dir_x, dir_y, dir_z, mm, target, zbits);
        return;
    }
    for (int i = first; i < depth_pixels; ++i) {
        float v;
        RGBDGMM_DEPTH_TO_MM(depth[i], &v);
        mm[i] = v;
        rgbdgmm_reg_sample(&p, i, dir_x, dir_y, dir_z, mm, target, zbits);
    }
}

/* ... then the colour indices each depth row reaches (one work-item per row) ... */
__kernel void rgbdgmm_reg_row_range_stage(__global const uint* target, int depth_width, int depth_height,
                                          __global uint* row_first, __global uint* row_end)
{
    const int y = (int)get_global_id(0);
    if (y >= depth_height) return;
    uint first, end;
    rgbdgmm_reg_row_range(target + y * depth_width, depth_width, &first, &end);
    row_first[y] = first;
    row_end[y] = end;
}

/* ... then the nearest sample of each colour pixel, one work-item per band of
 * band_rows colour rows; band b's spare slot is
 * zkey[colour pixels + RGBDGMM_REG_SPARE_STRIDE b]. */
__kernel void rgbdgmm_reg_nearest_stage(rgbdgmm_reg_params p, int band_rows, int with_winner,
                                        __global const uint* row_first, __global const uint* row_end,
                                        __global const uint* target, __global const uint* zbits, __global uint* zkey,
                                        __global uint* winner)
{
    const int b = (int)get_global_id(0);
    const int y0 = b * band_rows;
    if (y0 >= p.colour_height) return;
    const int y1 = rgbdgmm_mini(y0 + band_rows, p.colour_height);
    const uint lo = (uint)(y0 * p.colour_width);
    const uint span = (uint)((y1 - y0) * p.colour_width);
    for (uint j = lo; j < lo + span; ++j) zkey[j] = RGBDGMM_REG_NONE;
    const uint spare = (uint)(p.colour_width * p.colour_height + RGBDGMM_REG_SPARE_STRIDE * b);
    rgbdgmm_reg_nearest_band(p.depth_width, p.depth_height, row_first, row_end, target, zbits, zkey, winner, lo, span,
                             spare, with_winner);
}

/* Pass 3 over the colour grid: registered depth, label and margin. */
__kernel void rgbdgmm_reg_resolve_stage(rgbdgmm_reg_params p, int fill, __global const uint* zkey,
                                        __global const uint* winner, __global const uchar* label_in,
                                        __global const float* margin_in, __global float* depth_out,
                                        __global uchar* label_out, __global float* margin_out)
{
    const int j = (int)get_global_id(0);
    if (j >= p.colour_width * p.colour_height) return;
    rgbdgmm_reg_resolve(&p, j % p.colour_width, j / p.colour_width, fill, zkey, winner, label_in, margin_in, depth_out,
                        label_out, margin_out);
}

/* Pass 3 of the raw-depth order over the colour grid: the registered depth
 * in the policy's depth layout (its from-mm conversion, as the host front end
 * converts it); mm_out is scratch for the millimetres. */
__kernel void rgbdgmm_reg_resolve_depth_stage(rgbdgmm_reg_params p, int fill, __global const uint* zkey,
                                              __global float* mm_out, __global RGBDGMM_DEPTH_T* depth_out)
{
    const int j = (int)get_global_id(0);
    if (j >= p.colour_width * p.colour_height) return;
    rgbdgmm_reg_resolve_depth(&p, j % p.colour_width, j / p.colour_width, fill, zkey, mm_out);
    depth_out[j] = RGBDGMM_DEPTH_FROM_MM(mm_out[j]);
}
#endif
