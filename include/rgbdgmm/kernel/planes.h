/* rgbdgmm/kernel/planes.h - the plane table: every per-pixel output of a
 * frame, once, in groups by the stage that writes it. A group is a list of
 * P(G(element type), name), written in the kernel dialect (compat.h) so that
 * both languages read it:
 *   frame.hpp       Result's members, each plane's index, source and size
 *                   (what the Segmenter allocates and the OpenCL engine
 *                   keeps buffers for and downloads);
 *   kernel/stages.h each mixture stage's output struct;
 *   host/rows.hpp   that struct over a Result;
 *   stage_list.h    the mixture kernels' output parameters, and the OpenCL
 *                   engine their arguments.
 * A new output plane is one line here, its store in kernel/stages.h and the
 * arithmetic that gives its value (CONTRIBUTING.md, "Adding a plane"). */
#ifndef RGBDGMM_KERNEL_PLANES_H
#define RGBDGMM_KERNEL_PLANES_H

#include "compat.h"

/* The colour mixture's, in the colour grid. */
#define RGBDGMM_COLOUR_PLANES(P, G)                                                                      \
    P(G(rgbdgmm_u8), colour_mask) /* 255 foreground, 0 background, or the shadow value */               \
    P(G(float), colour_margin)    /* distance to the background in units of its threshold (mixture.h) */ \
    P(G(float), colour_chroma)    /* what no change of brightness explains, in noise variances */        \
    P(G(float), colour_hue)       /* squared tangent of the angle between the pixel's and the background's colour */

/* The depth mixture's, in its grid (the depth camera's when the depth
 * foreground is registered, else the colour grid). */
#define RGBDGMM_DEPTH_PLANES(P, G)                                             \
    P(G(rgbdgmm_u8), depth_mask) /* 0 also where depth has no reading */      \
    P(G(float), depth_margin)    /* RGBDGMM_MARGIN_NO_READING where none */

/* The final answer, in the colour grid: the fusion, or the one mask there is. */
#define RGBDGMM_FUSION_PLANES(P, G) P(G(rgbdgmm_u8), fused_mask)

/* The depth foreground registered into the colour grid (registration.h). */
#define RGBDGMM_REGISTRATION_PLANES(P, G)                                                   \
    P(G(rgbdgmm_u8), registered_depth_mask)  /* 0 where no depth sample landed */            \
    P(G(float), registered_depth_margin)     /* RGBDGMM_MARGIN_NO_READING where none landed */ \
    P(G(float), registered_depth_mm)         /* the sample's depth in the colour camera, 0 = none */

#endif /* RGBDGMM_KERNEL_PLANES_H */
