#pragma once
/// How paint combines with the canvas under it.
#include <optional>
#include <string_view>

namespace capriccio::paint {

/// Every mode blends the canvas U towards a target B(U, C) by the paint's effect t × C.a:
/// out = U·(1 − k) + B·k with k = t·C.a (k = t for Erase and Restore). The targets (scene-linear, L
/// = Rec.709 luminance):
enum class PaintMode {
    Gouache,  ///< opaque: B = (C.rgb, 1)
    Ink,      ///< transparent, keeps the lighting under it: B.rgb = C.rgb · L(U.rgb), B.a = U.a
    Lighten,  ///< B.rgb = max(U.rgb, C.rgb)
    Darken,   ///< B.rgb = min(U.rgb, C.rgb)
    Multiply, ///< B.rgb = U.rgb · C.rgb
    Screen,   ///< B.rgb = U + C − U·C
    Erase,    ///< back to the input image: B = input pixel (the colour source is ignored)
    Restore,  ///< B = the colour source's pixel as it is (the input, or a named checkpoint)
};

/// The mode's name, lower case ("gouache", ...), for recipes and messages.
std::string_view paint_mode_name(PaintMode mode) noexcept;
/// The mode named `name` (as paint_mode_name writes it), or nothing.
std::optional<PaintMode> parse_paint_mode(std::string_view name) noexcept;

} // namespace capriccio::paint
