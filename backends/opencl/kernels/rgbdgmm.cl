/* backends/opencl/kernels/rgbdgmm.cl - the OpenCL backend's kernels: thin
 * __kernel wrappers, one work-item per pixel, around the shared per-pixel
 * code of include/rgbdgmm/kernel/ (the very text the scalar backend runs).
 *
 * Embedded at build time (cmake/embed_kernels.cmake) after compat.h,
 * params.h, state.h, mixture.h, fusion.h, pixel.h, atomic.h and
 * registration.h; the host puts the
 * fusion rule's source (policy.hpp, kernel_source()) between those and this
 * file. The policy arrives as -D defines:
 *   RGBDGMM_MODES            M
 *   RGBDGMM_COLOUR_CHANNELS  3, or 4 for the augmented B,G,R,D mixture
 *   RGBDGMM_AUGMENTED        1 when colour carries depth as a 4th channel
 *   RGBDGMM_DEPTH_LAYOUT     0 none, 1 uint16 millimetres, 2 float metres
 *   RGBDGMM_FUSES            1 when colour and depth masks are fused
 * Frames arrive packed (row stride = width), so a pixel's index is its
 * offset in every plane and input.
 */
#pragma OPENCL FP_CONTRACT OFF

#if RGBDGMM_DEPTH_LAYOUT == 1
typedef ushort rgbdgmm_depth_t;
RGBDGMM_INLINE int rgbdgmm_load_depth(__global const rgbdgmm_depth_t* depth, int pixel, float* mm)
{
    return rgbdgmm_depth16_to_mm(depth[pixel], mm);
}
#elif RGBDGMM_DEPTH_LAYOUT == 2
typedef float rgbdgmm_depth_t;
RGBDGMM_INLINE int rgbdgmm_load_depth(__global const rgbdgmm_depth_t* depth, int pixel, float* mm)
{
    return rgbdgmm_depth_metres_to_mm(depth[pixel], mm);
}
#else
typedef float rgbdgmm_depth_t;
RGBDGMM_INLINE int rgbdgmm_load_depth(__global const rgbdgmm_depth_t* depth, int pixel, float* mm)
{
    (void)depth;
    (void)pixel;
    *mm = 0.0f;
    return 0;
}
#endif

/* Colour (or augmented) mixture stage. */
__kernel void rgbdgmm_colour_stage(__global float* weight, __global float* variance, __global float* mean,
                                   __global uchar* modes_used, __global const uchar* colour,
                                   __global const rgbdgmm_depth_t* depth, int plane, rgbdgmm_mixture_params p,
                                   float augmented_scale, __global uchar* mask, __global float* margin,
                                   __global float* chroma, __global float* hue)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    float obs[RGBDGMM_MAX_CHANNELS];
    rgbdgmm_load_bgr8(colour, pixel, obs);
#if RGBDGMM_AUGMENTED
    {
        float mm;
        obs[3] = rgbdgmm_load_depth(depth, pixel, &mm) ? mm * augmented_scale : 0.0f;
    }
#else
    (void)depth;
    (void)augmented_scale;
#endif
    int label;
    float m, c, h;
    rgbdgmm_mixture_update(weight, variance, mean, modes_used, pixel, plane, RGBDGMM_MODES, RGBDGMM_COLOUR_CHANNELS,
                           obs, 1, p, &label, &m, &c, &h);
    mask[pixel] = (uchar)label;
    margin[pixel] = m;
    chroma[pixel] = c;
    hue[pixel] = h;
}

/* Depth mixture stage: a pixel with no reading keeps its model, is labelled
 * background and gets the no-reading margin (as the scalar backend). */
__kernel void rgbdgmm_depth_stage(__global float* weight, __global float* variance, __global float* mean,
                                  __global uchar* modes_used, __global const rgbdgmm_depth_t* depth, int plane,
                                  rgbdgmm_mixture_params p, __global uchar* mask, __global float* margin)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    float mm;
    int label = RGBDGMM_LABEL_BACKGROUND;
    float m = RGBDGMM_MARGIN_NO_READING;
    float unused_chroma, unused_hue;
    if (rgbdgmm_load_depth(depth, pixel, &mm))
        rgbdgmm_mixture_update(weight, variance, mean, modes_used, pixel, plane, RGBDGMM_MODES, 1, &mm, 1, p, &label, &m,
                               &unused_chroma, &unused_hue);
    mask[pixel] = (uchar)label;
    margin[pixel] = m;
}

#if RGBDGMM_FUSES
/* The frame context's counts (kernel/fusion.h), added into counts[0]
 * (colour only) and counts[1] (readings), which the host zeroes first.
 * Work-item i visits pixels i, i + stride, ...: neighbouring items read
 * neighbouring bytes, and one atomic per counter and item suffices. */
__kernel void rgbdgmm_fusion_count_stage(__global const uchar* colour_mask, __global const float* depth_margin,
                                         volatile __global uint* counts, int plane, int stride)
{
    uint colour_only = 0u;
    uint readings = 0u;
    for (int p = (int)get_global_id(0); p < plane; p += stride) {
        readings += (uint)rgbdgmm_fusion_has_reading(depth_margin[p]);
        colour_only += (uint)rgbdgmm_fusion_colour_only(colour_mask[p], depth_margin[p]);
    }
    if (colour_only) atomic_add(&counts[0], colour_only);
    if (readings) atomic_add(&counts[1], readings);
}

/* One pixel of fusion: the policy's rule through RGBDGMM_FUSE(in, state),
 * given the depth evidence (mask, margin, mm) in the colour grid. */
RGBDGMM_INLINE void rgbdgmm_fuse_pixel(int pixel, __global const uchar* colour_mask, __global const float* colour_margin,
                                       __global const float* colour_chroma, __global const float* colour_hue,
                                       __global const uchar* depth_mask, __global const float* depth_margin,
                                       float depth_mm, __global const uint* counts, __global char* counter,
                                       __global uchar* output, __global uchar* fused)
{
    const rgbdgmm_fusion_input f = rgbdgmm_fusion_make_input(
        colour_mask[pixel], colour_margin[pixel], colour_chroma[pixel], colour_hue[pixel], depth_mask[pixel],
        depth_margin[pixel], depth_mm, rgbdgmm_fusion_share(counts[0], counts[1]));
    rgbdgmm_fusion_state st;
    st.counter = counter[pixel];
    st.output = output[pixel];
    const int out = RGBDGMM_FUSE(&f, &st);
    counter[pixel] = (char)st.counter;
    output[pixel] = (uchar)st.output;
    fused[pixel] = (uchar)(out ? RGBDGMM_LABEL_FOREGROUND : RGBDGMM_LABEL_BACKGROUND);
}

/* Fusion stage, depth on the colour grid: its depth from the input frame. */
__kernel void rgbdgmm_fuse_stage(__global const uchar* colour_mask, __global const float* colour_margin,
                                 __global const float* colour_chroma, __global const float* colour_hue,
                                 __global const uchar* depth_mask, __global const float* depth_margin,
                                 __global const rgbdgmm_depth_t* depth, __global const uint* counts,
                                 __global char* counter, __global uchar* output, __global uchar* fused, int plane)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    float mm;
    rgbdgmm_load_depth(depth, pixel, &mm);
    rgbdgmm_fuse_pixel(pixel, colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin, mm,
                       counts, counter, output, fused);
}

/* Fusion stage after registering the depth foreground: the registered
 * planes (resolve's output) in the colour grid. */
__kernel void rgbdgmm_fuse_registered_stage(__global const uchar* colour_mask, __global const float* colour_margin,
                                            __global const float* colour_chroma, __global const float* colour_hue,
                                            __global const uchar* depth_mask, __global const float* depth_margin,
                                            __global const float* depth_mm, __global const uint* counts,
                                            __global char* counter, __global uchar* output, __global uchar* fused,
                                            int plane)
{
    const int pixel = (int)get_global_id(0);
    if (pixel >= plane) return;
    rgbdgmm_fuse_pixel(pixel, colour_mask, colour_margin, colour_chroma, colour_hue, depth_mask, depth_margin,
                       depth_mm[pixel], counts, counter, output, fused);
}
#endif

/* ---- Registration (kernel/registration.h), one work-item per pixel ----
 * The host fills zkey (and winner) with RGBDGMM_REG_NONE before the scatter;
 * each pass is its own launch on an in-order queue. */

/* Pass 1 over the depth grid: the input frame as millimetres (kept in mm[]
 * for this work-item's own read), then the scatter. */
__kernel void rgbdgmm_reg_scatter_stage(rgbdgmm_reg_params p, __global const float* dir_x, __global const float* dir_y,
                                        __global const float* dir_z, __global const rgbdgmm_depth_t* depth,
                                        __global float* mm, __global uint* target, __global uint* zbits,
                                        volatile __global uint* zkey, int depth_pixels)
{
    const int i = (int)get_global_id(0);
    if (i >= depth_pixels) return;
    float v;
    mm[i] = rgbdgmm_load_depth(depth, i, &v) ? v : 0.0f;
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

/* Pass 3 of the raw-depth order over the colour grid: the registered depth,
 * written in the policy's depth layout exactly as the host front end
 * converts it (whole mm for 16-bit, mm * 0.001f for float metres); mm_out is
 * scratch for the millimetres. */
__kernel void rgbdgmm_reg_resolve_depth_stage(rgbdgmm_reg_params p, int fill, __global const uint* zkey,
                                              __global float* mm_out, __global rgbdgmm_depth_t* depth_out)
{
    const int j = (int)get_global_id(0);
    if (j >= p.colour_width * p.colour_height) return;
    rgbdgmm_reg_resolve_depth(&p, j % p.colour_width, j / p.colour_width, fill, zkey, mm_out);
#if RGBDGMM_DEPTH_LAYOUT == 1
    depth_out[j] = (ushort)rgbdgmm_round_clamp(mm_out[j], 0, 65535);
#else
    depth_out[j] = mm_out[j] * 0.001f;
#endif
}
