#pragma once
// Where a texture lands on the picture: texel coordinates and the footprint (texels per pixel)
// of each pixel, in paper space or in perspective on the surface under the pixel. Shared by the
// texture and threshold effects (internal to src/effects).
#include <cstdint>
#include <string>
#include <vector>

#include "capriccio/effects/effect.h"

namespace capriccio::effects {

enum class TextureMapping {
    Paper,       ///< fixed to the picture: `scale` pixels a tile, rotated, offset
    Perspective, ///< on the surface's plane: upright on walls, world-aligned on floors and roofs
    Projected,   ///< on the surface's plane, its axes those of the world seen along `axis`
};

struct MappingSettings {
    TextureMapping mapping = TextureMapping::Paper;
    double scale_px = 128;             ///< Paper: pixels across one tile of the texture
    double rotation_deg = 0;           ///< Paper: anticlockwise on the picture
    double size = 1;                   ///< Perspective, Projected: scene units across one tile
    char axis = 'z';                   ///< Projected: the world axis the texture is projected along
    double offset_u = 0, offset_v = 0; ///< tile fractions
};

/// The mapping choices and their parameters as effects declare them (mapping, scale, rotation,
/// size, axis, offset_u, offset_v), and how to read them back.
std::vector<ParamSpec> mapping_params(const std::string& default_mapping, double default_size,
                                      double default_scale_px);
MappingSettings mapping_settings(const EffectParams& params);

/// Texel coordinates for one operation. Each plane of the geometry has its own projective map
/// from pixel to texel coordinates (exact: a plane's texture is a homography of the picture),
/// so a row costs a few multiplies and a divide per pixel; pixels on curved surfaces use their
/// own normal's plane.
class TextureMapper {
public:
    /// `texture_width`: texels across one tile. Keeps references into `context`'s planes.
    TextureMapper(const EffectContext& context, const MappingSettings& settings, int texture_width);

    /// What a row of pixels covers of the texture.
    struct Footprints {
        float u[128], v[128];   ///< texel coordinates of the pixel centres
        float minor[128];       ///< the footprint's width across; negative: no surface here
        float au[128], av[128]; ///< its major axis, in texels
    };
    static constexpr int kMaxRow = 128;
    /// The footprints of pixels [x0, x1) of row y, x1 − x0 ≤ kMaxRow; negative `minor` where
    /// there is no surface to map onto (background, in perspective).
    void map_row(int y, int x0, int x1, Footprints& out) const noexcept;

    /// Projective map: u = (hu · P) / (hw · P), v likewise, with P = (px, py, 1) pixel coordinates.
    struct Projective {
        float hu[3], hv[3], hw[3];
    };

private:
    Projective plane_map(const glm::dvec3& normal, double distance, double ref_x,
                         double ref_y) const noexcept;

    MappingSettings m_settings;
    double m_texels_per_unit = 1;
    int m_texture_width = 1;
    const Geometry* m_geometry = nullptr;
    const Plane<float>* m_depth = nullptr;
    glm::dvec3 m_up{0, 0, 1};
    std::vector<Projective> m_planes; ///< by plane id; entry 0 is the paper map
    // The rays of pixel coordinates P: origin A(P) and direction B(P), both affine in P.
    glm::dvec3 m_a0{0}, m_ax{0}, m_ay{0}, m_b0{0}, m_bx{0}, m_by{0};
};

} // namespace capriccio::effects
