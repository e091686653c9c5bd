// Pixels of one colour and per-pixel alphas, written a whole vector at a time. Each instruction
// set has its own copy (chosen once, by what the processor has): the shuffles are written for
// its vector width, since GCC takes a wider one apart lane by lane.
#include "colour_with_alpha.h"

#include <cstring>

namespace capriccio::effects {
namespace {

using Lanes4 = float __attribute__((vector_size(16)));
using Lanes8 = float __attribute__((vector_size(32)));
using Lanes16 = float __attribute__((vector_size(64)));

// The pixels of a vector of N alphas and the colour repeated in another: 4 alphas make 4
// pixels in any width. For 8 and 16 lanes the alphas are the shuffle's indices 0 … N − 1 and
// r, g, b are N … N + 2; for 4 the colour comes first (r, g, b are 0 … 2, the alphas 4 … 7).
[[gnu::always_inline]] inline void write_group(const Lanes4& a, const Lanes4& colour,
                                               float* o) noexcept {
    const Lanes4 p[4] = {__builtin_shufflevector(colour, a, 0, 1, 2, 4),
                         __builtin_shufflevector(colour, a, 0, 1, 2, 5),
                         __builtin_shufflevector(colour, a, 0, 1, 2, 6),
                         __builtin_shufflevector(colour, a, 0, 1, 2, 7)};
    std::memcpy(o, p, sizeof(p));
}
[[gnu::always_inline]] inline void write_group(const Lanes8& a, const Lanes8& colour,
                                               float* o) noexcept {
    constexpr int r = 8, g = 9, b = 10;
    const Lanes8 p[4] = {__builtin_shufflevector(a, colour, r, g, b, 0, r, g, b, 1),
                         __builtin_shufflevector(a, colour, r, g, b, 2, r, g, b, 3),
                         __builtin_shufflevector(a, colour, r, g, b, 4, r, g, b, 5),
                         __builtin_shufflevector(a, colour, r, g, b, 6, r, g, b, 7)};
    std::memcpy(o, p, sizeof(p));
}
[[gnu::always_inline]] inline void write_group(const Lanes16& a, const Lanes16& colour,
                                               float* o) noexcept {
    constexpr int r = 16, g = 17, b = 18;
    const Lanes16 p[4] = {
        __builtin_shufflevector(a, colour, r, g, b, 0, r, g, b, 1, r, g, b, 2, r, g, b, 3),
        __builtin_shufflevector(a, colour, r, g, b, 4, r, g, b, 5, r, g, b, 6, r, g, b, 7),
        __builtin_shufflevector(a, colour, r, g, b, 8, r, g, b, 9, r, g, b, 10, r, g, b, 11),
        __builtin_shufflevector(a, colour, r, g, b, 12, r, g, b, 13, r, g, b, 14, r, g, b, 15)};
    std::memcpy(o, p, sizeof(p));
}

/// Vector by vector with Lanes, then one pixel at a time.
template <class Lanes>
[[gnu::always_inline]] inline void write(Rgb c, const float* alpha, int n, Rgba* out) noexcept {
    constexpr int N = int(sizeof(Lanes) / sizeof(float));
    float repeated[N];
    for (int i = 0; i < N; i += 4) {
        repeated[i] = c.r;
        repeated[i + 1] = c.g;
        repeated[i + 2] = c.b;
        repeated[i + 3] = 0.0f;
    }
    Lanes colour;
    std::memcpy(&colour, repeated, sizeof(colour));
    float* o = reinterpret_cast<float*>(out);
    int i = 0;
    for (; i + N <= n; i += N) {
        Lanes a;
        std::memcpy(&a, alpha + i, sizeof(a));
        write_group(a, colour, o + 4 * i);
    }
    for (; i < n; ++i)
        out[i] = {c.r, c.g, c.b, alpha[i]};
}

} // namespace

#if defined(__x86_64__) && defined(__linux__)
__attribute__((target("avx2"))) void colour_with_alpha_avx2(Rgb c, const float* alpha, int n,
                                                            Rgba* out) noexcept {
    write<Lanes8>(c, alpha, n, out);
}
__attribute__((target("avx512f"))) void colour_with_alpha_avx512(Rgb c, const float* alpha, int n,
                                                                 Rgba* out) noexcept {
    write<Lanes16>(c, alpha, n, out);
}
#endif

void colour_with_alpha_baseline(Rgb c, const float* alpha, int n, Rgba* out) noexcept {
    write<Lanes4>(c, alpha, n, out);
}

void colour_with_alpha(Rgb c, const float* alpha, int n, Rgba* out) noexcept {
    using Copy = void (*)(Rgb, const float*, int, Rgba*) noexcept;
    static const Copy copy = [] {
#if defined(__x86_64__) && defined(__linux__)
        if (__builtin_cpu_supports("avx512f"))
            return Copy(colour_with_alpha_avx512);
        if (__builtin_cpu_supports("avx2"))
            return Copy(colour_with_alpha_avx2);
#endif
        return Copy(colour_with_alpha_baseline);
    }();
    copy(c, alpha, n, out);
}

} // namespace capriccio::effects
