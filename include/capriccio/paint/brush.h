#pragma once
/// A round brush: size, hardness, opacity, flow, spacing, pressure curves, jitter.
#include "capriccio/paint/curve.h"

namespace capriccio::paint {

/// Where a brush's size is measured.
enum class BrushSpace {
    Paper,       ///< radius in image pixels; the dab is a circle on the picture
    Perspective, ///< radius in scene units; the dab is a disc on the surface under its centre
};

/// A round brush. Plain value with designated initialisers.
struct Brush {
    BrushSpace space = BrushSpace::Paper;
    float radius = 16;     ///< pixels (Paper) or scene units (Perspective), > 0
    float hardness = 0.8f; ///< [0, 1]: 1 hard, 0 soft (linear fall-off from the centre)
    float opacity = 1;     ///< [0, 1]: the most one stroke changes a pixel
    float flow = 1;        ///< [0, 1]: what one dab adds towards the opacity
    float spacing = 0.1f;  ///< dab spacing as a fraction of the dab diameter, > 0
    float jitter = 0;      ///< random offset of each dab, as a fraction of its radius
    Curve pressure_to_size = Curve::constant(1);    ///< multiplies `radius`
    Curve pressure_to_opacity = Curve::constant(1); ///< multiplies `opacity`
    bool operator==(const Brush&) const = default;
};

} // namespace capriccio::paint
