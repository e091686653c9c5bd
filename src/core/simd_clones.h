#pragma once
// Hot pixel loops compiled twice, for the x86-64 baseline (SSE2, four floats a lane set) and for
// AVX2 (eight), the copy chosen once at load time by what the processor has (GCC and Clang
// function multiversioning). The loops are written to vectorise; AVX2 doubles their width. No
// FMA is asked for, so both copies round alike and give the same pixels. With GCC `flatten`
// inlines the row helpers into each copy (it would otherwise call their baseline copies); Clang
// refuses the two together.
#if defined(__x86_64__) && defined(__linux__) && defined(__clang__)
#define CAPRICCIO_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#elif defined(__x86_64__) && defined(__linux__)
#define CAPRICCIO_SIMD_CLONES __attribute__((target_clones("avx2", "default"), flatten))
#else
#define CAPRICCIO_SIMD_CLONES
#endif
