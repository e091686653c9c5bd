#include "capriccio/paint/paint_mode.h"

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

} // namespace capriccio::paint
