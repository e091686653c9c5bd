#include "brush_state.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace capriccio::app {

void scale_brush(BrushState& state, float factor) noexcept {
    const bool paper = state.brush.space == paint::BrushSpace::Paper;
    state.brush.radius =
        std::clamp(state.brush.radius * factor, paper ? kMinPaperRadius : kMinPerspectiveRadius,
                   paper ? kMaxPaperRadius : kMaxPerspectiveRadius);
}

const effects::EffectParams& current_params(const BrushState& state) {
    static const effects::EffectParams none;
    auto it = state.effect_params.find(state.effect);
    return it == state.effect_params.end() ? none : it->second;
}

namespace {

/// The colour, mode and locks of every operation the toolbox makes.
Operation painting_operation(const BrushState& state, OperationKind kind, std::uint64_t seed) {
    Operation op;
    op.kind = kind;
    op.paint.mode = state.tool == Tool::Eraser ? paint::PaintMode::Erase : state.mode;
    op.paint.locks = state.locks;
    op.colour.kind = ColourKind::Effect;
    op.colour.effect = state.effect;
    op.colour.params = current_params(state);
    op.colour.flat = {state.colour.r, state.colour.g, state.colour.b, 1};
    op.colour.grain = state.grain.grain;
    op.colour.grain_strength = state.grain.grain_strength;
    op.colour.grain_scale = state.grain.grain_scale;
    op.colour.grain_contrast = state.grain.grain_contrast;
    op.seed = seed;
    return op;
}

} // namespace

void apply_preset(BrushState& state, const ToolPreset& preset) {
    if (state.tool == Tool::Eraser || state.tool == Tool::PickPoint)
        state.tool = Tool::Brush;
    state.effect = preset.effect;
    state.effect_params[preset.effect] = preset.params;
    state.colour = preset.colour;
    state.brush = preset.brush;
    state.mode = preset.paint.mode;
    state.locks = preset.paint.locks;
    state.fill_opacity = preset.brush.opacity;
    state.grain = preset.grain;
}

Operation fill_operation(const BrushState& state, float x, float y, std::uint64_t seed) {
    Operation op = painting_operation(state, OperationKind::Fill, seed);
    op.fill_x = x;
    op.fill_y = y;
    op.fill_opacity = state.fill_opacity;
    return op;
}

Operation stroke_operation(const BrushState& state, std::vector<paint::StrokeSample> samples,
                           std::uint64_t seed) {
    if (state.tool == Tool::DepthBrush) {
        Operation op;
        op.kind = OperationKind::DepthStroke;
        op.depth_stroke = state.depth;
        op.samples = std::move(samples);
        op.seed = seed;
        return op;
    }
    Operation op = painting_operation(state, OperationKind::Stroke, seed);
    op.brush = state.brush;
    op.samples = std::move(samples);
    return op;
}

Rect operation_bounds(const Operation& op, int width, int height) {
    const Rect image = Rect::of_size(width, height);
    switch (op.kind) {
    case OperationKind::Checkpoint:
    case OperationKind::ReleaseAccumulation:
        return {};
    case OperationKind::Fill:
    case OperationKind::PlaceCutout: // a cut-out or a depth change may reach anywhere
    case OperationKind::DepthStroke:
        return image;
    case OperationKind::Stroke:
        break;
    }
    if (op.brush.space != paint::BrushSpace::Paper)
        return image;
    Rect bounds;
    for (const paint::StrokeSample& s : op.samples) {
        const float r = op.brush.radius * std::max(op.brush.pressure_to_size(s.pressure), 0.0f) *
                            (1 + std::abs(op.brush.jitter)) +
                        2; // the anti-aliased rim and rounding
        bounds = bounds.united({.x0 = int(std::floor(s.x - r)),
                                .y0 = int(std::floor(s.y - r)),
                                .x1 = int(std::ceil(s.x + r)) + 1,
                                .y1 = int(std::ceil(s.y + r)) + 1});
    }
    return bounds.intersected(image);
}

} // namespace capriccio::app
