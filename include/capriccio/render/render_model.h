#pragma once
/// Rendering a Model into an EPix with OpenGL, off screen (a hidden GLFW window; works under Xvfb
/// with Mesa's software renderer). Needs a display; `render_available` says whether there is one.
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/epix.h"
#include "capriccio/render/model.h"

namespace capriccio::render {

/// The light of the picture: a sun and a sky.
struct Lighting {
    double sun_azimuth_deg = 135;  ///< clockwise from north (+Y) towards east (+X)
    double sun_elevation_deg = 40; ///< above the horizon
    bool shadows = false;          ///< the sun casts shadows (a shadow map)
};

/// The world unit vector towards the sun (Z up).
glm::dvec3 sun_direction(const Lighting& lighting) noexcept;

struct RenderSettings {
    Camera camera;
    Lighting lighting;
    /// Multisamples per pixel of the colour (capped by the driver); depth, ids and normals are
    /// taken at the pixel centre, exactly.
    int colour_samples = 8;
    /// Shadow map side in texels.
    int shadow_map_size = 2048;
    /// Called with a short line per stage ("shadow map", "ids", ...), may be empty.
    std::function<void(std::string_view)> progress;
};

/// Renders `model`: planar depth (+inf on the background), one material id per material with
/// its name, one object id per placed node, world normals facing the camera, and anti-aliased
/// colour (the model's colours and textures lit by the sun and the sky; the sky behind). The
/// camera is the EPix's. Throws Error when no OpenGL 3.3 context can be made.
EPix render_model(const Model& model, const RenderSettings& settings);

/// True when an off-screen OpenGL 3.3 context can be made; otherwise `why` says what failed.
bool render_available(std::string* why = nullptr);

/// A perspective (or, with `ortho_width`, orthographic) camera that frames the whole model from
/// the south-west, a little above, with a small margin.
Camera frame_model(const Model& model, int width, int height, double fov_y_deg = 45,
                   std::optional<double> ortho_width = std::nullopt);

/// The camera called `name` in the model file, for an image of `width × height`; throws
/// ParameterError naming the cameras there are when there is none of that name.
Camera model_camera(const Model& model, const std::string& name, int width, int height);

} // namespace capriccio::render
