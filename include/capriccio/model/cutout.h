#pragma once
/// Cut-outs (entourage): pictures of trees, people and lamps placed into the model at depth, so
/// that "once a shape has been placed in the scene it behaves exactly as though it was part of
/// the original model": each pixel gets a depth from the cut-out's own plane and a material.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"
#include "capriccio/model/model_target.h"

namespace capriccio::model {

/// A cut-out picture with where it stands and how big it really is. Kept whole in the operation
/// that places it, so replaying the history needs no file.
struct Cutout {
    std::string name;   ///< the material it becomes (e.g. "Tree")
    std::string source; ///< where it was read from (provenance only)
    /// Scene-linear premultiplied RGBA; alpha 0 where the picture is not.
    Plane<Rgba> image;
    /// Where it stands, as a fraction of the picture's width and height from its top-left
    /// (0.5, 1 is the bottom centre).
    glm::dvec2 origin{0.5, 1.0};
    double height_m = 1.75; ///< real height of the whole picture, metres, > 0
    bool operator==(const Cutout&) const = default;
};

/// How a cut-out is oriented in the world.
enum class CutoutStance {
    Upright, ///< vertical, facing the viewer, standing on the point clicked
    Flat,    ///< lying on the surface under the click (a poster, a creeper, a paving slab)
    Wall,    ///< vertical and parallel to the wall under the click, slid along it
};

/// What a cut-out writes into the colour.
enum class CutoutColour {
    Own,         ///< its own colour
    Tinted,      ///< its luminance times the current colour (greyscale cut-outs)
    Transparent, ///< no colour and no depth: only the material (a model painted later)
};

/// Where and how a cut-out is placed. Plain value: the live preview edits it, the operation
/// commits it.
struct CutoutPlacement {
    float x = 0, y = 0; ///< the picture pixel clicked
    CutoutStance stance = CutoutStance::Upright;
    CutoutColour colour = CutoutColour::Own;
    double scale = 1;        ///< multiplies the real height, > 0
    double rotation_deg = 0; ///< Upright/Wall: about the vertical (out of the wall); Flat: in it
    double slide_m = 0;      ///< Wall: metres along the wall (positive to the picture's right)
    double lift_m = 0;       ///< metres off the surface, along its normal (Flat, Wall)
    std::optional<glm::dvec3> shadow_light; ///< world direction towards the sun, for a shadow
    float shadow_strength = 0.6f;           ///< [0, 1]: how much the shadow darkens
    bool operator==(const CutoutPlacement&) const = default;
};

/// A placed cut-out: the world frame its picture is mapped onto. World point of picture pixel
/// coordinates (u, v): `anchor + right·(u − origin_u)·metres_per_pixel + up·(origin_v −
/// v)·metres_per_pixel` (in scene units).
struct CutoutFrame {
    glm::dvec3 anchor{0.0}, right{1, 0, 0}, up{0, 0, 1}, normal{0, -1, 0};
    double units_per_pixel = 0; ///< scene units per picture pixel
    double origin_u = 0, origin_v = 0;
    /// The picture rectangle the cut-out covers (clipped to the image); empty when unseen.
    Rect bounds;
};

/// Reads a cut-out picture (any format `load` reads). Without alpha, the colour of its top-left
/// pixel is the key: pixels within `key_tolerance` of it become transparent. Throws FileError
/// or FormatError for a missing or unreadable file, ParameterError for a bad height or origin
/// or a picture with nothing opaque.
Cutout load_cutout(const std::filesystem::path& path, const std::string& name, double height_m,
                   glm::dvec2 origin = {0.5, 1.0}, float key_tolerance = 0.02f);

/// Checks the cut-out and the placement; throws ParameterError naming what is wrong.
void check_cutout(const Cutout& cutout, const CutoutPlacement& placement);

/// The world frame of `placement` over the model `target`. Throws ParameterError for a bad
/// cut-out or placement, or a click where nothing stands (the sky, outside the picture).
CutoutFrame cutout_frame(const ModelView& target, const Cutout& cutout,
                         const CutoutPlacement& placement);

/// Places the cut-out: colour (by `placement.colour`, tinted by `tint`), depth, normal and
/// material `material_id`, only where it is nearer than what is there. Returns the rectangle
/// whose depth or material changed (empty when the cut-out is wholly hidden). Throws as
/// `cutout_frame` before writing anything.
Rect place_cutout(ModelTarget& target, const Cutout& cutout, const CutoutPlacement& placement,
                  std::uint32_t material_id, Rgb tint);

/// The live preview: `out` (the image's size) gets, inside `rect`, the canvas with the cut-out
/// composited as `place_cutout` would paint it; nothing of `target` changes. For a transparent
/// paste the covered pixels are outlined by a half-tone of `tint`.
void render_cutout_preview(const ModelView& target, const Cutout& cutout,
                           const CutoutPlacement& placement, Rgb tint, Plane<Rgba>& out, Rect rect);

} // namespace capriccio::model
