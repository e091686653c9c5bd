#pragma once
// Gradient (Perlin) noise in 2D and 3D, fractal noise (fBm) and turbulence, for the solid
// textures. Internal to src/effects.
//
// Deterministic by seed on every platform (the permutation comes from SplitMix64, the arithmetic
// is plain float), allocation-free and inline so that a row loop can call it per pixel.
// Ranges: noise and fbm lie in [-1, 1] (0 at every lattice point; mean 0); turbulence lies in
// [0, 1]. `unit_noise` and friends map them to [0, 1] with mean about 0.5.
#include <array>
#include <cstdint>

namespace capriccio::effects {

/// Ken Perlin's improved noise (2002): quintic fade, gradients towards the cube's edges.
class GradientNoise {
public:
    /// The lattice permutation of `seed`; equal seeds give equal noise.
    explicit GradientNoise(std::uint64_t seed = 0) noexcept;

    /// 2D gradient noise in [-1, 1]; one lattice cell per unit.
    float noise(float x, float y) const noexcept {
        const int xi = floor_int(x), yi = floor_int(y);
        const float fx = x - float(xi), fy = y - float(yi);
        const unsigned X = unsigned(xi) & 255u, Y = unsigned(yi) & 255u;
        const float u = fade(fx), v = fade(fy);
        const unsigned a = m_perm[X] + Y, b = m_perm[X + 1] + Y;
        const float n00 = grad2(m_perm[a], fx, fy);
        const float n10 = grad2(m_perm[b], fx - 1, fy);
        const float n01 = grad2(m_perm[a + 1], fx, fy - 1);
        const float n11 = grad2(m_perm[b + 1], fx - 1, fy - 1);
        return k_scale2 * mix(mix(n00, n10, u), mix(n01, n11, u), v);
    }

    /// 3D gradient noise in [-1, 1]; one lattice cell per unit.
    float noise(float x, float y, float z) const noexcept {
        const int xi = floor_int(x), yi = floor_int(y), zi = floor_int(z);
        const float fx = x - float(xi), fy = y - float(yi), fz = z - float(zi);
        const unsigned X = unsigned(xi) & 255u, Y = unsigned(yi) & 255u, Z = unsigned(zi) & 255u;
        const float u = fade(fx), v = fade(fy), w = fade(fz);
        const unsigned a = m_perm[X] + Y, aa = m_perm[a] + Z, ab = m_perm[a + 1] + Z;
        const unsigned b = m_perm[X + 1] + Y, ba = m_perm[b] + Z, bb = m_perm[b + 1] + Z;
        const float x0 = mix(grad3(m_perm[aa], fx, fy, fz), grad3(m_perm[ba], fx - 1, fy, fz), u);
        const float x1 =
            mix(grad3(m_perm[ab], fx, fy - 1, fz), grad3(m_perm[bb], fx - 1, fy - 1, fz), u);
        const float x2 = mix(grad3(m_perm[aa + 1], fx, fy, fz - 1),
                             grad3(m_perm[ba + 1], fx - 1, fy, fz - 1), u);
        const float x3 = mix(grad3(m_perm[ab + 1], fx, fy - 1, fz - 1),
                             grad3(m_perm[bb + 1], fx - 1, fy - 1, fz - 1), u);
        return k_scale3 * mix(mix(x0, x1, v), mix(x2, x3, v), w);
    }

    /// Fractal noise: `octaves` layers, each at `lacunarity` × the frequency and `gain` × the
    /// amplitude of the one before, normalised by the total amplitude so it stays in [-1, 1].
    float fbm(float x, float y, float z, int octaves, float lacunarity = 2.0f,
              float gain = 0.5f) const noexcept {
        float sum = 0, amplitude = 1, total = 0;
        for (int o = 0; o < octaves; ++o) {
            // Each octave is shifted so that the lattice points (where noise is 0) do not line up.
            const float shift = float(o) * 17.31f;
            sum += amplitude * noise(x + shift, y - shift, z + 0.5f * shift);
            total += amplitude;
            x *= lacunarity, y *= lacunarity, z *= lacunarity;
            amplitude *= gain;
        }
        return total > 0 ? sum / total : 0.0f;
    }

    /// Turbulence: fractal noise of |noise|, in [0, 1]; sharp creases where the noise crosses 0.
    float turbulence(float x, float y, float z, int octaves, float lacunarity = 2.0f,
                     float gain = 0.5f) const noexcept {
        float sum = 0, amplitude = 1, total = 0;
        for (int o = 0; o < octaves; ++o) {
            const float shift = float(o) * 17.31f;
            const float n = noise(x + shift, y - shift, z + 0.5f * shift);
            sum += amplitude * (n < 0 ? -n : n);
            total += amplitude;
            x *= lacunarity, y *= lacunarity, z *= lacunarity;
            amplitude *= gain;
        }
        return total > 0 ? sum / total : 0.0f;
    }

    /// 3D noise mapped to [0, 1], mean about 0.5.
    float unit_noise(float x, float y, float z) const noexcept {
        return 0.5f + 0.5f * noise(x, y, z);
    }
    /// Fractal noise mapped to [0, 1], mean about 0.5.
    float unit_fbm(float x, float y, float z, int octaves) const noexcept {
        return 0.5f + 0.5f * fbm(x, y, z, octaves);
    }

private:
    // The raw 2D sum peaks at exactly ±1 (cell centres with four matching diagonals); the raw 3D
    // sum reaches about ±1.036 off-centre, so it is scaled into the documented [-1, 1].
    static constexpr float k_scale2 = 1.0f;
    static constexpr float k_scale3 = 0.96f;

    static int floor_int(float v) noexcept {
        const int i = int(v);
        return i - (v < float(i) ? 1 : 0);
    }
    static float fade(float t) noexcept { return t * t * t * (t * (t * 6 - 15) + 10); }
    static float mix(float a, float b, float t) noexcept { return a + t * (b - a); }
    /// One of 8 directions: the 4 axes and the 4 diagonals (±1, ±1).
    static float grad2(unsigned hash, float x, float y) noexcept {
        switch (hash & 7u) {
        case 0:
            return x + y;
        case 1:
            return -x + y;
        case 2:
            return x - y;
        case 3:
            return -x - y;
        case 4:
            return x;
        case 5:
            return -x;
        case 6:
            return y;
        default:
            return -y;
        }
    }
    /// One of the 12 cube-edge directions (the last 4 repeat 4 of them, as in Perlin's paper).
    static float grad3(unsigned hash, float x, float y, float z) noexcept {
        const unsigned h = hash & 15u;
        const float u = h < 8 ? x : y;
        const float v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
        return ((h & 1u) ? -u : u) + ((h & 2u) ? -v : v);
    }

    /// The permutation of 0..255, repeated so that index + 1 + 255 needs no wrap.
    std::array<std::uint16_t, 512> m_perm{};
};

} // namespace capriccio::effects
