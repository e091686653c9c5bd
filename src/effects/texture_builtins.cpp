// The built-in textures, generated procedurally and deterministically (no files, no random
// state): masonry courses, fenestration, hatching and engraving screens, paper and noise. Grey
// textures follow the drawing convention: 0 is ink (a joint, a window, the core of a line),
// 1 is paper. Every one tiles: its patterns have whole periods across the 512-texel square.
#include "texture_builtins.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace capriccio::effects {
namespace {

constexpr int kSize = 512;

/// A hash of integer coordinates to [0, 1): deterministic on every platform.
float hash01(std::uint32_t x, std::uint32_t y, std::uint32_t seed) noexcept {
    std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return float(h >> 8) * (1.0f / 16777216.0f);
}

float smooth(float t) noexcept {
    return t * t * t * (t * (t * 6 - 15) + 10);
}

/// Value noise of `cells` lattice cells across the tile (so it wraps).
float value_noise(float x, float y, int cells, std::uint32_t seed) noexcept {
    const float fx = x * float(cells) / kSize, fy = y * float(cells) / kSize;
    const int ix = int(std::floor(fx)), iy = int(std::floor(fy));
    const float tx = smooth(fx - float(ix)), ty = smooth(fy - float(iy));
    auto at = [&](int i, int j) {
        return hash01(std::uint32_t(((i % cells) + cells) % cells),
                      std::uint32_t(((j % cells) + cells) % cells), seed);
    };
    const float a = at(ix, iy) + (at(ix + 1, iy) - at(ix, iy)) * tx;
    const float b = at(ix, iy + 1) + (at(ix + 1, iy + 1) - at(ix, iy + 1)) * tx;
    return a + (b - a) * ty;
}

/// Fractal (fBm) noise: `octaves` of value noise from `cells` cells up, each half as strong.
float fractal(float x, float y, int cells, int octaves, std::uint32_t seed) noexcept {
    float sum = 0, weight = 1, total = 0;
    for (int o = 0; o < octaves; ++o) {
        sum += weight * value_noise(x, y, cells << o, seed + std::uint32_t(o));
        total += weight;
        weight *= 0.5f;
    }
    return sum / total;
}

/// Replaces values by their rank: a uniform distribution on [0, 1], so thresholding at t
/// covers a fraction t (a fair screen).
void equalise(Plane<float>& p) {
    std::vector<std::pair<float, std::uint32_t>> order(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        order[i] = {p.pixels()[i], std::uint32_t(i)};
    std::sort(order.begin(), order.end());
    const float scale = 1.0f / float(order.size() - 1);
    for (std::size_t r = 0; r < order.size(); ++r)
        p.pixels()[order[r].second] = float(r) * scale;
}

/// Distance to the nearest line of a family of period `period`, 0 on the line, 1 midway.
float line_distance(float coordinate, float period) noexcept {
    const float f = coordinate / period;
    return 2.0f * std::fabs(f - std::round(f));
}

/// A pen line's profile: 0 (ink) within `half_width` texels of its centre, soft at the edge.
float pen(float distance_texels, float half_width) noexcept {
    return std::clamp(distance_texels - half_width + 0.5f, 0.0f, 1.0f);
}

template <class F>
std::shared_ptr<const Texture> grey(std::string_view name, F value) {
    Plane<float> p(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            p.at(x, y) = std::clamp(value(float(x) + 0.5f, float(y) + 0.5f), 0.0f, 1.0f);
    return Texture::grey(std::string(name), p);
}

/// Masonry: `heights` of the courses down the tile, each course split into blocks of the
/// lengths `hash` chooses, with joints of `joint` texels (ink) around lighter faces.
std::shared_ptr<const Texture> masonry(std::string_view name, std::span<const int> heights,
                                       int min_blocks, int max_blocks, float joint,
                                       std::uint32_t seed) {
    Plane<float> p(kSize, kSize);
    int top = 0;
    for (std::size_t course = 0; course < heights.size(); ++course) {
        const int h = heights[course];
        const std::uint32_t c = std::uint32_t(course);
        const int blocks =
            min_blocks + int(hash01(c, 0, seed) * float(max_blocks - min_blocks + 1));
        // Joint positions: equal blocks jittered by a third, the course shifted by half a block
        // from the one below (the bond).
        std::vector<float> joints;
        const float block = float(kSize) / float(blocks);
        const float shift = (course % 2 ? 0.5f : 0.0f) * block;
        for (int b = 0; b < blocks; ++b)
            joints.push_back(shift +
                             block * (float(b) + (hash01(c, std::uint32_t(b) + 1, seed) - 0.5f) *
                                                     (max_blocks > min_blocks ? 0.6f : 0.0f)));
        for (int y = top; y < top + h; ++y)
            for (int x = 0; x < kSize; ++x) {
                const float px = float(x) + 0.5f;
                float dx = float(kSize);
                int which = int(joints.size()) - 1; // left of the first joint: the last block
                for (std::size_t j = 0; j < joints.size(); ++j) {
                    const float d = std::fmod(std::fabs(px - joints[j]), float(kSize));
                    dx = std::min({dx, d, float(kSize) - d});
                    if (px >= joints[j])
                        which = int(j);
                }
                const float dy = std::min(float(y - top) + 0.5f, float(top + h - y) - 0.5f);
                const float edge = std::min(dx, dy);
                const float face = 0.72f + 0.22f * hash01(c, std::uint32_t(which) + 100, seed) +
                                   0.06f * (value_noise(float(x), float(y), 64, seed) - 0.5f);
                p.at(x, y) =
                    edge < joint * 0.5f
                        ? 0.22f
                        : std::clamp(face - 0.1f * pen(edge, joint * 0.5f + 1.0f), 0.0f, 1.0f);
            }
        top += h;
    }
    return Texture::grey(std::string(name), p);
}

std::shared_ptr<const Texture> bricks() {
    static constexpr std::array<int, 8> courses{64, 64, 64, 64, 64, 64, 64, 64};
    return masonry("bricks", courses, 4, 4, 7.0f, 11);
}

std::shared_ptr<const Texture> stones() {
    static constexpr std::array<int, 4> courses{160, 96, 128, 128};
    return masonry("stones", courses, 2, 4, 5.0f, 23);
}

/// Fenestration: a grid of 4 × 4 bays, each a dark window with glazing bars, a light frame and
/// a sill (Piranesi paper, Fig 11).
std::shared_ptr<const Texture> windows() {
    return grey("windows", [](float x, float y) {
        const float bx = std::fmod(x, 128.0f) - 64.0f, by = std::fmod(y, 128.0f) - 60.0f;
        const float ax = std::fabs(bx), ay = std::fabs(by);
        if (by > 44.0f && by < 52.0f && ax < 36.0f)
            return 0.55f; // sill
        if (ax > 30.0f || ay > 42.0f)
            return 1.0f; // wall
        if (ax > 26.0f || ay > 38.0f)
            return 0.75f; // frame
        if (ax < 2.0f || std::fabs(by + 8.0f) < 2.0f)
            return 0.7f;                            // glazing bars
        return 0.08f + 0.1f * (by + 38.0f) / 76.0f; // glass, lighter low down
    });
}

/// Diagonal pen lines 16 / √2 ≈ 11 texels apart.
std::shared_ptr<const Texture> hatch() {
    return grey("hatch", [](float x, float y) {
        return pen(line_distance(x + y, 16.0f) * 8.0f / std::numbers::sqrt2_v<float>, 1.6f);
    });
}

std::shared_ptr<const Texture> cross_hatch() {
    return grey("cross-hatch", [](float x, float y) {
        const float k = 8.0f / std::numbers::sqrt2_v<float>;
        return std::min(pen(line_distance(x + y, 16.0f) * k, 1.4f),
                        pen(line_distance(x - y, 16.0f) * k, 1.4f));
    });
}

/// A tone series screen: thresholded at darkness d (ink where value < d) it gives one family of
/// lines for light tones, two for middle tones, three for dark, each thickening with d.
std::shared_ptr<const Texture> hatching() {
    return grey("hatching", [](float x, float y) {
        const float a = 1.0f - line_distance(x + y, 16.0f);
        const float b = 0.62f * (1.0f - line_distance(x - y, 16.0f));
        const float c = 0.34f * (1.0f - line_distance(y, 8.0f));
        return 1.0f - std::max({a, b, c});
    });
}

/// Wood engraving screen: wavy parallel lines 8 texels apart; thresholded at darkness d the
/// lines swell to a width proportional to d.
std::shared_ptr<const Texture> engraving() {
    return grey("engraving", [](float x, float y) {
        const float t = 2.0f * std::numbers::pi_v<float> / float(kSize);
        const float wave = 6.0f * std::sin(2.0f * t * x) + 3.0f * std::sin(5.0f * t * x + 1.0f) +
                           2.5f * std::sin(t * (x + y) * 3.0f);
        return line_distance(y + wave, 8.0f);
    });
}

/// Paper grain: fine fractal noise, equalised (uniform in [0, 1]); high values are the paper's
/// raised tooth.
std::shared_ptr<const Texture> paper() {
    Plane<float> p(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            p.at(x, y) = 0.75f * fractal(float(x), float(y) * 0.8f, 64, 3, 31) +
                         0.25f * value_noise(float(x), float(y), 256, 37);
    equalise(p);
    return Texture::grey("paper", p);
}

/// Fractal noise of five octaves from 4 cells across, equalised.
std::shared_ptr<const Texture> noise() {
    Plane<float> p(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            p.at(x, y) = fractal(float(x), float(y), 4, 6, 47);
    equalise(p);
    return Texture::grey("noise", p);
}

/// A sky shot at dusk, in colour: deep blue at the top of the tile to a sunset glow at its
/// bottom, with streaks of cloud lit from below. It wraps across, not down: one tile spans the
/// sky from high up (top) to the horizon (bottom), for the paper's Fig 8.
std::shared_ptr<const Texture> sky() {
    Plane<Rgba> p(kSize, kSize);
    const Rgb zenith{0.012f, 0.02f, 0.07f}, middle{0.12f, 0.07f, 0.16f}, glow{0.95f, 0.36f, 0.1f};
    auto mix = [](Rgb a, Rgb b, float t) {
        return Rgb{a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
    };
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const float t = (float(y) + 0.5f) / kSize; // 0 high up, 1 at the horizon
            const Rgb base = t < 0.6f ? mix(zenith, middle, t / 0.6f)
                                      : mix(middle, glow, (t - 0.6f) / 0.4f * ((t - 0.6f) / 0.4f));
            // Clouds: fractal noise stretched eight times across, thresholded softly, thicker
            // towards the horizon; their undersides catch the glow.
            const float n = fractal(float(x), float(y) * 8.0f, 4, 5, 59);
            const float cloud = std::clamp((n - 0.55f + 0.12f * t) * 6.0f, 0.0f, 1.0f);
            const Rgb lit = mix(Rgb{0.05f, 0.04f, 0.07f}, Rgb{0.8f, 0.3f, 0.16f}, t * t);
            const Rgb c = mix(base, lit, cloud * 0.85f);
            p.at(x, y) = {c.r, c.g, c.b, 1.0f};
        }
    return Texture::colour("sky", p);
}

constexpr std::array kBuiltins{
    BuiltinTexture{"bricks", "brick courses in running bond, 8 courses of 4 bricks", bricks},
    BuiltinTexture{"stones", "ashlar stone courses of unequal heights and lengths", stones},
    BuiltinTexture{"windows", "fenestration: a grid of 4 x 4 windows with bars and sills", windows},
    BuiltinTexture{"hatch", "a single hatch of diagonal pen lines", hatch},
    BuiltinTexture{"cross-hatch", "two crossing hatches of pen lines", cross_hatch},
    BuiltinTexture{"hatching", "a hatching tone series screen: one, two, three hatches", hatching},
    BuiltinTexture{"engraving", "a wavy line screen for wood engraving", engraving},
    BuiltinTexture{"paper", "paper grain: fine equalised fractal noise", paper},
    BuiltinTexture{"noise", "fractal noise, six octaves, equalised", noise},
    BuiltinTexture{"sky", "a dusk sky shot in colour: blue above, sunset glow, lit clouds", sky},
};

} // namespace

std::span<const BuiltinTexture> builtin_textures() {
    return kBuiltins;
}

} // namespace capriccio::effects
