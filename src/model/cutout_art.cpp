#include "capriccio/model/cutout_art.h"

#include "capriccio/core/error.h"
#include "capriccio/core/random.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace capriccio::model {
namespace {

using glm::dvec2;

/// A picture being drawn in metres: x right from the origin, y up from the ground.
class ArtCanvas {
public:
    ArtCanvas(double width_m, double height_m, int height_px)
        : m_scale(height_px / height_m), m_width_m(width_m),
          m_image(std::max(1, int(std::lround(width_m * height_px / height_m))), height_px,
                  Rgba{0, 0, 0, 0}) {}

    /// Composites the shape `sdf` (metres, < 0 inside) over the picture, in `colour` shaded by
    /// `shade(p)` ∈ [0, 2] (1 = as given).
    template <class Sdf, class Shade>
    void fill(Sdf&& sdf, Rgb colour, Shade&& shade) {
        const double px = 1.0 / m_scale;
        for (int y = 0; y < m_image.height(); ++y)
            for (int x = 0; x < m_image.width(); ++x) {
                const dvec2 p{(x + 0.5) * px - m_width_m * 0.5, (m_image.height() - y - 0.5) * px};
                const double d = sdf(p);
                const float a = float(std::clamp(0.5 - d / px, 0.0, 1.0));
                if (a <= 0)
                    continue;
                const float k = float(shade(p));
                const Rgba top{colour.r * k * a, colour.g * k * a, colour.b * k * a, a};
                Rgba& o = m_image.at(x, y);
                const float keep = 1 - a;
                o = {top.r + keep * o.r, top.g + keep * o.g, top.b + keep * o.b,
                     top.a + keep * o.a};
            }
    }
    template <class Sdf>
    void fill(Sdf&& sdf, Rgb colour) {
        fill(sdf, colour, [](dvec2) { return 1.0; });
    }
    Plane<Rgba> take() { return std::move(m_image); }

private:
    double m_scale;
    double m_width_m;
    Plane<Rgba> m_image;
};

double circle(dvec2 p, dvec2 c, double r) {
    return glm::length(p - c) - r;
}

/// A capsule from a to b of radius r.
double capsule(dvec2 p, dvec2 a, dvec2 b, double r) {
    const dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - a - t * ab) - r;
}

/// A box centred at c with half sizes h, corners rounded by r.
double box(dvec2 p, dvec2 c, dvec2 h, double r = 0) {
    const dvec2 q = glm::abs(p - c) - h + dvec2(r);
    return glm::length(glm::max(q, dvec2(0))) + std::min(std::max(q.x, q.y), 0.0) - r;
}

/// A trapezoid symmetric about x = cx, from y0 (half width w0) to y1 (half width w1).
double trapezoid(dvec2 p, double cx, double y0, double w0, double y1, double w1) {
    const double t = std::clamp((p.y - y0) / (y1 - y0), 0.0, 1.0);
    const double half = w0 + (w1 - w0) * t;
    const double dx = std::abs(p.x - cx) - half;
    const double dy = std::max(y0 - p.y, p.y - y1);
    return std::max(dx, dy);
}

Rgb srgb(float r, float g, float b) {
    return {srgb_to_linear(r), srgb_to_linear(g), srgb_to_linear(b)};
}

/// Light from the upper left: brighter towards (−1, 1) of a shape's centre.
auto lit_from(dvec2 centre, double radius, double contrast) {
    return [=](dvec2 p) {
        const dvec2 d = (p - centre) / radius;
        return std::clamp(1.0 + contrast * (-0.6 * d.x + 0.8 * d.y), 0.35, 1.8);
    };
}

Cutout tree(int h) {
    const double height = 8.0, width = 6.0;
    ArtCanvas c(width, height, h);
    const Rgb bark = srgb(0.36f, 0.27f, 0.2f);
    c.fill([](dvec2 p) { return trapezoid(p, 0, 0, 0.22, 3.6, 0.12); }, bark,
           [](dvec2 p) { return p.x < 0 ? 1.25 : 0.7; });
    c.fill([](dvec2 p) { return capsule(p, {0, 2.6}, {-1.1, 4.0}, 0.08); }, bark);
    c.fill([](dvec2 p) { return capsule(p, {0, 3.0}, {1.2, 4.4}, 0.07); }, bark);
    // The crown: clumps of foliage, back ones darker, each lit from the upper left.
    SplitMix64 random(8);
    for (int layer = 0; layer < 3; ++layer) {
        const int clumps = 9 - 2 * layer;
        for (int i = 0; i < clumps; ++i) {
            const double a = random.uniform(0, 2 * 3.14159265358979);
            const double rr = random.uniform(0, 1.0) * (1.6 - 0.4 * layer);
            const dvec2 centre{rr * std::cos(a) * 1.25, 5.3 + rr * std::sin(a) * 1.0 + 0.2 * layer};
            const double radius = random.uniform(0.9, 1.3) - 0.12 * layer;
            const float g = 0.8f + 0.15f * float(layer);
            const Rgb leaf = srgb(0.22f * g, 0.38f * g, 0.16f * g);
            c.fill([=](dvec2 p) { return circle(p, centre, radius); }, leaf,
                   lit_from(centre, radius, 0.45));
        }
    }
    return {.name = "Tree",
            .source = "capriccio cutouts: tree",
            .image = c.take(),
            .origin = {0.5, 1.0},
            .height_m = height};
}

Cutout person(int h) {
    const double height = 1.8, width = 0.7; // 1.75 m tall, in a picture with a little headroom
    ArtCanvas c(width, height, h);
    const Rgb coat = srgb(0.42f, 0.14f, 0.12f), trousers = srgb(0.16f, 0.17f, 0.22f);
    const Rgb skin = srgb(0.78f, 0.6f, 0.48f), hair = srgb(0.2f, 0.14f, 0.1f);
    auto side = [](dvec2 p) { return p.x < 0.02 ? 1.2 : 0.8; };
    c.fill([](dvec2 p) { return capsule(p, {-0.09, 0.05}, {-0.07, 0.85}, 0.065); }, trousers, side);
    c.fill([](dvec2 p) { return capsule(p, {0.09, 0.05}, {0.07, 0.85}, 0.065); }, trousers, side);
    c.fill([](dvec2 p) { return box(p, {-0.11, 0.03}, {0.07, 0.03}, 0.02); }, hair);
    c.fill([](dvec2 p) { return box(p, {0.11, 0.03}, {0.07, 0.03}, 0.02); }, hair);
    c.fill([](dvec2 p) { return capsule(p, {-0.2, 1.42}, {-0.26, 0.88}, 0.05); }, coat, side);
    c.fill([](dvec2 p) { return capsule(p, {0.2, 1.42}, {0.26, 0.88}, 0.05); }, coat, side);
    c.fill([](dvec2 p) { return trapezoid(p, 0, 0.8, 0.15, 1.44, 0.18) - 0.035; }, coat, side);
    c.fill([](dvec2 p) { return circle(p, {-0.26, 0.84}, 0.045); }, skin);
    c.fill([](dvec2 p) { return circle(p, {0.26, 0.84}, 0.045); }, skin);
    c.fill([](dvec2 p) { return capsule(p, {0, 1.47}, {0, 1.53}, 0.045); }, skin);
    c.fill(
        [](dvec2 p) {
            return circle(p, {0, 1.64}, 0.105);
        },
        skin, lit_from({0, 1.64}, 0.1, 0.3));
    c.fill([](dvec2 p) { return std::max(circle(p, {0, 1.655}, 0.112), 1.66 - p.y); }, hair);
    return {.name = "Person",
            .source = "capriccio cutouts: person",
            .image = c.take(),
            .origin = {0.5, 1.0},
            .height_m = height};
}

Cutout lamp(int h) {
    const double height = 4.8, width = 1.6;
    ArtCanvas c(width, height, h);
    const Rgb iron = srgb(0.12f, 0.13f, 0.14f), glass = srgb(1.0f, 0.86f, 0.55f);
    auto round_lit = [](dvec2 p) { return p.x < 0 ? 1.5 : 0.8; };
    c.fill([](dvec2 p) { return trapezoid(p, 0, 0, 0.16, 0.5, 0.09); }, iron, round_lit);
    c.fill([](dvec2 p) { return trapezoid(p, 0, 0.5, 0.055, 4.1, 0.04); }, iron, round_lit);
    c.fill([](dvec2 p) { return box(p, {0, 0.55}, {0.11, 0.04}, 0.01); }, iron);
    c.fill([](dvec2 p) { return box(p, {0, 4.1}, {0.09, 0.03}, 0.01); }, iron);
    c.fill([](dvec2 p) { return trapezoid(p, 0, 4.13, 0.1, 4.5, 0.17); }, glass,
           [](dvec2 p) { return 1.4 - 0.3 * (p.y - 4.13); });
    c.fill(
        [](dvec2 p) { return std::abs(p.x) - 0.012 + std::max(0.0, std::abs(p.y - 4.31) - 0.19); },
        iron);
    c.fill([](dvec2 p) { return trapezoid(p, 0, 4.5, 0.23, 4.62, 0.06) - 0.01; }, iron, round_lit);
    c.fill([](dvec2 p) { return circle(p, {0, 4.68}, 0.04); }, iron);
    return {.name = "Street lamp",
            .source = "capriccio cutouts: lamp",
            .image = c.take(),
            .origin = {0.5, 1.0},
            .height_m = height};
}

/// A riveted steel lattice girder (a Warren truss), greyscale so that it takes the colour it is
/// inserted with: the foreground of the paper's Fig 17.
Cutout girder(int h) {
    const double height = 3.0, width = 24.0, chord = 0.22, member = 0.09;
    ArtCanvas c(width, height, h);
    const Rgb steel{0.42f, 0.42f, 0.42f};
    auto top_lit = [=](dvec2 p) { return 0.8 + 0.5 * std::fmod(p.y + 10 * height, chord * 2); };
    const int bays = 12;
    const double span = width - 0.4; // a margin so the picture's corners stay clear
    const double bay = span / bays, x0 = -span / 2, lo = chord, hi = height - chord;
    for (int i = 0; i < bays; ++i) {
        const double a = x0 + i * bay;
        c.fill([=](dvec2 p) { return capsule(p, {a, lo}, {a + bay / 2, hi}, member); }, steel);
        c.fill(
            [=](dvec2 p) {
                return capsule(p, {a + bay / 2, hi}, {a + bay, lo}, member);
            },
            steel);
        c.fill(
            [=](dvec2 p) {
                return box(p, {a + bay / 2, height / 2}, {member / 2, hi / 2});
            },
            steel, [](dvec2) { return 0.7; });
    }
    c.fill(
        [=](dvec2 p) {
            return box(p, {0, height - chord / 2}, {span / 2, chord / 2});
        },
        steel, top_lit);
    c.fill([=](dvec2 p) { return box(p, {0, chord / 2}, {span / 2, chord / 2}); }, steel, top_lit);
    for (int i = 0; i <= 4 * bays; ++i) // rivets along both chords
        for (const double y : {chord / 2, height - chord / 2})
            c.fill(
                [=](dvec2 p) {
                    return circle(p, {x0 + i * bay / 4, y}, 0.035);
                },
                Rgb{0.7f, 0.7f, 0.7f});
    return {.name = "Girder",
            .source = "capriccio cutouts: girder",
            .image = c.take(),
            .origin = {0.5, 1.0},
            .height_m = height};
}

/// Stroke letters of a neon sign, on a unit cell 0.6 wide and 1 high: each a list of segments.
std::vector<std::pair<dvec2, dvec2>> letter(char ch) {
    switch (ch) {
    case 'H':
        return {{{0, 0}, {0, 1}}, {{0.6, 0}, {0.6, 1}}, {{0, 0.5}, {0.6, 0.5}}};
    case 'O':
        return {{{0, 0}, {0, 1}}, {{0.6, 0}, {0.6, 1}}, {{0, 0}, {0.6, 0}}, {{0, 1}, {0.6, 1}}};
    case 'T':
        return {{{0.3, 0}, {0.3, 1}}, {{0, 1}, {0.6, 1}}};
    case 'E':
        return {{{0, 0}, {0, 1}}, {{0, 0}, {0.6, 0}}, {{0, 0.5}, {0.45, 0.5}}, {{0, 1}, {0.6, 1}}};
    case 'L':
        return {{{0, 0}, {0, 1}}, {{0, 0}, {0.6, 0}}};
    default:
        return {};
    }
}

/// A roof sign: "HOTEL" in neon tubes on a dark board, greyscale so that the colour is chosen
/// when it is inserted (Figs 13 and 14).
Cutout sign(int h) {
    const double height = 1.6, width = 6.0, tube = 0.07;
    const std::string text = "HOTEL";
    ArtCanvas c(width, height, h);
    c.fill(
        [=](dvec2 p) {
            return box(p, {0, height / 2}, {width / 2, height / 2}, 0.08);
        },
        Rgb{0.08f, 0.08f, 0.08f});
    const double cell = 1.05, x0 = -cell * (double(text.size()) - 1) / 2 - 0.3;
    for (std::size_t i = 0; i < text.size(); ++i)
        for (const auto& stroke : letter(text[i])) {
            const dvec2 o{x0 + cell * double(i), 0.35}, s{1.0, 0.9};
            const dvec2 a = o + stroke.first * s, b = o + stroke.second * s;
            // A soft halo first, then the bright tube.
            c.fill([=](dvec2 p) { return capsule(p, a, b, tube * 2.6); }, Rgb{0.35f, 0.35f, 0.35f});
            c.fill([=](dvec2 p) { return capsule(p, a, b, tube); }, Rgb{1.0f, 1.0f, 1.0f});
        }
    return {.name = "Sign",
            .source = "capriccio cutouts: sign",
            .image = c.take(),
            .origin = {0.5, 1.0},
            .height_m = height};
}

} // namespace

std::vector<std::string> cutout_art_names() {
    return {"tree", "person", "lamp", "girder", "sign"};
}

Cutout make_cutout_art(const std::string& name, int height_px) {
    if (height_px < 16 || height_px > 4096)
        throw ParameterError(
            fmt::format("cut-out art: height must be 16 to 4096 pixels, not {}", height_px));
    if (name == "tree")
        return tree(height_px);
    if (name == "person")
        return person(height_px);
    if (name == "lamp")
        return lamp(height_px);
    if (name == "girder")
        return girder(height_px);
    if (name == "sign")
        return sign(height_px);
    throw ParameterError(
        fmt::format("no cut-out art named '{}' (tree, person, lamp, girder, sign)", name));
}

} // namespace capriccio::model
