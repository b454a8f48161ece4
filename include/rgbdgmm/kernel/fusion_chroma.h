/* rgbdgmm/kernel/fusion_chroma.h - fusion that knows what depth cannot see:
 * depth vetoes only the colour changes that a change of light explains.
 *
 * A reading within its noise of the background (depth margin below
 * depth_veto) is no evidence against an object thinner than a few sigma_z:
 * a poster on a wall, a book on a table. What such a reading does rule out
 * is a change of the scene's light, which darkens or brightens the
 * background's own colour without moving anything. So colour's claim stands
 * against a depth background only where it is a change of colour, not of
 * brightness (mixture.h's rgbdgmm_colour_evidence):
 *
 *   hue change = colour says foreground
 *                and colour_chroma >= chroma_min   (beyond the noise)
 *                and, while the frame is being relit, colour_hue >= hue_min
 *
 *   a reading with depth margin
 *     >= depth_foreground            -> foreground (colour camouflage)
 *   the frame is being relit         -> a hue change, whatever else depth says
 *   depth margin <  depth_veto       -> a hue change (a light switch, a cast
 *                                       shadow: background)
 *   no depth reading                 -> colour with margin >= colour_alone,
 *                                       or a hue change
 *   otherwise                        -> colour decides (too close to say)
 *
 * "Being relit" is the frame context (fusion.h): colour claims more than
 * relight_share of the depth readings while depth sees them unmoved. A light
 * going off tints what it leaves lit (the lamp's warm light, the ambient's
 * blue), so each pixel's colour turns by a few degrees; then only a larger
 * turn (hue_min, a squared tangent) counts as an object, and colour alone
 * no longer decides where depth is unsure or has no reading. Outside such
 * frames any significant chroma counts, so faint colours on a wall show.
 *
 * The rule keeps no memory: it stores its output and a zero counter. Its
 * definition is written once inside RGBDGMM_FUSION_CHROMA_TEXT, like
 * fusion_margin.h's, so no comments inside it. */
#ifndef RGBDGMM_KERNEL_FUSION_CHROMA_H
#define RGBDGMM_KERNEL_FUSION_CHROMA_H

#include "compat.h"
#include "fusion.h"
#include "fusion_margin.h"

#define RGBDGMM_FUSION_CHROMA_TEXT(X)                                                                         \
    X(RGBDGMM_INLINE int rgbdgmm_fuse_chroma(const rgbdgmm_fusion_input* in, rgbdgmm_fusion_state* s,        \
                                             float depth_foreground, float depth_veto, float colour_alone,   \
                                             float chroma_min, float hue_min, float relight_share)           \
      {                                                                                                       \
          const int relit = in->colour_only_share > relight_share;                                            \
          const int hue_change = in->colour && !(in->colour_chroma < chroma_min) &&                           \
                                 (!relit || !(in->colour_hue < hue_min));                                     \
          int out;                                                                                            \
          if (in->depth_valid && !(in->depth_margin < depth_foreground))                                      \
              out = 1;                                                                                        \
          else if (relit || (in->depth_valid && in->depth_margin < depth_veto))                               \
              out = hue_change;                                                                               \
          else if (!in->depth_valid)                                                                          \
              out = (in->colour && !(in->colour_margin < colour_alone)) || hue_change;                        \
          else                                                                                                \
              out = in->colour;                                                                               \
          s->counter = 0;                                                                                     \
          s->output = out;                                                                                    \
          return out;                                                                                         \
      })

RGBDGMM_FUSION_CHROMA_TEXT(RGBDGMM_FUSION_EMIT)

#endif /* RGBDGMM_KERNEL_FUSION_CHROMA_H */
