// Texture: a texture image laid on the picture (paper space) or on the surfaces in perspective,
// filtered by each pixel's footprint so that distant planes average instead of shimmering.
#include "capriccio/core/error.h"
#include "capriccio/effects/texture.h"
#include "core/simd_clones.h"
#include "effect_support.h"
#include "texture_mapping.h"
#include "texture_span.h"

#include <cstdint>
#include <cstring>

#include <fmt/format.h>

namespace capriccio::effects {
namespace {

/// How the texture's values become the paint.
enum class Tint {
    Multiply, ///< the current colour times the texture's colour (a grey texture shades it)
    Own,      ///< the texture's own colours
    Opacity,  ///< the current colour, where the texture is dark (`invert`: where light)
};

/// Pixels mapped at a time: the mapping's buffers live on the stack.
constexpr int kChunk = TextureMapper::kMaxRow;
static_assert(kChunk <= kSpanPixels);

/// One pixel's four channels in one register (GCC and Clang vector extensions), and a mask of
/// them.
using Lanes4 = float __attribute__((vector_size(16)));
using Mask4 = std::int32_t __attribute__((vector_size(16)));

/// The paint of n grey texture values; where there is no surface (minor < 0) the colour with
/// nothing of it. Each tint is weight · scale + base, the weight being the grey value
/// (multiply: c·g, strength; own: g, strength) or one minus it (opacity: c, strength·(1 − g)).
/// The weights are found for the row in a loop that vectorises; then each pixel's paint is one
/// multiply, add, select and store of four channels (left to the loop vectoriser, sixteen
/// pixels' channels were stored one float at a time).
CAPRICCIO_SIMD_CLONES
void tint_grey_row(Tint tint, bool invert, Rgb c, float strength, int n, const float* minor,
                   const float* grey, Rgba* o) noexcept {
    const bool opacity = tint == Tint::Opacity;
    const Lanes4 scale = tint == Tint::Multiply ? Lanes4{c.r, c.g, c.b, 0.0f}
                         : opacity              ? Lanes4{0.0f, 0.0f, 0.0f, strength}
                                                : Lanes4{1.0f, 1.0f, 1.0f, 0.0f};
    const Lanes4 base = opacity ? Lanes4{c.r, c.g, c.b, 0.0f} : Lanes4{0.0f, 0.0f, 0.0f, strength};
    const Lanes4 none{c.r, c.g, c.b, 0.0f};
    float weight[kChunk];
    std::int32_t surface[kChunk];
    for (int i = 0; i < n; ++i) {
        const float g = pick(invert, 1.0f - grey[i], grey[i]);
        weight[i] = pick(opacity, 1.0f - g, g);
        surface[i] = -std::int32_t(!(minor[i] < 0.0f));
    }
    for (int i = 0; i < n; ++i) {
        const Lanes4 paint = scale * weight[i] + base;
        const Lanes4 p = (Mask4{} + surface[i]) ? paint : none;
        std::memcpy(static_cast<void*>(&o[i]), &p, sizeof(Rgba));
    }
}

class TextureEffect final : public paint::ColourSource {
public:
    TextureEffect(const EffectContext& context, std::shared_ptr<const Texture> texture,
                  const MappingSettings& mapping, Tint tint, bool invert, float strength)
        : m_texture(std::move(texture)), m_mapper(context, mapping, m_texture->width()),
          m_colour(context.colour), m_tint(tint), m_invert(invert), m_strength(strength) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        TextureMapper::Footprints f;
        for (int c0 = x0; c0 < x1; c0 += kChunk) {
            const int c1 = std::min(x1, c0 + kChunk);
            m_mapper.map_row(y, c0, c1, f);
            Rgba* o = out + (c0 - x0);
            if (m_texture->is_grey() || m_tint == Tint::Opacity)
                grey_span(c1 - c0, f, o);
            else
                colour_span(c1 - c0, f, o);
        }
    }

private:
    void grey_span(int n, const TextureMapper::Footprints& f, Rgba* o) const noexcept {
        float grey[kChunk];
        sample_grey_span(*m_texture, n, f.u, f.v, f.minor, f.au, f.av, grey);
        tint_grey_row(m_tint, m_invert, m_colour, m_strength, n, f.minor, grey, o);
    }

    void colour_span(int n, const TextureMapper::Footprints& f, Rgba* o) const noexcept {
        const Texture& t = *m_texture;
        for (int i = 0; i < n; ++i) {
            if (f.minor[i] < 0.0f) {
                o[i] = {m_colour.r, m_colour.g, m_colour.b, 0.0f};
                continue;
            }
            Rgba c = t.sample_colour(f.u[i], f.v[i], f.minor[i], f.au[i], f.av[i]);
            if (m_invert)
                c = {1.0f - c.r, 1.0f - c.g, 1.0f - c.b, c.a};
            if (m_tint == Tint::Multiply)
                c = {m_colour.r * c.r, m_colour.g * c.g, m_colour.b * c.b, c.a};
            o[i] = {c.r, c.g, c.b, m_strength * std::clamp(c.a, 0.0f, 1.0f)};
        }
    }

    std::shared_ptr<const Texture> m_texture;
    TextureMapper m_mapper;
    Rgb m_colour;
    Tint m_tint;
    bool m_invert;
    float m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    auto texture = find_texture(params.text("texture"));
    const std::string& tint = params.text("tint");
    const Tint t = tint == "multiply"  ? Tint::Multiply
                   : tint == "own"     ? Tint::Own
                   : tint == "opacity" ? Tint::Opacity
                                       : (texture->is_grey() ? Tint::Multiply : Tint::Own);
    return std::make_unique<TextureEffect>(context, std::move(texture), mapping_settings(params), t,
                                           params.toggle("invert"),
                                           float(params.number("strength")));
}

std::vector<ParamSpec> texture_params() {
    std::vector<ParamSpec> p{
        {.key = "texture",
         .label = "Texture",
         .type = ParamType::Texture,
         .default_value = std::string("bricks"),
         .help = "a built-in texture (bricks, stones, windows, hatch, cross-hatch, hatching, "
                 "engraving, paper, noise) or the path of an image file"}};
    for (ParamSpec& m : mapping_params("perspective", 1.0, 128.0))
        p.push_back(std::move(m));
    p.push_back({.key = "tint",
                 .label = "Tint",
                 .type = ParamType::Choice,
                 .default_value = std::string("auto"),
                 .help = "auto: a grey texture shades the current colour, a colour texture "
                         "gives its own colours; multiply; own; opacity: the current colour "
                         "where the texture is dark (windows painted light or dark)",
                 .choices = {"auto", "multiply", "own", "opacity"}});
    p.push_back({.key = "invert",
                 .label = "Invert",
                 .type = ParamType::Toggle,
                 .default_value = false,
                 .help = "uses the texture's negative: light and dark swap"});
    p.push_back(strength_param(1.0, "how much of the texture is painted; 0 paints nothing"));
    return p;
}

} // namespace

const EffectInfo& texture_effect() {
    static const EffectInfo info{
        .name = "texture",
        .label = "Texture",
        .category = "Texture",
        .help = "A texture laid on the picture or, in perspective, on each surface at its world "
                "size: bricks stay brick-sized at any distance, filtered so far planes do not "
                "shimmer.",
        .params = texture_params(),
        .create = make,
        .needs_geometry = true,
        .example = {"--set", "texture=bricks", "--set", "size=2.5", "--colour", "1,0.62,0.5",
                    "--mode", "multiply", "--lock", "material", "--at", "420,250"},
    };
    return info;
}

} // namespace capriccio::effects
