/* rgbdgmm/kernel/spatial.h - the spatial-coherence stage: after the per-pixel
 * answer, a vote over each pixel's k x k window (clipped to its image, one
 * stream's rows). Foreground stays foreground while more than `keep` eighths
 * of the window are foreground; anything else becomes foreground where more
 * than half is. So specks vanish and pinholes and notches close. keep = 4 is
 * the strict majority both ways, a binary median; keep = 1 also keeps a
 * line one pixel wide through the window (k of k^2 pixels, more than an
 * eighth up to k = 7) and an object's corner (a quarter of the window and
 * more), which a median erodes, while independent false alarms at a rate p
 * fill more than an eighth of a 5 x 5 window with a probability of about
 * 12650 p^4 (2e-3 at p = 2 %). Clusters of false alarms (waving leaves)
 * survive keep = 1 more often: examples/spatial_study measures both rules.
 * Integer counts only, so every backend and every cut of the rows into
 * bands gives the same bytes; k = 1 is the identity. Only the foreground
 * label counts: a shadow stays a shadow unless its window makes it
 * foreground. */
#ifndef RGBDGMM_KERNEL_SPATIAL_H
#define RGBDGMM_KERNEL_SPATIAL_H

#include "compat.h"
#include "mixture.h"

/* The largest window (odd sizes 1, 3, ..., this). */
#define RGBDGMM_SPATIAL_MAX_WINDOW 15

RGBDGMM_INLINE int rgbdgmm_spatial_fg(rgbdgmm_u8 label) { return label == RGBDGMM_LABEL_FOREGROUND; }

/* A pixel's label from `count` foreground pixels among the `area` of its window. */
RGBDGMM_INLINE rgbdgmm_u8 rgbdgmm_spatial_vote(int count, int area, int keep, rgbdgmm_u8 centre)
{
    if (rgbdgmm_spatial_fg(centre))
        return (rgbdgmm_u8)(8 * count > keep * area ? RGBDGMM_LABEL_FOREGROUND : RGBDGMM_LABEL_BACKGROUND);
    return 2 * count > area ? (rgbdgmm_u8)RGBDGMM_LABEL_FOREGROUND : centre;
}

/* Rows [y0, y1) of `dst` from `src` (planes of rows `width` pixels long, src
 * and dst apart), for windows of radius r (k = 2 r + 1) and the rule `keep`
 * within the image of rows [top, bottom). The count is a box sum, so its
 * cost does not grow with k: `column` (width entries of scratch) holds each
 * column's foreground count over the window's rows, moved down one row at a
 * time, and a running sum moves the window along the row. Reads src rows
 * y0 - r .. y1 - 1 + r (clipped), the halo a band needs. */
RGBDGMM_INLINE void rgbdgmm_spatial_rows(RGBDGMM_GLOBAL const rgbdgmm_u8* src, RGBDGMM_GLOBAL rgbdgmm_u8* dst, int width,
                                         int top, int bottom, int y0, int y1, int r, int keep,
                                         RGBDGMM_GLOBAL rgbdgmm_u16* column)
{
    if (y0 >= y1) return;
    for (int x = 0; x < width; ++x) column[x] = 0;
    for (int y = rgbdgmm_maxi(top, y0 - r); y < rgbdgmm_mini(bottom, y0 + r + 1); ++y)
        for (int x = 0; x < width; ++x) column[x] = (rgbdgmm_u16)(column[x] + rgbdgmm_spatial_fg(src[y * width + x]));
    for (int y = y0; y < y1; ++y) {
        if (y > y0) {
            const int enter = y + r, leave = y - r - 1;
            if (enter < bottom)
                for (int x = 0; x < width; ++x)
                    column[x] = (rgbdgmm_u16)(column[x] + rgbdgmm_spatial_fg(src[enter * width + x]));
            if (leave >= top)
                for (int x = 0; x < width; ++x)
                    column[x] = (rgbdgmm_u16)(column[x] - rgbdgmm_spatial_fg(src[leave * width + x]));
        }
        const int rows = rgbdgmm_mini(bottom - 1, y + r) - rgbdgmm_maxi(top, y - r) + 1;
        int count = 0;
        for (int x = 0; x < rgbdgmm_mini(width, r); ++x) count += column[x];
        for (int x = 0; x < width; ++x) {
            if (x + r < width) count += column[x + r];
            if (x - r - 1 >= 0) count -= column[x - r - 1];
            const int columns = rgbdgmm_mini(width - 1, x + r) - rgbdgmm_maxi(0, x - r) + 1;
            dst[y * width + x] = rgbdgmm_spatial_vote(count, rows * columns, keep, src[y * width + x]);
        }
    }
}

#endif /* RGBDGMM_KERNEL_SPATIAL_H */
