#pragma once
/// Texture images for the effect library: a grey or colour image with a mip-map pyramid, sampled
/// with wrapping (repeat) and trilinear filtering over a footprint, so a texture seen from far
/// away averages instead of shimmering. A texture is named: a built-in generated procedurally
/// (bricks, stones, windows, hatching, engraving, paper, noise...) or the path of an image file.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio::effects {

/// One texture: level 0 is the image resampled to a power-of-two size, each further level half
/// the size of the one before, down to 1 × 1. Immutable once made; sampling is thread-safe.
class Texture {
public:
    /// A grey texture from values in [0, 1]. Built-in grey textures follow the drawing
    /// convention: 0 is ink (a mark, a mortar joint, a window), 1 is paper.
    static std::shared_ptr<const Texture> grey(std::string name, const Plane<float>& values);
    /// A colour texture from straight scene-linear RGB (alpha is kept as coverage).
    static std::shared_ptr<const Texture> colour(std::string name, const Plane<Rgba>& pixels);

    const std::string& name() const noexcept { return m_name; }
    bool is_grey() const noexcept { return m_grey; }
    int width() const noexcept { return m_width; }   ///< level 0, a power of two
    int height() const noexcept { return m_height; } ///< level 0, a power of two
    int levels() const noexcept { return int(m_grey_levels.size()); }
    /// Mean of the grey values (luminance for a colour texture).
    float mean() const noexcept { return m_mean; }

    /// The grey value (a colour texture's luminance, 0 where negative) at texel coordinates
    /// (u, v) of level 0 (texel centres at half-integers, wrapping), filtered over a footprint
    /// of `footprint` texels per pixel; the texels are read to 16 bits (grey_unit()).
    float sample_grey(float u, float v, float footprint) const noexcept;
    /// The straight colour at (u, v); a grey texture gives (g, g, g, 1).
    Rgba sample_colour(float u, float v, float footprint) const noexcept;

    /// Anisotropic versions for an elliptical footprint: `minor` texels across, and the major
    /// axis (au, av) in texels (a plane seen at a grazing angle). Up to kMaxAnisotropy samples
    /// along the major axis, each filtered over the larger of `minor` and its share of it, so
    /// detail across the major axis is kept instead of blurred away.
    float sample_grey(float u, float v, float minor, float au, float av) const noexcept;
    Rgba sample_colour(float u, float v, float minor, float au, float av) const noexcept;
    static constexpr int kMaxAnisotropy = 4;

    /// The grey values of one level, row-major (for tests and for writing the texture).
    const Plane<float>& grey_level(int level) const noexcept {
        return m_grey_levels[std::size_t(level)];
    }
    const Plane<Rgba>& colour_level(int level) const noexcept {
        return m_colour_levels[std::size_t(level)];
    }
    /// The grey levels again as the samplers read them, one after the other in one array,
    /// level l from grey_level_offsets()[l]: texel (x, y) of a level w texels wide is entry
    /// y·w + x, holding in 16-bit steps of grey_unit() the four texels a bilinear tap there
    /// needs: (x, y), (x + 1, y), (x, y + 1) and (x + 1, y + 1), wrapped, from the low bits up.
    /// One 64-bit load a tap: the row sampler gathers them.
    const std::uint64_t* grey_quads() const noexcept { return m_grey_quads.data(); }
    const std::int32_t* grey_level_offsets() const noexcept { return m_grey_offsets.data(); }
    /// The grey value of one 16-bit step: the largest grey value over 65535, at least 1/65535.
    float grey_unit() const noexcept { return m_grey_unit; }

private:
    Texture() = default;
    void build_levels();

    std::string m_name;
    bool m_grey = true;
    int m_width = 0, m_height = 0;
    float m_mean = 0;
    std::vector<Plane<float>> m_grey_levels;  ///< always present (luminance for colour)
    std::vector<Plane<Rgba>> m_colour_levels; ///< colour textures only
    std::vector<std::uint64_t> m_grey_quads;  ///< the grey levels as bilinear quads
    std::vector<std::int32_t> m_grey_offsets; ///< where each level starts in it
    float m_grey_unit = 1.0f / 65535.0f;
};

/// The names of the built-in textures, in the order `capriccio textures` writes them.
const std::vector<std::string>& builtin_texture_names();
/// One line saying what built-in texture `name` is; empty for an unknown name.
std::string_view builtin_texture_description(std::string_view name) noexcept;

/// The texture named `name`: a built-in (generated once, cached, thread-safe) or the path of an
/// image file (loaded through capriccio's loader, cached by path and modification time).
/// Throws ParameterError naming the texture when it is neither, or when the file is broken.
std::shared_ptr<const Texture> find_texture(std::string_view name);

} // namespace capriccio::effects
