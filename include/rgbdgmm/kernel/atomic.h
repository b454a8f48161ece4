/* rgbdgmm/kernel/atomic.h - the one integer atomic the kernels need: an
 * unsigned 32-bit minimum, spelled once for both dialects (see compat.h).
 *
 * Minimum is commutative and associative, so however work-items or threads
 * interleave, a buffer that only ever receives rgbdgmm_atomic_min_u32 ends
 * with the same bits. That is what makes the registration scatter
 * deterministic without ordering the writers.
 *
 *   OpenCL C 1.2: atomic_min on volatile __global uint* (core since 1.1).
 *   C++:          a compare-and-swap loop (GCC/Clang __atomic builtins, or
 *                 MSVC's _InterlockedCompareExchange), relaxed ordering: the
 *                 buffers are only read after the pass that writes them has
 *                 been joined, which orders everything.
 */
#ifndef RGBDGMM_KERNEL_ATOMIC_H
#define RGBDGMM_KERNEL_ATOMIC_H

#include "compat.h"

#ifdef __OPENCL_C_VERSION__

typedef uint rgbdgmm_u32;
/* Qualifier for a buffer that receives atomics. */
#define RGBDGMM_ATOMIC_GLOBAL volatile __global

RGBDGMM_INLINE void rgbdgmm_atomic_min_u32(volatile __global uint* p, uint v) { atomic_min(p, v); }

#else

typedef std::uint32_t rgbdgmm_u32;
#define RGBDGMM_ATOMIC_GLOBAL

#if defined(_MSC_VER) && !defined(__clang__)
#include <intrin.h>
RGBDGMM_INLINE void rgbdgmm_atomic_min_u32(rgbdgmm_u32* p, rgbdgmm_u32 v)
{
    volatile long* q = (volatile long*)p;
    long cur = *q;
    while (v < (rgbdgmm_u32)cur) {
        long seen = _InterlockedCompareExchange(q, (long)v, cur);
        if (seen == cur) break;
        cur = seen;
    }
}
#else
RGBDGMM_INLINE void rgbdgmm_atomic_min_u32(rgbdgmm_u32* p, rgbdgmm_u32 v)
{
    rgbdgmm_u32 cur = __atomic_load_n(p, __ATOMIC_RELAXED);
    /* On failure the builtin reloads cur; stop once v is no longer smaller. */
    while (v < cur && !__atomic_compare_exchange_n(p, &cur, v, 1, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
}
#endif

#endif /* __OPENCL_C_VERSION__ */

#endif /* RGBDGMM_KERNEL_ATOMIC_H */
