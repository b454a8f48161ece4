/* rgbdgmm/kernel/fusion.h - what a fusion rule sees, and List 1 of the paper.
 *
 * A fusion rule decides one colour-frame pixel's fused output from the colour
 * and the (registered) depth evidence, with two numbers of per-pixel memory:
 * a small signed counter and its previous output. Rules are written in the
 * kernel dialect (compat.h) so every backend runs the same text.
 */
#ifndef RGBDGMM_KERNEL_FUSION_H
#define RGBDGMM_KERNEL_FUSION_H

#include "compat.h"
#include "mixture.h"

typedef struct rgbdgmm_fusion_input {
    int colour;          /* 1 where the colour mask says foreground (255), 0 for background or shadow */
    int depth;           /* 1 where the depth mask says foreground; 0 otherwise */
    int depth_valid;     /* 0 where depth has no reading at this pixel */
    int colour_shadow;   /* 1 where the colour mask says shadow */
    float colour_margin; /* colour mixture's margin (mixture.h); < 1 roughly means background */
    float colour_chroma; /* what no change of brightness explains, in noise variances: chi-square, 2 d.o.f. (mixture.h) */
    float colour_hue;    /* squared tangent of the angle between the pixel's and the background's colour */
    float depth_margin;  /* depth mixture's margin; meaningless where depth_valid == 0 */
    float depth_mm;      /* the depth reading in millimetres; 0 where none */
    float colour_only_share; /* the whole frame's rgbdgmm_fusion_share, the same for every pixel
                                (0 for a rule that declares uses_frame_context = false, fusion_rule.hpp) */
} rgbdgmm_fusion_input;

/* The frame context every rule is given: of the pixels with a depth
 * reading, the share where colour claims foreground while depth sees its
 * background (margin < 1). A change of illumination makes colour claim most
 * of the frame at once while depth sees nothing move; objects, however
 * large, rarely cover that much of it. The counts are integers summed over
 * the fusion grid, so every backend's share has the same bits. */
RGBDGMM_INLINE int rgbdgmm_fusion_has_reading(float depth_margin) { return depth_margin >= 0.0f; }
RGBDGMM_INLINE int rgbdgmm_fusion_colour_only(int colour_label, float depth_margin)
{
    return colour_label == RGBDGMM_LABEL_FOREGROUND && depth_margin >= 0.0f && depth_margin < 1.0f;
}
RGBDGMM_INLINE float rgbdgmm_fusion_share(unsigned colour_only, unsigned readings)
{
    return readings > 0u ? (float)colour_only / (float)readings : 0.0f;
}

/* One pixel's input, from the stages' outputs in the fusion grid. */
RGBDGMM_INLINE rgbdgmm_fusion_input rgbdgmm_fusion_make_input(int colour_label, float colour_margin, float colour_chroma,
                                                              float colour_hue, int depth_label, float depth_margin,
                                                              float depth_mm, float share)
{
    rgbdgmm_fusion_input f;
    f.colour = colour_label == RGBDGMM_LABEL_FOREGROUND;
    f.colour_shadow = colour_label != RGBDGMM_LABEL_FOREGROUND && colour_label != RGBDGMM_LABEL_BACKGROUND;
    f.colour_margin = colour_margin;
    f.colour_chroma = colour_chroma;
    f.colour_hue = colour_hue;
    f.depth_margin = depth_margin;
    f.depth_valid = rgbdgmm_fusion_has_reading(depth_margin);
    f.depth = depth_label == RGBDGMM_LABEL_FOREGROUND;
    f.depth_mm = depth_mm;
    f.colour_only_share = share;
    return f;
}

typedef struct rgbdgmm_fusion_state {
    int counter; /* rule-defined; starts at 0 */
    int output;  /* previous fused output, 0 or 1; starts at 0 */
} rgbdgmm_fusion_state;

/* List 1 of Amamra, Mouats and Aouf, as printed, with hysteresis length k:
 *
 *   colour == depth:          output = depth, counter = 0
 *   otherwise, counter == +k: output = colour, counter = 0
 *              counter == -k: output = depth,  counter = 0
 *              output == colour: counter += 1
 *              else:             counter -= 1
 *
 * "output" on the right is the previous output. What this does:
 *   - agreement wins at once;
 *   - a disagreement in one direction never changes the output: the counter
 *     climbs towards the side the output already agrees with, and at +-k takes
 *     that same side again - the pixel keeps the state it had before the
 *     confusion, as the paper's prose says;
 *   - the output changes on a disagreement only when the counter has reached
 *     +-k and the current frame's disagreement has flipped direction (e.g. from
 *     output 0: k frames of colour 0 / depth 1, then colour 1 / depth 0 gives 1).
 * Start state: output 0 (background), counter 0.
 * Where depth has no reading the fused output follows colour: the pixel is
 * treated as if depth agreed with colour (output = colour, counter = 0). */
RGBDGMM_INLINE int rgbdgmm_fuse_list1(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* s, int k)
{
    int depth = in->depth_valid ? in->depth : in->colour;
    if (in->colour == depth) {
        s->output = depth;
        s->counter = 0;
    } else if (s->counter == k) {
        s->output = in->colour;
        s->counter = 0;
    } else if (s->counter == -k) {
        s->output = depth;
        s->counter = 0;
    } else if (s->output == in->colour) {
        s->counter += 1;
    } else {
        s->counter -= 1;
    }
    return s->output;
}

#endif /* RGBDGMM_KERNEL_FUSION_H */
