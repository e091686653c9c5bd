// Texture: a texture image laid on the picture (paper space) or on the surfaces in perspective,
// filtered by each pixel's footprint so that distant planes average instead of shimmering.
#include "capriccio/core/error.h"
#include "capriccio/effects/texture.h"
#include "core/simd_clones.h"
#include "effect_support.h"
#include "texture_mapping.h"
#include "texture_span.h"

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

/// The paint of n grey texture values; where there is no surface (minor < 0) the colour with
/// nothing of it. One loop per tint, each without branches, so that they vectorise.
CAPRICCIO_SIMD_CLONES
void tint_grey_row(Tint tint, bool invert, Rgb c, float strength, int n, const float* minor,
                   const float* grey, Rgba* o) noexcept {
    auto paint = [&](auto of_grey) {
        for (int i = 0; i < n; ++i) {
            const bool surface = !(minor[i] < 0.0f);
            const Rgba p = of_grey(pick(invert, 1.0f - grey[i], grey[i]));
            o[i] = {pick(surface, p.r, c.r), pick(surface, p.g, c.g), pick(surface, p.b, c.b),
                    pick(surface, p.a, 0.0f)};
        }
    };
    switch (tint) {
    case Tint::Multiply:
        return paint([&](float g) { return Rgba{c.r * g, c.g * g, c.b * g, strength}; });
    case Tint::Own:
        return paint([&](float g) { return Rgba{g, g, g, strength}; });
    case Tint::Opacity:
        return paint([&](float g) { return Rgba{c.r, c.g, c.b, strength * (1.0f - g)}; });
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
