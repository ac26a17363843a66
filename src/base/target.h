/* SPDX-License-Identifier: GPL-3.0-or-later
 * target: TS_HOT compiles a hot entry point (and what is inlined into it) three times, for AVX-512
 * (x86-64-v4), for AVX2 and for the baseline of the architecture, and lets the loader pick one for
 * the machine it runs on (GCC function multiversioning, target_clones; GCC before 12, which lacks
 * the x86-64-v4 level, gets the AVX2 and baseline versions only). All versions perform the same IEEE
 * operations in the same order, with no fused multiply-add (-ffp-contract=off) and no reassociation,
 * so they give the same bits; the wider ones only encode them better (three-operand forms, wider
 * moves, and with AVX-512 32 vector registers and mask compares). Valgrind has no AVX-512, so under
 * it the loader picks the AVX2 version. Turned off by -DTS_MULTIVERSION=OFF: .ci/run builds that way
 * with sanitizers (the baseline version) and with -mavx2 (the AVX2 code), so that every version runs
 * the golden hash on a machine whose default build picks AVX-512. */
#ifndef TS_BASE_TARGET_H
#define TS_BASE_TARGET_H

#if defined(TS_MULTIVERSION) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__)
#define TS_HOT_CLONES 1
#if __GNUC__ >= 12
#define TS_HOT_V4 1
#define TS_HOT __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define TS_HOT_V4 0
#define TS_HOT __attribute__((target_clones("avx2", "default")))
#endif
#else
#define TS_HOT_CLONES 0
#define TS_HOT
#endif

/* The version of the TS_HOT kernels that runs on this machine, by the tests of the clones' resolvers
 * in their order: "x86-64-v4" (AVX-512), "avx2" or "baseline"; "no-clones" if the build has none
 * (the kernels are then compiled for the build's own target flags). For reports (trisurf --version,
 * ts_bench); every version gives the same results. */
static inline const char *ts_target_kernels(void)
{
#if TS_HOT_CLONES
    __builtin_cpu_init();
#if TS_HOT_V4
    if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
#endif
    if (__builtin_cpu_supports("avx2")) return "avx2";
    return "baseline";
#else
    return "no-clones";
#endif
}

/* TS_INLINE: a kernel that must be inlined into each hot caller (and so into each of its versions),
 * whatever GCC's size heuristics say. */
#if defined(__GNUC__) || defined(__clang__)
#define TS_INLINE static inline __attribute__((always_inline))
#else
#define TS_INLINE static inline
#endif

/* ts_prefetch(p): ask for the cache line holding *p ahead of its use. On x86-64 an asm volatile with
 * the line as a memory operand: GCC treats __builtin_prefetch as free of side effects and deleted
 * every call of a helper made only of prefetches (docs/performance.md, round 3). A prefetch never
 * faults; p points into an object all the same at every use. */
static inline void ts_prefetch(const void *p)
{
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
    __asm__ volatile("prefetcht0 %0" : : "m"(*(const char *)p));
#elif defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
}

#endif
