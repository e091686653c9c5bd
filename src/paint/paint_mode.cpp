#include "capriccio/paint/paint_mode.h"

#include "core/simd_clones.h"
#include "paint/composite_kernel.h"

namespace capriccio::paint {

std::string_view paint_mode_name(PaintMode mode) noexcept {
    switch (mode) {
    case PaintMode::Gouache:
        return "gouache";
    case PaintMode::Ink:
        return "ink";
    case PaintMode::Lighten:
        return "lighten";
    case PaintMode::Darken:
        return "darken";
    case PaintMode::Multiply:
        return "multiply";
    case PaintMode::Screen:
        return "screen";
    case PaintMode::Erase:
        return "erase";
    case PaintMode::Restore:
        return "restore";
    }
    return "unknown";
}

std::optional<PaintMode> parse_paint_mode(std::string_view name) noexcept {
    for (int m = 0; m <= int(PaintMode::Restore); ++m)
        if (paint_mode_name(PaintMode(m)) == name)
            return PaintMode(m);
    return std::nullopt;
}

CAPRICCIO_SIMD_CLONES
void composite_row(PaintMode mode, Rgba* canvas, const Rgba* colour, const float* effect,
                   int count) noexcept {
    switch (mode) {
    case PaintMode::Gouache:
        return kernel::composite<PaintMode::Gouache>(canvas, colour, effect, count);
    case PaintMode::Ink:
        return kernel::composite<PaintMode::Ink>(canvas, colour, effect, count);
    case PaintMode::Lighten:
        return kernel::composite<PaintMode::Lighten>(canvas, colour, effect, count);
    case PaintMode::Darken:
        return kernel::composite<PaintMode::Darken>(canvas, colour, effect, count);
    case PaintMode::Multiply:
        return kernel::composite<PaintMode::Multiply>(canvas, colour, effect, count);
    case PaintMode::Screen:
        return kernel::composite<PaintMode::Screen>(canvas, colour, effect, count);
    case PaintMode::Erase:
        return kernel::composite<PaintMode::Erase>(canvas, colour, effect, count);
    case PaintMode::Restore:
        return kernel::composite<PaintMode::Restore>(canvas, colour, effect, count);
    }
}

} // namespace capriccio::paint
