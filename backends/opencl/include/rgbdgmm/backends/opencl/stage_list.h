/* rgbdgmm/backends/opencl/stage_list.h - the OpenCL backend's entry points,
 * listed once: each stage's name and parameters, in order. The kernel file
 * (kernels/rgbdgmm.cl) declares every kernel from this list (RGBDGMM_KERNEL),
 * and the engine sets every kernel's arguments through it (stages.hpp:
 * run_stage<S>, whose static_assert checks the host's argument types against
 * the list, in order), so the two cannot disagree.
 *
 * RGBDGMM_STAGES(S) calls S(name, parameters) for each stage, its kernel
 * being rgbdgmm_<name>. The parameters are a list P(type, name), a type
 * being G(t) (__global t*: a cl_mem on the host) or V(t) (by value, the same
 * type in both languages); every kernel ends with one more, `int items`: how
 * many items of its grid have work (pixels, rows or bands), which the work-items
 * past it skip. Written in the kernel dialect (kernel/compat.h); the host
 * reads the element types only through G, which drops them. */
#ifndef RGBDGMM_BACKENDS_OPENCL_STAGE_LIST_H
#define RGBDGMM_BACKENDS_OPENCL_STAGE_LIST_H

#include "rgbdgmm/kernel/planes.h"

/* The mixture stages: items = pixels of the plane, RGBDGMM_LANES per
 * work-item; their outputs are kernel/planes.h's groups, last. */
#define RGBDGMM_MIXTURE_PLANES(P, G, V) P(G(float), weight) P(G(float), variance) P(G(float), mean) P(G(uchar), modes_used)
#define RGBDGMM_COLOUR_STAGE(P, G, V)                                                                       \
    RGBDGMM_MIXTURE_PLANES(P, G, V) P(G(const RGBDGMM_COLOUR_T), colour) P(G(const RGBDGMM_DEPTH_T), depth) \
    P(V(rgbdgmm_mixture_params), p) P(V(float), augmented_scale) RGBDGMM_COLOUR_PLANES(P, G)
#define RGBDGMM_DEPTH_STAGE(P, G, V)                                                                  \
    RGBDGMM_MIXTURE_PLANES(P, G, V) P(G(const RGBDGMM_DEPTH_T), depth) P(V(rgbdgmm_mixture_params), p) \
    RGBDGMM_DEPTH_PLANES(P, G)

/* Fusion: items = the count's work-items (stride per stream), or pixels;
 * the fused pixels' depth from depth_mm where registered, else from depth. */
#define RGBDGMM_FUSION_COUNT_STAGE(P, G, V) \
    P(G(const uchar), colour_mask) P(G(const float), depth_margin) P(G(volatile uint), counts) P(V(int), stream_plane) \
    P(V(int), stride)
#define RGBDGMM_FUSE_STAGE(P, G, V)                                                                             \
    P(G(const uchar), colour_mask) P(G(const float), colour_margin) P(G(const float), colour_chroma)            \
    P(G(const float), colour_hue) P(G(const uchar), depth_mask) P(G(const float), depth_margin) P(G(char), counter) \
    P(G(uchar), output) P(G(uchar), fused) P(G(const uint), counts) P(V(int), stream_plane) P(V(int), registered) \
    P(G(const float), depth_mm) P(G(const RGBDGMM_DEPTH_T), depth)

/* The spatial stage (kernel/spatial.h): items = bands, per_stream in each
 * stream's rows, each with its row of `column` scratch. */
#define RGBDGMM_SPATIAL_STAGE(P, G, V)                                                                          \
    P(G(const uchar), answer) P(G(uchar), fused) P(G(ushort), column) P(V(int), width) P(V(int), stream_rows) \
    P(V(int), per_stream) P(V(int), radius) P(V(int), keep)

/* Registration (kernel/registration.h): items = depth pixels (sample, claim),
 * depth rows (row_range), bands (nearest) or colour pixels (resolve). */
#define RGBDGMM_REG_SAMPLE_STAGE(P, G, V)                                                            \
    P(V(rgbdgmm_reg_params), p) P(V(int), per_item) P(V(int), scatter) P(G(const float), dir_x)          \
    P(G(const float), dir_y) P(G(const float), dir_z) P(G(const RGBDGMM_DEPTH_T), depth) P(G(float), mm) \
    P(G(uint), target) P(G(uint), zbits) P(G(volatile uint), zkey)
#define RGBDGMM_REG_CLAIM_STAGE(P, G, V) \
    P(G(const uint), target) P(G(const uint), zbits) P(G(volatile uint), zkey) P(G(volatile uint), winner)
#define RGBDGMM_REG_ROW_RANGE_STAGE(P, G, V) \
    P(G(const uint), target) P(V(int), depth_width) P(G(uint), row_first) P(G(uint), row_end)
#define RGBDGMM_REG_NEAREST_STAGE(P, G, V)                                                                   \
    P(V(rgbdgmm_reg_params), p) P(V(int), band_rows) P(V(int), with_winner) P(G(const uint), row_first)      \
    P(G(const uint), row_end) P(G(const uint), target) P(G(const uint), zbits) P(G(uint), zkey) P(G(uint), winner)
#define RGBDGMM_REG_RESOLVE_STAGE(P, G, V)                                                                 \
    P(V(rgbdgmm_reg_params), p) P(V(int), fill) P(G(const uint), zkey) P(G(const uint), winner)            \
    P(G(const uchar), label_in) P(G(const float), margin_in) P(G(float), depth_out) P(G(uchar), label_out) \
    P(G(float), margin_out)
#define RGBDGMM_REG_RESOLVE_DEPTH_STAGE(P, G, V) \
    P(V(rgbdgmm_reg_params), p) P(V(int), fill) P(G(const uint), zkey) P(G(float), mm_out) P(G(RGBDGMM_DEPTH_T), depth_out)

#define RGBDGMM_STAGES(S)                                                                              \
    S(colour_stage, RGBDGMM_COLOUR_STAGE) S(depth_stage, RGBDGMM_DEPTH_STAGE)                           \
    S(fusion_count_stage, RGBDGMM_FUSION_COUNT_STAGE) S(fuse_stage, RGBDGMM_FUSE_STAGE)                 \
    S(spatial_stage, RGBDGMM_SPATIAL_STAGE)                                                             \
    S(reg_sample_stage, RGBDGMM_REG_SAMPLE_STAGE) S(reg_claim_stage, RGBDGMM_REG_CLAIM_STAGE)           \
    S(reg_row_range_stage, RGBDGMM_REG_ROW_RANGE_STAGE) S(reg_nearest_stage, RGBDGMM_REG_NEAREST_STAGE) \
    S(reg_resolve_stage, RGBDGMM_REG_RESOLVE_STAGE) S(reg_resolve_depth_stage, RGBDGMM_REG_RESOLVE_DEPTH_STAGE)

#endif /* RGBDGMM_BACKENDS_OPENCL_STAGE_LIST_H */
