/* rgbdgmm/kernel/compat.h - the dialect every file in kernel/ is written in.
 *
 * The per-pixel arithmetic is written once and compiled three ways: as C++17 by
 * the scalar and threaded backends, and as OpenCL C 1.2 by the OpenCL backend,
 * which embeds these very files. So kernel/ code keeps to the common subset:
 *   - no templates, references, classes, overloading or standard headers;
 *   - only + - * /, sqrt, comparisons and integer operations on floats, every
 *     float literal with an f suffix, sums in a fixed, written order;
 *   - min/max/clamp/rounding from this header only (OpenCL's builtins and
 *     std:: ones differ in NaN and rounding corners);
 *   - pointers into frame-sized memory carry RGBDGMM_GLOBAL (and
 *     RGBDGMM_RESTRICT where a loop's planes never alias, so that it
 *     vectorises).
 * With floating-point contraction off on both sides (-ffp-contract=off for the
 * host, the pragma below on the device) every backend then rounds identically.
 */
#ifndef RGBDGMM_KERNEL_COMPAT_H
#define RGBDGMM_KERNEL_COMPAT_H

#ifdef __OPENCL_C_VERSION__
#pragma OPENCL FP_CONTRACT OFF
#define RGBDGMM_GLOBAL __global
#define RGBDGMM_INLINE inline
#define RGBDGMM_RESTRICT restrict
typedef char rgbdgmm_i8;
typedef uchar rgbdgmm_u8;
typedef ushort rgbdgmm_u16;
#else
#include <cmath>
#include <cstdint>
#include <cstring>
#define RGBDGMM_GLOBAL
#define RGBDGMM_INLINE static inline
#define RGBDGMM_RESTRICT __restrict
typedef std::int8_t rgbdgmm_i8;
typedef std::uint8_t rgbdgmm_u8;
typedef std::uint16_t rgbdgmm_u16;
#endif

/* Per-pixel functions the compiler must inline into the backends' row loops
 * and the kernels: there the mixture size and channel count are compile-time
 * constants, and a call per pixel would cost more than the work it saves
 * (bench/bench_mixture shows it); an OpenCL compiler such as PoCL's can then
 * also run neighbouring work-items side by side, which it does not across a
 * call. Inlining changes no result: every float operation stays as written.
 * RGBDGMM_HOT_HOST is for the host alone: the mixture update, which already
 * runs lanes of pixels per work-item, PoCL runs more slowly (and on a deeper
 * stack) inlined into its work-group loops than called. */
#if defined(__GNUC__) || defined(__clang__)
#define RGBDGMM_HOT __attribute__((always_inline))
#else
#define RGBDGMM_HOT
#endif
#if !defined(__OPENCL_C_VERSION__) && (defined(__GNUC__) || defined(__clang__))
#define RGBDGMM_HOT_HOST __attribute__((always_inline))
#else
#define RGBDGMM_HOT_HOST
#endif

/* Lanes: the mixture update (mixture.h) runs RGBDGMM_LANES neighbouring
 * pixels side by side, one per lane of a lane vector:
 *   rgbdgmm_vf  RGBDGMM_LANES floats      rgbdgmm_vi  RGBDGMM_LANES ints
 * On the host it is a GCC/Clang vector (vector_size), which the compiler
 * maps onto the target's SIMD registers: 4 lanes for SSE2, 8 with AVX, 16
 * with AVX-512F, unless RGBDGMM_LANES is defined beforehand (to 1, 2, 4, 8
 * or 16; wider than the target's registers works, slowly, and GCC warns
 * with -Wpsabi). In OpenCL C a work-item runs RGBDGMM_LANES pixels (the
 * engine's -D define: 1 on GPUs, where the device's own SIMD runs
 * neighbouring work-items side by side, more on CPU devices such as PoCL's),
 * and a lane vector is then floatN / intN; with one lane, here or on the
 * host, a plain float or int. Every lane does its own pixel's arithmetic,
 * operation for operation, so the lane count never changes a result:
 * results and states are the same bytes whatever the width (which the
 * cross-check tests compare).
 *
 * The common subset of the two dialects that kernel/ code keeps to:
 *   - + - * / and comparisons on lane vectors, and a lane vector with a
 *     scalar; comparisons give a mask (nonzero where true: 1 in OpenCL C's
 *     scalars, -1 in vectors), combined with & and |, negated with == 0,
 *     and never used as a number;
 *   - mask ? a : b, lane by lane, with a and b lane vectors (splat a
 *     constant with rgbdgmm_splatf / rgbdgmm_splati);
 *   - rgbdgmm_any(mask): whether some lane is set, the only way lanes may
 *     steer control flow (all lanes then take the same branch);
 *   - memory through rgbdgmm_vload / rgbdgmm_vstore(_masked) and their u8
 *     forms, RGBDGMM_LANES neighbouring values at a time (in OpenCL C from
 *     any address space). */
#ifdef __OPENCL_C_VERSION__
#ifndef RGBDGMM_LANES
#define RGBDGMM_LANES 1
#endif
#elif !defined(RGBDGMM_LANES)
#if defined(__AVX512F__)
#define RGBDGMM_LANES 16
#elif defined(__AVX__)
#define RGBDGMM_LANES 8
#else
#define RGBDGMM_LANES 4
#endif
#endif
#if RGBDGMM_LANES != 1 && RGBDGMM_LANES != 2 && RGBDGMM_LANES != 4 && RGBDGMM_LANES != 8 && RGBDGMM_LANES != 16
#error "rgbdgmm: RGBDGMM_LANES must be 1, 2, 4, 8 or 16"
#endif

/* a##n with n's value: lanes16, float16, vload16, ... */
#define RGBDGMM_LANE_CAT(a, n) a##n
#define RGBDGMM_LANE_NAME(a, n) RGBDGMM_LANE_CAT(a, n)

#ifndef __OPENCL_C_VERSION__
/* Host code whose types or loops depend on the lane count sits in an inline
 * namespace of this name (rgbdgmm::lanes16, ...): the host's stage functions
 * (host/rows.hpp) and every engine that runs them, and with the backend tags every template
 * instantiated on them (Segmenter, StreamBatch, AnySegmenterOf), and the
 * OpenCV subtractors, which make their models on them. So
 * translation units compiled for different targets (hence lane counts) can
 * be linked into one program, each keeping its own inline bodies; the kernel
 * functions themselves are static. tests/lane_abi checks it. */
#define RGBDGMM_LANE_ABI RGBDGMM_LANE_NAME(lanes, RGBDGMM_LANES)
#endif

#if RGBDGMM_LANES == 1
/* One lane, in OpenCL C or a one-lane host build: plain scalars (on the host
 * GCC's one-element vectors are avoided: g++ 12 -O3 was seen to mis-handle
 * them). */
typedef float rgbdgmm_vf;
typedef int rgbdgmm_vi;
#define rgbdgmm_splatf(s) ((float)(s))
#define rgbdgmm_splati(s) ((int)(s))
#define rgbdgmm_any(mask) ((mask) != 0)
#define rgbdgmm_vload(p) (*(p))
#define rgbdgmm_vstore(p, v) (*(p) = (v))
#define rgbdgmm_vload_i(p) (*(p))
#define rgbdgmm_vstore_i(p, v) (*(p) = (v))
#define rgbdgmm_vstore_masked(p, mask, v) \
    do {                                   \
        if (mask) *(p) = (v);              \
    } while (0)
#define rgbdgmm_vload_u8(p) ((int)*(p))
#define rgbdgmm_vstore_u8(p, v) (*(p) = (rgbdgmm_u8)(v))
#define rgbdgmm_vstore_u8_masked(p, mask, v) \
    do {                                      \
        if (mask) *(p) = (rgbdgmm_u8)(v);     \
    } while (0)
#elif defined(__OPENCL_C_VERSION__)
/* OpenCL C's vectors: comparisons give -1 where true, which select() and
 * the vector ?: read from the sign bit, any() likewise. */
typedef RGBDGMM_LANE_NAME(float, RGBDGMM_LANES) rgbdgmm_vf;
typedef RGBDGMM_LANE_NAME(int, RGBDGMM_LANES) rgbdgmm_vi;
typedef RGBDGMM_LANE_NAME(uchar, RGBDGMM_LANES) rgbdgmm_vu8;
#define rgbdgmm_splatf(s) ((rgbdgmm_vf)((float)(s)))
#define rgbdgmm_splati(s) ((rgbdgmm_vi)((int)(s)))
#define rgbdgmm_any(mask) any(mask)
#define rgbdgmm_vload(p) RGBDGMM_LANE_NAME(vload, RGBDGMM_LANES)(0, p)
#define rgbdgmm_vstore(p, v) RGBDGMM_LANE_NAME(vstore, RGBDGMM_LANES)(v, 0, p)
#define rgbdgmm_vload_i(p) rgbdgmm_vload(p)
#define rgbdgmm_vstore_i(p, v) rgbdgmm_vstore(p, v)
#define rgbdgmm_vstore_masked(p, mask, v) rgbdgmm_vstore(p, select(rgbdgmm_vload(p), (v), (mask)))
#define rgbdgmm_vload_u8(p) RGBDGMM_LANE_NAME(convert_int, RGBDGMM_LANES)(rgbdgmm_vload(p))
#define rgbdgmm_vstore_u8(p, v) rgbdgmm_vstore(p, RGBDGMM_LANE_NAME(convert_uchar, RGBDGMM_LANES)(v))
#define rgbdgmm_vstore_u8_masked(p, mask, v) rgbdgmm_vstore_u8(p, select(rgbdgmm_vload_u8(p), (v), (mask)))
#else
#if !defined(__GNUC__) && !defined(__clang__)
#error "rgbdgmm: the host kernels need GCC or Clang vector extensions (vector_size)"
#endif
typedef float rgbdgmm_vf __attribute__((vector_size(4 * RGBDGMM_LANES)));
typedef int rgbdgmm_vi __attribute__((vector_size(4 * RGBDGMM_LANES)));
typedef std::uint8_t rgbdgmm_vu8 __attribute__((vector_size(RGBDGMM_LANES)));
#define rgbdgmm_splatf(s) (rgbdgmm_vf{} + (float)(s))
#define rgbdgmm_splati(s) (rgbdgmm_vi{} + (int)(s))
/* Whether some lane of the mask is set: its bytes, ORed a word at a time
 * (a handful of instructions, where a loop over lanes would cost one
 * extraction each). */
RGBDGMM_INLINE RGBDGMM_HOT int rgbdgmm_any(rgbdgmm_vi mask)
{
    std::uint64_t word[RGBDGMM_LANES / 2];
    std::memcpy(word, &mask, sizeof mask);
    std::uint64_t any = 0;
    for (int k = 0; k < RGBDGMM_LANES / 2; ++k) any |= word[k];
    return any != 0;
}
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vf rgbdgmm_vload(const float* p)
{
    rgbdgmm_vf v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_vstore(float* p, rgbdgmm_vf v) { std::memcpy(p, &v, sizeof v); }
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vi rgbdgmm_vload_i(const int* p)
{
    rgbdgmm_vi v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_vstore_i(int* p, rgbdgmm_vi v) { std::memcpy(p, &v, sizeof v); }
/* Stores the lanes whose mask is set; the others keep the bytes they hold. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_vstore_masked(float* p, rgbdgmm_vi mask, rgbdgmm_vf v)
{
    rgbdgmm_vstore(p, mask ? v : rgbdgmm_vload(p));
}
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vi rgbdgmm_vload_u8(const std::uint8_t* p)
{
    rgbdgmm_vu8 v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, rgbdgmm_vi);
}
/* Stores the low byte of each lane. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_vstore_u8(std::uint8_t* p, rgbdgmm_vi v)
{
    const rgbdgmm_vu8 out = __builtin_convertvector(v, rgbdgmm_vu8);
    std::memcpy(p, &out, sizeof out);
}
/* Stores the low byte of the masked lanes. */
RGBDGMM_INLINE RGBDGMM_HOT void rgbdgmm_vstore_u8_masked(std::uint8_t* p, rgbdgmm_vi mask, rgbdgmm_vi v)
{
    rgbdgmm_vstore_u8(p, mask ? v : rgbdgmm_vload_u8(p));
}
#endif

RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vf rgbdgmm_vminf(rgbdgmm_vf a, rgbdgmm_vf b) { return b < a ? b : a; }
RGBDGMM_INLINE RGBDGMM_HOT rgbdgmm_vf rgbdgmm_vmaxf(rgbdgmm_vf a, rgbdgmm_vf b) { return a < b ? b : a; }

/* Largest finite float: the "no evidence" value of a margin. */
#define RGBDGMM_FLT_MAX 3.402823466e+38f
/* Margin reported for a depth pixel with no reading: by the depth mixture
 * (pixel.h) and by registration where no sample lands (registration.h), which
 * share this header alone. */
#define RGBDGMM_MARGIN_NO_READING (-1.0f)
/* Same value as C's FLT_EPSILON, spelled out so both dialects agree. */
#define RGBDGMM_FLT_EPSILON 1.192092896e-07f

RGBDGMM_INLINE float rgbdgmm_minf(float a, float b) { return b < a ? b : a; }
RGBDGMM_INLINE float rgbdgmm_maxf(float a, float b) { return a < b ? b : a; }
RGBDGMM_INLINE float rgbdgmm_absf(float v) { return v < 0.0f ? -v : v; }
RGBDGMM_INLINE int rgbdgmm_mini(int a, int b) { return b < a ? b : a; }
RGBDGMM_INLINE int rgbdgmm_maxi(int a, int b) { return a < b ? b : a; }

/* Round to the nearest integer, ties to even (what OpenCV's saturate_cast and
 * the default FPU mode do), for |v| < 2^31; then clamp into [lo, hi].
 * NaN maps to lo. Built from a truncating conversion and comparisons only, so
 * no rounding-mode state is involved. */
RGBDGMM_INLINE int rgbdgmm_round_clamp(float v, int lo, int hi)
{
    if (!(v > (float)lo)) return lo;
    if (!(v < (float)hi)) return hi;
    int i = (int)v;                       /* truncates toward zero, v > lo */
    float frac = v - (float)i;            /* exact for |v| < 2^24         */
    if (frac > 0.5f || (frac == 0.5f && (i & 1) != 0)) i += 1;
    else if (frac < -0.5f || (frac == -0.5f && (i & 1) != 0)) i -= 1;
    return rgbdgmm_maxi(lo, rgbdgmm_mini(i, hi));
}

#endif /* RGBDGMM_KERNEL_COMPAT_H */
