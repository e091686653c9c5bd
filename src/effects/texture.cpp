// Texture images: power-of-two resampling, the mip-map pyramid, trilinear sampling with
// wrapping, and the cache that finds a texture by built-in name or file path.
#include "capriccio/effects/texture.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>

#include <fmt/format.h>

#include "capriccio/core/error.h"
#include "capriccio/io/load.h"
#include "core/simd_clones.h"
#include "effect_support.h"
#include "texture_builtins.h"
#include "texture_span.h"

namespace capriccio::effects {
namespace {

/// Textures wider than this are reduced: a texture repeats, so more detail is never seen.
constexpr int kMaxTextureSize = 2048;

int power_of_two_size(int n) {
    return std::min(kMaxTextureSize, int(std::bit_ceil(unsigned(std::max(1, n)))));
}

Rgba operator*(const Rgba& p, float k) noexcept {
    return {p.r * k, p.g * k, p.b * k, p.a * k};
}
Rgba operator+(const Rgba& p, const Rgba& q) noexcept {
    return {p.r + q.r, p.g + q.g, p.b + q.b, p.a + q.a};
}

/// Bilinear resampling with wrapping to `w × h` (the identity when the size is unchanged).
template <class T>
Plane<T> resample(const Plane<T>& src, int w, int h) {
    if (src.width() == w && src.height() == h)
        return src;
    Plane<T> out(w, h);
    const double sx = double(src.width()) / w, sy = double(src.height()) / h;
    for (int y = 0; y < h; ++y) {
        const double fy = (y + 0.5) * sy - 0.5;
        const int y0 = int(std::floor(fy));
        const float ty = float(fy - y0);
        const int ya = (y0 % src.height() + src.height()) % src.height();
        const int yb = (ya + 1) % src.height();
        for (int x = 0; x < w; ++x) {
            const double fx = (x + 0.5) * sx - 0.5;
            const int x0 = int(std::floor(fx));
            const float tx = float(fx - x0);
            const int xa = (x0 % src.width() + src.width()) % src.width();
            const int xb = (xa + 1) % src.width();
            out.at(x, y) = (src.at(xa, ya) * (1 - tx) + src.at(xb, ya) * tx) * (1 - ty) +
                           (src.at(xa, yb) * (1 - tx) + src.at(xb, yb) * tx) * ty;
        }
    }
    return out;
}

/// The next level: the mean of each 2 × 2 block (2 × 1 once one side is a single texel).
template <class T>
Plane<T> halve(const Plane<T>& src) {
    const int w = std::max(1, src.width() / 2), h = std::max(1, src.height() / 2);
    const int dx = src.width() > 1 ? 1 : 0, dy = src.height() > 1 ? 1 : 0;
    Plane<T> out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int sx = x << dx, sy = y << dy;
            out.at(x, y) = (src.at(sx, sy) + src.at(sx + dx, sy) + src.at(sx, sy + dy) +
                            src.at(sx + dx, sy + dy)) *
                           0.25f;
        }
    return out;
}

float luminance_of(const Rgba& p) noexcept {
    return 0.2126f * p.r + 0.7152f * p.g + 0.0722f * p.b;
}

/// floor(x) as an integer without a libm call (baseline x86-64 has no rounding instruction),
/// by a comparison of bits, which vectorises (a float comparison may trap, and GCC then keeps
/// the row sampler's loop scalar).
inline std::int32_t floor_bits(float x) noexcept {
    const std::int32_t i = std::int32_t(x);
    return i - std::int32_t(std::bit_cast<std::int32_t>(float(i) - x) > 0);
}

/// Bilinear weights and wrapped texel indices of (u, v) on a level of `w × h`.
struct Bilinear {
    int xa, xb, ya, yb;
    float tx, ty;
};
inline Bilinear bilinear(float u, float v, int w, int h) noexcept {
    const float fu = u - 0.5f, fv = v - 0.5f;
    const int xi = floor_bits(fu), yi = floor_bits(fv);
    const int mx = w - 1, my = h - 1;
    return {xi & mx, (xi + 1) & mx, yi & my, (yi + 1) & my, fu - float(xi), fv - float(yi)};
}

/// log2 to about 0.01 from the float's exponent and a quadratic in its mantissa: plenty for
/// choosing mip levels, and continuous, so the blend between levels has no steps.
inline float fast_log2(float x) noexcept {
    const auto bits = std::bit_cast<std::uint32_t>(x);
    const float e = float(int(bits >> 23) - 127);
    const float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u) - 1.0f;
    return e + m * (1.34655f - 0.34655f * m);
}

/// 2^-level, exactly.
inline float level_scale(int level) noexcept {
    return std::bit_cast<float>(std::uint32_t(127 - level) << 23);
}

/// The level of detail of a footprint, clamped to the pyramid.
inline float level_of_detail(float footprint, int levels) noexcept {
    return std::min(pick(footprint > 1.0f, fast_log2(footprint), 0.0f), float(levels - 1));
}

/// Texel coordinates stay small: a wrapping texture does not care which repeat they are in,
/// and floor() of a huge float has no fraction left.
inline float reduce(float u, int size) noexcept {
    if (std::fabs(u) < 1.0e6f)
        return u;
    return std::isfinite(u) ? std::fmod(u, float(size)) : 0.0f;
}

/// Where a sample falls in the pyramid: the finer of the two levels it blends, how far towards
/// the coarser one, and the reduced texel coordinates.
struct PyramidSpot {
    int level;
    float towards_next;
    float u, v;
};
inline PyramidSpot pyramid_spot(float u, float v, float footprint, int levels, int width,
                                int height) noexcept {
    const float lod = level_of_detail(footprint, levels);
    const int l0 = int(lod);
    return {l0, lod - float(l0), reduce(u, width), reduce(v, height)};
}

/// The bilinear taps at (u, v) in level `level` of a pyramid whose level 0 is `p`'s scale.
template <class T>
inline Bilinear level_taps(const Plane<T>& p, int level, float u, float v) noexcept {
    const float k = level_scale(level);
    return bilinear(u * k, v * k, p.width(), p.height());
}

} // namespace

std::shared_ptr<const Texture> Texture::grey(std::string name, const Plane<float>& values) {
    auto t = std::shared_ptr<Texture>(new Texture());
    t->m_name = std::move(name);
    t->m_grey = true;
    t->m_width = power_of_two_size(values.width());
    t->m_height = power_of_two_size(values.height());
    t->m_grey_levels.push_back(resample(values, t->m_width, t->m_height));
    t->build_levels();
    return t;
}

std::shared_ptr<const Texture> Texture::colour(std::string name, const Plane<Rgba>& pixels) {
    auto t = std::shared_ptr<Texture>(new Texture());
    t->m_name = std::move(name);
    t->m_grey = false;
    t->m_width = power_of_two_size(pixels.width());
    t->m_height = power_of_two_size(pixels.height());
    t->m_colour_levels.push_back(resample(pixels, t->m_width, t->m_height));
    Plane<float> lum(t->m_width, t->m_height);
    const auto src = t->m_colour_levels[0].pixels();
    for (std::size_t i = 0; i < src.size(); ++i)
        lum.pixels()[i] = luminance_of(src[i]);
    t->m_grey_levels.push_back(std::move(lum));
    t->build_levels();
    return t;
}

void Texture::build_levels() {
    while (m_grey_levels.back().width() > 1 || m_grey_levels.back().height() > 1) {
        m_grey_levels.push_back(halve(m_grey_levels.back()));
        if (!m_grey)
            m_colour_levels.push_back(halve(m_colour_levels.back()));
    }
    m_mean = m_grey_levels.back().at(0, 0);
    // The quads: 16 bits a texel, in steps of the largest value over 65535 (mip levels are
    // means, so level 0 holds the largest). A bilinear tap is then one 64-bit load, where four
    // floats were two. 2048² · 4/3 entries at most: the offsets fit a gather's 32-bit indices.
    float largest = 1.0f;
    for (float g : m_grey_levels[0].pixels())
        largest = std::max(largest, g);
    m_grey_unit = largest / 65535.0f;
    auto step_of = [&](float g) {
        return std::uint64_t(std::lround(std::clamp(g / largest, 0.0f, 1.0f) * 65535.0f));
    };
    for (const Plane<float>& level : m_grey_levels) {
        m_grey_offsets.push_back(std::int32_t(m_grey_quads.size()));
        const int mx = level.width() - 1, my = level.height() - 1;
        for (int y = 0; y < level.height(); ++y)
            for (int x = 0; x < level.width(); ++x) {
                const int x1 = (x + 1) & mx, y1 = (y + 1) & my;
                m_grey_quads.push_back(step_of(level.at(x, y)) | step_of(level.at(x1, y)) << 16 |
                                       step_of(level.at(x, y1)) << 32 |
                                       step_of(level.at(x1, y1)) << 48);
            }
    }
}

namespace {

/// Bilinear interpolation in a quad at (tx, ty), in 16-bit steps; both samplers call it, so
/// they give the same values.
inline float quad_bilinear(std::uint64_t quad, float tx, float ty) noexcept {
    const float a = float(std::int32_t(quad & 0xffff));
    const float b = float(std::int32_t((quad >> 16) & 0xffff));
    const float c = float(std::int32_t((quad >> 32) & 0xffff));
    const float d = float(std::int32_t(quad >> 48));
    const float upper = a + (b - a) * tx;
    const float lower = c + (d - c) * tx;
    return upper + (lower - upper) * ty;
}

} // namespace

float Texture::sample_grey(float u, float v, float footprint) const noexcept {
    const PyramidSpot s = pyramid_spot(u, v, footprint, levels(), m_width, m_height);
    auto at_level = [&](int l) {
        const Plane<float>& p = m_grey_levels[std::size_t(l)];
        const Bilinear b = level_taps(p, l, s.u, s.v);
        const std::size_t at = std::size_t(m_grey_offsets[std::size_t(l)]) +
                               std::size_t(b.ya) * std::size_t(p.width()) + std::size_t(b.xa);
        return quad_bilinear(m_grey_quads[at], b.tx, b.ty);
    };
    // Without a blend, the finer level alone: a + (b − a)·0 is a, the row sampler's value.
    const float a = at_level(s.level);
    if (!(s.towards_next > 0.0f && s.level + 1 < levels()))
        return a * m_grey_unit;
    return (a + (at_level(s.level + 1) - a) * s.towards_next) * m_grey_unit;
}

Rgba Texture::sample_colour(float u, float v, float footprint) const noexcept {
    if (m_grey) {
        const float g = sample_grey(u, v, footprint);
        return {g, g, g, 1.0f};
    }
    const PyramidSpot s = pyramid_spot(u, v, footprint, levels(), m_width, m_height);
    auto at_level = [&](int l) {
        const Plane<Rgba>& p = m_colour_levels[std::size_t(l)];
        const Bilinear b = level_taps(p, l, s.u, s.v);
        const Rgba top = p.at(b.xa, b.ya) * (1 - b.tx) + p.at(b.xb, b.ya) * b.tx;
        const Rgba bottom = p.at(b.xa, b.yb) * (1 - b.tx) + p.at(b.xb, b.yb) * b.tx;
        return top * (1 - b.ty) + bottom * b.ty;
    };
    const Rgba a = at_level(s.level);
    return s.towards_next > 0.0f && s.level + 1 < levels()
               ? a * (1 - s.towards_next) + at_level(s.level + 1) * s.towards_next
               : a;
}

namespace {

/// The samples along the major axis of a footprint, one over their number, and the footprint
/// each one filters.
struct Anisotropy {
    int samples;
    float step;
    float footprint;
};
/// Without branches or divisions, so that the row sampler's per-pixel loop vectorises with it
/// and stays short: the number of samples is the major axis over the minor width rounded up, at
/// most kMaxAnisotropy, found by comparisons (a NaN compares false: one sample).
inline Anisotropy anisotropy(float minor, float au, float av) noexcept {
    static_assert(Texture::kMaxAnisotropy == 4);
    const float major = std::sqrt(au * au + av * av);
    const bool single = !(major > minor) | (major <= 1.0f); // bitwise: no branch
    // Arithmetic, not a select: GCC would move the comparisons of the unselected arm under a
    // branch (they may trap), and the loop would not vectorise.
    const int more = 1 + int(major > 2.0f * minor) + int(major > 3.0f * minor);
    const int samples = 1 + more * int(!single);
    // 1 / samples, exactly as a division would give it.
    const float step =
        pick(samples == 1, 1.0f, pick(samples == 2, 0.5f, pick(samples == 3, 1.0f / 3.0f, 0.25f)));
    return {samples, step, std::max(minor, major * step)};
}

} // namespace

float Texture::sample_grey(float u, float v, float minor, float au, float av) const noexcept {
    const Anisotropy a = anisotropy(minor, au, av);
    if (a.samples == 1)
        return sample_grey(u, v, a.footprint);
    const float step = a.step;
    float sum = 0.0f;
    for (int i = 0; i < a.samples; ++i) {
        const float t = (float(i) + 0.5f) * step - 0.5f;
        sum += sample_grey(u + au * t, v + av * t, a.footprint);
    }
    return sum * step;
}

Rgba Texture::sample_colour(float u, float v, float minor, float au, float av) const noexcept {
    const Anisotropy a = anisotropy(minor, au, av);
    if (a.samples == 1)
        return sample_colour(u, v, a.footprint);
    const float step = a.step;
    Rgba sum{0, 0, 0, 0};
    for (int i = 0; i < a.samples; ++i) {
        const float t = (float(i) + 0.5f) * step - 0.5f;
        sum = sum + sample_colour(u + au * t, v + av * t, a.footprint);
    }
    return sum * step;
}

CAPRICCIO_SIMD_CLONES
void sample_grey_span(const Texture& t, int n, const float* u, const float* v, const float* minor,
                      const float* au, const float* av, float* out) noexcept {
    const int levels = t.levels(), width = t.width(), height = t.height(), top = levels - 1;
    // Stage 1, per pixel: its number of samples along the major axis (0: no surface), the
    // level they read and the blend towards the next (anisotropy() and level_of_detail() are
    // branch-free, so this loop vectorises).
    std::int32_t count[kSpanPixels], level[kSpanPixels];
    float towards[kSpanPixels], step[kSpanPixels];
    std::int32_t most = 0;
    for (int i = 0; i < n; ++i) {
        const Anisotropy a = anisotropy(minor[i], au[i], av[i]);
        const float lod = level_of_detail(a.footprint, levels);
        level[i] = std::int32_t(lod);
        towards[i] = lod - float(level[i]);
        step[i] = a.step;
        count[i] = minor[i] < 0.0f ? 0 : a.samples;
        most = std::max(most, count[i]);
    }
    if (most == 0) {
        std::fill(out, out + n, 0.0f);
        return;
    }
    // Then round by round, sample s of every pixel at once; a pixel with fewer samples computes
    // one it does not add. Every index is integer arithmetic on the pixel's level (a level is
    // 2^(log2 size − l) texels across, at least 1) into the one array of quads, so the loops
    // vectorise, with 64-bit gathers. The coarser level is always read (the top level again at
    // the top, where the blend is 0): a + (b − a)·0 is a, so no branch is needed.
    const std::uint64_t* quads = t.grey_quads();
    const std::int32_t* offsets = t.grey_level_offsets();
    const float unit = t.grey_unit();
    const int w_log2 = std::countr_zero(unsigned(width));
    const int h_log2 = std::countr_zero(unsigned(height));
    // Per pixel, what its two levels' taps need: where each starts, its scale, and its wrap
    // (a level is 2^(log2 size − l) texels across, at least 1).
    std::int32_t start0[kSpanPixels], start1[kSpanPixels], shift0[kSpanPixels], shift1[kSpanPixels],
        mx0[kSpanPixels], mx1[kSpanPixels], my0[kSpanPixels], my1[kSpanPixels];
    float scale0[kSpanPixels];
    for (int i = 0; i < n; ++i) {
        const std::int32_t l0 = level[i], l1 = std::min(l0 + 1, top);
        start0[i] = offsets[l0];
        start1[i] = offsets[l1];
        scale0[i] = level_scale(l0);
        shift0[i] = std::max(w_log2 - l0, 0);
        shift1[i] = std::max(w_log2 - l1, 0);
        mx0[i] = (1 << shift0[i]) - 1;
        mx1[i] = (1 << shift1[i]) - 1;
        my0[i] = (1 << std::max(h_log2 - l0, 0)) - 1;
        my1[i] = (1 << std::max(h_log2 - l1, 0)) - 1;
    }
    float su[kSpanPixels], sv[kSpanPixels], sum[kSpanPixels];
    std::fill(sum, sum + n, 0.0f);
    for (int s = 0; s < most; ++s) {
        std::int32_t far = 0;
        for (int i = 0; i < n; ++i) {
            const float k = (float(s) + 0.5f) * step[i] - 0.5f;
            const bool one = count[i] <= 1;
            su[i] = pick(one, u[i], u[i] + au[i] * k);
            sv[i] = pick(one, v[i], v[i] + av[i] * k);
            far |= std::int32_t(!(std::fabs(su[i]) < 1.0e6f)) |
                   std::int32_t(!(std::fabs(sv[i]) < 1.0e6f));
        }
        if (far) // rare: huge or non-finite coordinates
            for (int i = 0; i < n; ++i)
                su[i] = reduce(su[i], width), sv[i] = reduce(sv[i], height);
        for (int i = 0; i < n; ++i) {
            const float k0 = scale0[i], k1 = k0 * 0.5f;
            const float fu0 = su[i] * k0 - 0.5f, fv0 = sv[i] * k0 - 0.5f;
            const float fu1 = su[i] * k1 - 0.5f, fv1 = sv[i] * k1 - 0.5f;
            const std::int32_t x0 = floor_bits(fu0), y0 = floor_bits(fv0);
            const std::int32_t x1 = floor_bits(fu1), y1 = floor_bits(fv1);
            const std::uint64_t q0 =
                quads[start0[i] + ((y0 & my0[i]) << shift0[i]) + (x0 & mx0[i])];
            const std::uint64_t q1 =
                quads[start1[i] + ((y1 & my1[i]) << shift1[i]) + (x1 & mx1[i])];
            const float a = quad_bilinear(q0, fu0 - float(x0), fv0 - float(y0));
            const float b = quad_bilinear(q1, fu1 - float(x1), fv1 - float(y1));
            const float value = (a + (b - a) * towards[i]) * unit;
            // Summed in order from 0 as the one-pixel sampler sums (a single sample: 0 + value
            // is value, and its step is 1).
            sum[i] = pick(s < count[i], sum[i] + value, sum[i]);
        }
    }
    for (int i = 0; i < n; ++i)
        out[i] = sum[i] * step[i]; // 0 where there is no surface: nothing was added
}

const std::vector<std::string>& builtin_texture_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const BuiltinTexture& b : builtin_textures())
            n.emplace_back(b.name);
        return n;
    }();
    return names;
}

std::string_view builtin_texture_description(std::string_view name) noexcept {
    for (const BuiltinTexture& b : builtin_textures())
        if (b.name == name)
            return b.description;
    return {};
}

namespace {

/// A user's image file: straight colour, grey when every pixel has R = G = B.
std::shared_ptr<const Texture> load_texture_file(const std::string& path) {
    EPix e;
    try {
        e = load_epix(path, {.strict = false});
    } catch (const Error& error) {
        throw ParameterError(fmt::format("texture '{}' cannot be read: {}", path, error.what()));
    }
    if (e.colour.empty())
        throw ParameterError(fmt::format("texture '{}' has no pixels", path));
    Plane<Rgba> straight(e.colour.width(), e.colour.height());
    bool grey = true;
    for (std::size_t i = 0; i < straight.size(); ++i) {
        const Rgba p = e.colour.pixels()[i];
        const float inv = p.a > 0.0f ? 1.0f / p.a : 0.0f;
        const Rgba s{p.r * inv, p.g * inv, p.b * inv, p.a};
        straight.pixels()[i] = s;
        grey =
            grey && std::fabs(s.r - s.g) <= 1e-6f && std::fabs(s.g - s.b) <= 1e-6f && p.a >= 1.0f;
    }
    if (!grey)
        return Texture::colour(path, straight);
    // A grey file's values are taken as they look (display levels), so a screen drawn in a
    // paint program thresholds as drawn.
    Plane<float> values(straight.width(), straight.height());
    for (std::size_t i = 0; i < values.size(); ++i)
        values.pixels()[i] = linear_to_srgb(std::clamp(straight.pixels()[i].g, 0.0f, 1.0f));
    return Texture::grey(path, values);
}

} // namespace

std::shared_ptr<const Texture> find_texture(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<const Texture>, std::less<>> cache;
    const BuiltinTexture* builtin = nullptr;
    for (const BuiltinTexture& b : builtin_textures())
        if (b.name == name)
            builtin = &b;
    std::string key(name);
    std::error_code ec;
    if (!builtin) {
        if (name.empty() || !std::filesystem::is_regular_file(key, ec))
            throw ParameterError(fmt::format("no built-in texture named '{}' ({}) and no such "
                                             "image file",
                                             name, fmt::join(builtin_texture_names(), ", ")));
        const auto stamp = std::filesystem::last_write_time(key, ec);
        key += fmt::format("@{}", stamp.time_since_epoch().count());
    }
    // Generating or loading under the lock keeps one copy; it happens once per texture.
    const std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end())
        return it->second;
    auto texture = builtin ? builtin->make() : load_texture_file(std::string(name));
    cache.emplace(key, texture);
    return texture;
}

} // namespace capriccio::effects
