#pragma once
// Hot pixel loops compiled three times, for the x86-64 baseline (SSE2, four floats a lane set),
// for AVX2 (eight) and for x86-64-v4 (AVX-512, sixteen, with mask registers), the copy chosen
// once at load time by what the processor has (GCC and Clang function multiversioning). The
// loops are written to vectorise; the wider copies only widen them. The build turns off
// contraction to FMA (-ffp-contract=off), so every copy rounds alike and gives the same pixels.
// With GCC `flatten` inlines the row helpers into each copy (it would otherwise call their
// baseline copies); Clang refuses the two together.
#if defined(__x86_64__) && defined(__linux__) && defined(__clang__)
#define CAPRICCIO_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#elif defined(__x86_64__) && defined(__linux__)
#define CAPRICCIO_SIMD_CLONES                                                                      \
    __attribute__((target_clones("arch=x86-64-v4", "avx2", "default"), flatten))
#else
#define CAPRICCIO_SIMD_CLONES
#endif

// The same for a function template that must stay a call of its own (its restrict parameters
// then hold for the vectoriser). Clang multiversions neither templates nor noinline functions:
// there (the sanitizer build) the kernel keeps the baseline only.
#if defined(__clang__)
#define CAPRICCIO_SIMD_CLONES_NOINLINE [[gnu::noinline]]
#else
#define CAPRICCIO_SIMD_CLONES_NOINLINE [[gnu::noinline]] CAPRICCIO_SIMD_CLONES
#endif
