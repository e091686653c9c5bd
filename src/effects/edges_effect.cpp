// Edges: lines drawn from the z-buffer. Silhouettes (depth discontinuities) heavy, creases
// (normal discontinuities) lighter, material boundaries optional; shadow edges never, for they
// are not in the depth. Lines thin and fade with distance and may wobble as if drawn by hand.
#include "effect_support.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "capriccio/core/error.h"
#include "capriccio/core/parallel_for.h"
#include "capriccio/core/random.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::effects {
namespace {

/// The ink of a pixel, 0 … 1, in steps of 1 / 65535: half the memory of floats, which a fresh
/// 3840 × 2160 plane pays for in page faults on every use of the effect (a quarter of its time).
using Ink = std::uint16_t;
constexpr float kInkSteps = 65535.0f;
inline Ink to_ink(float v) noexcept { // v in [0, 1]
    return Ink(v * kInkSteps + 0.5f);
}

class EdgesEffect final : public paint::ColourSource {
public:
    EdgesEffect(Plane<Ink> ink, Rgb colour) : m_ink(std::move(ink)), m_colour(colour) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const Ink* a = m_ink.row(y).data();
        for (int x = x0; x < x1; ++x)
            out[x - x0] = {m_colour.r, m_colour.g, m_colour.b, float(a[x]) * (1.0f / kInkSteps)};
    }

private:
    Plane<Ink> m_ink;
    Rgb m_colour;
};

/// The smoothstep of v from lo to lo + 1 / inv_span: a multiplication by the inverse span (a
/// constant) and selects on the bits (pick), so that a row of them vectorises.
inline float smoothstep(float v, float lo, float inv_span) noexcept {
    const float u = (v - lo) * inv_span;
    const float t = pick(u > 1.0f, 1.0f, pick(u < 0.0f, 0.0f, u));
    return t * t * (3.0f - 2.0f * t);
}

/// Smooth value noise in [−1, 1] on a hashed integer lattice, for the hand-drawn wobble.
class ValueNoise {
public:
    explicit ValueNoise(std::uint64_t seed) : m_seed(seed) {}
    float operator()(float x, float y) const noexcept {
        const float fx = std::floor(x), fy = std::floor(y);
        const int ix = int(fx), iy = int(fy);
        const float tx = smoothstep(x - fx, 0.0f, 1.0f), ty = smoothstep(y - fy, 0.0f, 1.0f);
        const float a = lattice(ix, iy), b = lattice(ix + 1, iy);
        const float c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
        return lerp(lerp(a, b, tx), lerp(c, d, tx), ty);
    }

private:
    float lattice(int x, int y) const noexcept {
        SplitMix64 r(m_seed ^ (std::uint64_t(std::uint32_t(x)) * 0x9e3779b97f4a7c15ull) ^
                     (std::uint64_t(std::uint32_t(y)) * 0xc2b2ae3d27d4eb4full));
        return float(r.uniform(-1.0, 1.0));
    }
    std::uint64_t m_seed;
};

struct EdgeSettings {
    float width, crease, materials, depth_fade, darkness, wobble, wobble_scale;
};

/// How strongly a pixel is on an edge, 0..1, from its silhouette, crease and material-edge
/// bytes and the weights of the last two.
inline float edge_strength(std::uint8_t sil, std::uint8_t cr, std::uint8_t mat, float crease,
                           float materials) noexcept {
    const float a = smoothstep(float(sil), 64.0f, 1.0f / 96.0f);
    const float b = crease * smoothstep(float(cr), 40.0f, 1.0f / 80.0f);
    static_assert(kEdgeThreshold == 128);
    const float c = materials * float(mat >> 7);
    const float ab = pick(a < b, b, a);
    return pick(ab < c, c, ab);
}

/// Whether any of 8 bytes is at least `lo` (1 … 128), all at once: adding 128 − lo to the low
/// seven bits of each byte carries into its top bit exactly when they reach lo; the top bit
/// itself means 128 or more. No carry crosses a byte (127 + 127 < 256).
constexpr std::uint64_t kLowBits = 0x7f7f7f7f7f7f7f7full, kTopBits = 0x8080808080808080ull;
inline std::uint64_t bytes_from(const std::uint8_t* p) noexcept {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
}
inline std::uint64_t at_least(std::uint64_t bytes, std::uint8_t lo) noexcept {
    return (((bytes & kLowBits) + (128 - lo) * 0x0101010101010101ull) | bytes) & kTopBits;
}

/// Whether any of the 8 pixels from sil, cr and mat may be on an edge: a silhouette byte above
/// 64, a crease byte above 40 (if creases are drawn) or a material edge (if drawn). Anything
/// less has a strength of 0 (see edge_strength), and most of a picture is on no edge.
inline bool any_edge(const std::uint8_t* sil, const std::uint8_t* cr, const std::uint8_t* mat,
                     float crease, float materials) noexcept {
    std::uint64_t any = at_least(bytes_from(sil), 65);
    if (crease > 0.0f)
        any |= at_least(bytes_from(cr), 41);
    if (materials > 0.0f)
        any |= at_least(bytes_from(mat), kEdgeThreshold);
    return any != 0;
}

/// The scale of an edge pixel's line with distance: (near / depth)^fade in [0.15, 1]. A
/// silhouette pixel on the background takes the nearest depth of its neighbours.
float line_scale(const Plane<float>& depth, int x, int y, float near, float fade) noexcept {
    float z = depth.at(x, y);
    if (!std::isfinite(z))
        for (int j = std::max(0, y - 1); j <= std::min(depth.height() - 1, y + 1); ++j)
            for (int i = std::max(0, x - 1); i <= std::min(depth.width() - 1, x + 1); ++i)
                if (const float d = depth.at(i, j); std::isfinite(d))
                    z = std::isfinite(z) ? std::min(z, d) : d;
    const float ratio = std::isfinite(z) && z > near ? near / z : 1.0f;
    return std::clamp(std::pow(ratio, fade), 0.15f, 1.0f);
}

/// Each edge pixel stamps an antialiased disc of its line's radius; the ink is the maximum of
/// the stamps. Edge strengths are computed where they are read, never stored. Bands of
/// destination rows read their sources a radius beyond, so threads never write the same pixel and
/// the result does not depend on them.
Plane<Ink> stamp_lines(const Geometry& g, const Plane<float>& depth, float near,
                       const EdgeSettings& s, int threads) {
    const int w = g.width(), h = g.height();
    const float r_max = 0.5f * s.width;
    const int reach = int(std::ceil(r_max + 0.5f));
    Plane<Ink> ink(w, h, Ink(0));
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int sy = std::max(0, y0 - reach); sy < std::min(h, y1 + reach); ++sy) {
                const std::uint8_t* sil = g.silhouette.row(sy).data();
                const std::uint8_t* cr = g.crease.row(sy).data();
                const std::uint8_t* mat = g.material_edge.row(sy).data();
                for (int sx = 0; sx < w; ++sx) {
                    if ((sx & 7) == 0 && sx + 8 <= w &&
                        !any_edge(sil + sx, cr + sx, mat + sx, s.crease, s.materials)) {
                        sx += 7;
                        continue;
                    }
                    const float e = edge_strength(sil[sx], cr[sx], mat[sx], s.crease, s.materials);
                    if (e <= 0.0f)
                        continue;
                    const float k = line_scale(depth, sx, sy, near, s.depth_fade);
                    const float r = r_max * k, v = s.darkness * e * k;
                    const int n = int(std::ceil(r + 0.5f));
                    const float reach2 = (r + 0.5f) * (r + 0.5f);
                    for (int y = std::max(y0, sy - n); y < std::min(y1, sy + n + 1); ++y) {
                        Ink* out = ink.row(y).data();
                        const float dy = float(y - sy);
                        // Only the pixels nearer than r + 0.5 take ink (cover > 0): the
                        // row's chord of that circle, not the whole square.
                        const float chord2 = reach2 - dy * dy;
                        if (!(chord2 > 0.0f))
                            continue;
                        const int half = std::min(n, int(std::sqrt(chord2)));
                        for (int x = std::max(0, sx - half); x < std::min(w, sx + half + 1); ++x) {
                            const float dx = float(x - sx);
                            const float cover =
                                std::clamp(r + 0.5f - std::sqrt(dx * dx + dy * dy), 0.0f, 1.0f);
                            out[x] = std::max(out[x], to_ink(v * cover));
                        }
                    }
                }
            }
        },
        threads, 16);
    return ink;
}

/// The ink read through a smooth random displacement: lines that waver like a pen's.
Plane<Ink> wobbled(const Plane<Ink>& ink, const EdgeSettings& s, std::uint64_t seed, int threads) {
    const int w = ink.width(), h = ink.height();
    const ValueNoise nx(seed), ny(seed ^ 0x5bd1e995ull);
    const float f = 1.0f / s.wobble_scale;
    Plane<Ink> out(w, h, Ink(0));
    auto at = [&](int x, int y) { return float(ink.at(x, y)) * (1.0f / kInkSteps); };
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < w; ++x) {
                    const float u = std::clamp(float(x) + s.wobble * nx(float(x) * f, float(y) * f),
                                               0.0f, float(w - 1));
                    const float v = std::clamp(float(y) + s.wobble * ny(float(x) * f, float(y) * f),
                                               0.0f, float(h - 1));
                    const int i = std::min(int(u), w - 2 < 0 ? 0 : w - 2);
                    const int j = std::min(int(v), h - 2 < 0 ? 0 : h - 2);
                    const int i1 = std::min(i + 1, w - 1), j1 = std::min(j + 1, h - 1);
                    const float tx = u - float(i), ty = v - float(j);
                    out.at(x, y) = to_ink(std::clamp(
                        lerp(lerp(at(i, j), at(i1, j), tx), lerp(at(i, j1), at(i1, j1), tx), ty),
                        0.0f, 1.0f));
                }
        },
        threads, 8);
    return out;
}

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    if (!context.geometry)
        throw ParameterError("edges: needs the geometry's silhouettes and creases");
    const Geometry& g = *context.geometry;
    const EdgeSettings s{.width = float(params.number("width")),
                         .crease = float(params.number("crease")),
                         .materials = float(params.number("materials")),
                         .depth_fade = float(params.number("depth_fade")),
                         .darkness = float(params.number("darkness")),
                         .wobble = float(params.number("wobble")),
                         .wobble_scale = float(params.number("wobble_scale"))};
    const float near = float(g.options.reference_depth > 0 ? g.options.reference_depth : 1.0);
    Plane<Ink> ink = stamp_lines(g, context.depth, near, s, context.threads);
    if (s.wobble > 0.0f)
        ink = wobbled(ink, s, context.seed, context.threads);
    return std::make_unique<EdgesEffect>(std::move(ink), context.colour);
}

} // namespace

const EffectInfo& edges_effect() {
    static const EffectInfo info{
        .name = "edges",
        .label = "Edges",
        .category = "Lines",
        .help = "Lines from the z-buffer: silhouettes heavy, creases lighter, material "
                "boundaries if asked; thinner and lighter with distance, and optionally wobbling "
                "like a hand-drawn line. Shadow edges are never drawn.",
        .params = {{.key = "width",
                    .label = "Width",
                    .min = 0.25,
                    .max = 32,
                    .ui_min = 0.5,
                    .ui_max = 8,
                    .unit = "px",
                    .default_value = 2.0,
                    .help = "line width of a near silhouette",
                    .logarithmic = true},
                   {.key = "crease",
                    .label = "Creases",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.5,
                    .help = "darkness of creases (folds between faces) against silhouettes"},
                   {.key = "materials",
                    .label = "Material edges",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.0,
                    .help = "darkness of the boundaries between materials; 0 draws none"},
                   {.key = "depth_fade",
                    .label = "Depth fade",
                    .min = 0,
                    .max = 4,
                    .ui_min = 0,
                    .ui_max = 2,
                    .default_value = 0.4,
                    .help = "how fast lines thin and lighten beyond the near distance: they "
                            "scale by (near / depth) to this power"},
                   {.key = "darkness",
                    .label = "Darkness",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 1.0,
                    .help = "the effect on a near silhouette"},
                   {.key = "wobble",
                    .label = "Wobble",
                    .min = 0,
                    .max = 32,
                    .ui_min = 0,
                    .ui_max = 6,
                    .unit = "px",
                    .default_value = 0.0,
                    .help = "how far the hand-drawn line wanders from the edge; 0 is exact"},
                   {.key = "wobble_scale",
                    .label = "Wobble length",
                    .min = 1,
                    .max = 4096,
                    .ui_min = 4,
                    .ui_max = 400,
                    .unit = "px",
                    .default_value = 60.0,
                    .help = "the length of the wobble's waves",
                    .logarithmic = true}},
        .create = make,
        .needs_geometry = true,
        .example = {"--colour", "0.03,0.025,0.02", "--set", "width=3", "--set", "depth_fade=0.3",
                    "--set", "wobble=1"},
    };
    return info;
}

} // namespace capriccio::effects
