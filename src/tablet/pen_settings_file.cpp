#include "capriccio/tablet/pen_settings_file.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "capriccio/core/error.h"

namespace capriccio::tablet {
namespace {

constexpr PointerButton kButtons[] = {PointerButton::Left, PointerButton::Right,
                                      PointerButton::Middle};

PointerButton button_from_json(const nlohmann::json& j, const char* key,
                               const std::string& source) {
    if (j.is_string())
        if (auto b = pointer_button_from_name(j.get<std::string>()))
            return *b;
    throw FormatError(source, fmt::format("{}: expected \"left\", \"right\" or \"middle\", not {}",
                                          key, j.dump().substr(0, 40)));
}

paint::Curve curve_from_json(const nlohmann::json& j, const std::string& source) {
    if (!j.is_array())
        throw FormatError(source, "pressure_curve: expected a list of points [x, y]");
    if (j.size() > kMaxCurvePoints)
        throw FormatError(source, fmt::format("pressure_curve: {} points, at most {}", j.size(),
                                              kMaxCurvePoints));
    paint::Curve c;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& p = j[i];
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            throw FormatError(source,
                              fmt::format("pressure_curve[{}]: expected a point [x, y]", i));
        const double x = p[0].get<double>(), y = p[1].get<double>();
        if (!(x >= 0 && x <= 1 && y >= 0 && y <= 1))
            throw FormatError(source,
                              fmt::format("pressure_curve[{}]: [{}, {}] is outside 0..1", i, x, y));
        c.points.push_back({float(x), float(y)});
    }
    if (const auto problem = pressure_curve_problem(c))
        throw FormatError(source, "pressure_curve: " + *problem);
    return c;
}

} // namespace

std::optional<std::string> pressure_curve_problem(const paint::Curve& curve) {
    const auto& p = curve.points;
    if (p.size() < 2)
        return fmt::format("{} point{}, at least 2", p.size(), p.size() == 1 ? "" : "s");
    if (p.size() > kMaxCurvePoints)
        return fmt::format("{} points, at most {}", p.size(), kMaxCurvePoints);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const bool inside = std::isfinite(p[i].x) && std::isfinite(p[i].y) && p[i].x >= 0 &&
                            p[i].x <= 1 && p[i].y >= 0 && p[i].y <= 1;
        if (!inside)
            return fmt::format("point {} ({}, {}) is outside 0..1", i, p[i].x, p[i].y);
        if (i > 0 && !(p[i].x > p[i - 1].x))
            return fmt::format("point {} (x {}) is not right of point {} (x {}): x must increase",
                               i, p[i].x, i - 1, p[i - 1].x);
    }
    return std::nullopt;
}

std::optional<PointerButton> pointer_button_from_name(std::string_view name) noexcept {
    for (PointerButton b : kButtons)
        if (name == pointer_button_name(b))
            return b;
    return std::nullopt;
}

const char* pointer_button_name(PointerButton button) noexcept {
    switch (button) {
    case PointerButton::Left:
        return "left";
    case PointerButton::Right:
        return "right";
    case PointerButton::Middle:
        return "middle";
    }
    return "left";
}

std::string pen_settings_json(const PenMappingSettings& s) {
    // Written by hand: the points on one line, each number in the shortest form that reads back
    // to the same float (0.8, not 0.800000011920929).
    std::string curve;
    for (const paint::CurvePoint& p : s.pressure_curve.points)
        curve += fmt::format("{}[{}, {}]", curve.empty() ? "" : ", ", p.x, p.y);
    return fmt::format("{{\n  \"capriccio_tablet\": {},\n  \"pressure_curve\": [{}],\n"
                       "  \"barrel1\": \"{}\",\n  \"barrel2\": \"{}\",\n"
                       "  \"keep_aspect\": {}\n}}\n",
                       kPenSettingsVersion, curve, pointer_button_name(s.barrel1),
                       pointer_button_name(s.barrel2), s.keep_aspect);
}

PenMappingSettings parse_pen_settings(std::string_view text, const std::string& source) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw FormatError(source, fmt::format("not valid JSON (byte {})", e.byte));
    } catch (const nlohmann::json::exception& e) { // a number beyond a double
        throw FormatError(source, fmt::format("not valid JSON ({})", e.what()));
    }
    if (!j.is_object())
        throw FormatError(source, "expected a JSON object with \"capriccio_tablet\"");
    const auto version = j.find("capriccio_tablet");
    if (version == j.end() || !version->is_number_integer())
        throw FormatError(source, "not Capriccio tablet settings (no \"capriccio_tablet\": 1)");
    if (version->get<std::int64_t>() != kPenSettingsVersion)
        throw FormatError(source, fmt::format("version {} of the tablet settings; this Capriccio "
                                              "reads version {}",
                                              version->dump(), kPenSettingsVersion));
    PenMappingSettings s;
    if (const auto c = j.find("pressure_curve"); c != j.end())
        s.pressure_curve = curve_from_json(*c, source);
    if (const auto b = j.find("barrel1"); b != j.end())
        s.barrel1 = button_from_json(*b, "barrel1", source);
    if (const auto b = j.find("barrel2"); b != j.end())
        s.barrel2 = button_from_json(*b, "barrel2", source);
    if (const auto k = j.find("keep_aspect"); k != j.end()) {
        if (!k->is_boolean())
            throw FormatError(source, "keep_aspect: expected true or false");
        s.keep_aspect = k->get<bool>();
    }
    return s;
}

std::optional<PenMappingSettings> read_pen_settings(const std::filesystem::path& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status))
        return std::nullopt;
    if (!std::filesystem::is_regular_file(status))
        throw FileError(path.string(), "not a regular file");
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw FileError(path.string(), ec.message());
    if (size > kMaxPenSettingsBytes)
        throw FileError(path.string(), fmt::format("{} bytes; tablet settings are at most {}", size,
                                                   kMaxPenSettingsBytes));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw FileError(path.string(), "cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw FileError(path.string(), "cannot be read");
    return parse_pen_settings(text.str(), path.string());
}

void write_pen_settings(const std::filesystem::path& path, const PenMappingSettings& settings) {
    if (const auto problem = pressure_curve_problem(settings.pressure_curve))
        throw ParameterError("tablet pressure curve: " + *problem);
    std::error_code ec;
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path(), ec);
    if (ec)
        throw FileError(path.parent_path().string(), ec.message());
    std::filesystem::path temporary = path;
    temporary += ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << pen_settings_json(settings);
        out.close();
        if (!out) {
            std::filesystem::remove(temporary, ec);
            throw FileError(path.string(), "cannot be written");
        }
    }
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw FileError(path.string(), ec.message());
    }
}

std::filesystem::path default_pen_settings_path() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    // The XDG spec: a relative value is invalid and ignored.
    if (xdg && *xdg && std::filesystem::path(xdg).is_absolute())
        return std::filesystem::path(xdg) / "capriccio" / "tablet.json";
    const char* home = std::getenv("HOME");
    if (home && *home)
        return std::filesystem::path(home) / ".config" / "capriccio" / "tablet.json";
    return {};
}

} // namespace capriccio::tablet
