#pragma once
/// An operation: a plain value that changes a document deterministically, recorded in the
/// history, replayed from recipes and tests.
#include <cstdint>
#include <string>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/effects/parameter.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/depth_brush.h"
#include "capriccio/paint/brush.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/paint/stroke.h"

namespace capriccio {

enum class OperationKind {
    Stroke,              ///< paints `samples` with `brush`
    Fill,                ///< the pipeline at once over the region the locks select
    Checkpoint,          ///< saves the canvas as checkpoint `name`
    ReleaseAccumulation, ///< ends the accumulation lock: later strokes build up afresh
    PlaceCutout,         ///< places `cutout` as `placement`; `colour.flat` is the tint
    DepthStroke,         ///< the z-buffer brush `depth_stroke` along `samples`
};

/// Where the paint's colour comes from.
enum class ColourKind {
    Flat,       ///< `flat` everywhere
    PickUp,     ///< the input image's own colour at each pixel (restore: from the input)
    Checkpoint, ///< the colour of checkpoint `checkpoint` (restore: from that checkpoint)
    Effect,     ///< effect `effect` of the library with `params`; `flat` is its current colour
};

struct ColourSpec {
    ColourKind kind = ColourKind::Flat;
    Rgba flat{1, 1, 1, 1}; ///< straight scene-linear RGB; `a` scales the effect
    std::string checkpoint;
    std::string effect;           ///< Effect: its registry name
    effects::EffectParams params; ///< Effect: its parameters (defaults fill the rest)
    /// Grain (any kind): a texture whose height changes how readily the paint takes; none when
    /// empty or when the strength is 0 (effects/grain.h).
    std::string grain;
    float grain_strength = 0; ///< [0, 1]
    float grain_scale = 1;    ///< pixels per texel of the grain
    float grain_contrast = 4; ///< how sharply peaks and valleys separate
    bool operator==(const ColourSpec&) const = default;
};

/// One change to a document. Only the fields of its kind matter.
struct Operation {
    OperationKind kind = OperationKind::Stroke;
    paint::PaintSettings paint;               ///< mode and locks (Stroke, Fill)
    ColourSpec colour;                        ///< Stroke, Fill
    paint::Brush brush;                       ///< Stroke
    std::vector<paint::StrokeSample> samples; ///< Stroke, image pixels
    float fill_x = 0, fill_y = 0;             ///< Fill: the pixel the locks are captured at
    float fill_opacity = 1;                   ///< Fill, [0, 1]
    std::string name;                         ///< Checkpoint
    std::uint64_t seed = 0;                   ///< random numbers (jitter) of the operation
    model::Cutout cutout;                     ///< PlaceCutout: the picture, kept for replay
    model::CutoutPlacement placement;         ///< PlaceCutout
    model::DepthStrokeSpec depth_stroke;      ///< DepthStroke
    bool operator==(const Operation&) const = default;
};

} // namespace capriccio
