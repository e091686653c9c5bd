#pragma once
/// The effect library: every effect is a colour source that the brush, the fill and the command
/// line apply through the same locks and paint modes. An effect is one file in src/effects plus
/// one line in src/effects/effect_list.h.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "capriccio/core/epix.h"
#include "capriccio/effects/parameter.h"
#include "capriccio/paint/colour_source.h"

namespace capriccio {
struct Geometry;
}

namespace capriccio::effects {

/// What an effect may read when it is made for one operation.
struct EffectContext {
    const EPix& input; ///< the input image, its camera and ids
    /// The canvas before the operation. It changes while the operation paints, so an effect that
    /// reads it (pick-up of the canvas, blur) copies what it needs when it is made.
    const Plane<Rgba>& canvas;
    const Plane<float>& depth;            ///< the current depth (as modelled)
    const Plane<std::uint32_t>& material; ///< the current material ids
    const Geometry* geometry = nullptr;   ///< normals, planes, edges; null when not derived
    Rgb colour{1, 1, 1};                  ///< the current colour, scene-linear
    std::uint64_t seed = 0;               ///< random numbers of the operation
    int threads = 1;                      ///< for precomputation; ≤ 0: every core
};

/// Makes the colour source of one effect for one operation. The source may keep references
/// into the context's planes (they outlive the operation), never to the context itself.
using EffectFactory = std::unique_ptr<paint::ColourSource> (*)(const EffectContext& context,
                                                               const EffectParams& params);

/// One effect of the library.
struct EffectInfo {
    std::string name;     ///< identifier: "fog"
    std::string label;    ///< UI label: "Fog"
    std::string category; ///< groups the UI list: "Depth", "Texture", ...
    std::string help;     ///< one or two sentences for the UI and docs
    std::vector<ParamSpec> params;
    EffectFactory create = nullptr;
    bool needs_geometry = false; ///< reads normals, planes or edges
    /// Arguments of `capriccio fill` for the docs picture on the 640 × 400 `city` sample, e.g.
    /// {"--set", "source=pixel:320,180", "--colour", "1,0.6,0.2", "--mode", "lighten"}.
    std::vector<std::string> example;
};

/// Every effect, in the order of the UI list.
const std::vector<const EffectInfo*>& effect_registry();
/// The effect named `name`, or null.
const EffectInfo* find_effect(std::string_view name) noexcept;

/// Makes effect `name` with `params` (resolved against its declaration). Throws ParameterError
/// for an unknown effect, bad parameters, or missing geometry when the effect needs it.
std::unique_ptr<paint::ColourSource>
make_effect(std::string_view name, const EffectContext& context, const EffectParams& params);

} // namespace capriccio::effects
