#pragma once
// Pixels of one colour and per-pixel alphas, written a whole vector at a time (see the .cpp).
// Internal to src/effects.
#include "capriccio/core/colour.h"

namespace capriccio::effects {

/// out[i] = {c.r, c.g, c.b, alpha[i]} for i < n. From a plain loop
/// GCC 12 writes the interleaved floats one or two at a time: a fifth of the fog's time.
void colour_with_alpha(Rgb c, const float* alpha, int n, Rgba* out) noexcept;
/// Its copies for each instruction set, which it chooses among (for the tests: the AVX ones
/// only where the processor has them).
void colour_with_alpha_baseline(Rgb c, const float* alpha, int n, Rgba* out) noexcept;
#if defined(__x86_64__) && defined(__linux__)
void colour_with_alpha_avx2(Rgb c, const float* alpha, int n, Rgba* out) noexcept;
void colour_with_alpha_avx512(Rgb c, const float* alpha, int n, Rgba* out) noexcept;
#endif

} // namespace capriccio::effects
