#pragma once
// Helpers for the texture, threshold and grain tests: stripe textures written as user files,
// the period of a signal along a row, and the avenue's ground rows in the city sample.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "capriccio/geometry/geometry.h"
#include "effect_test_support.h"

namespace capriccio::test {

/// A `size` × `size` grey PNG of vertical cosine stripes, `cycles` across, in a fresh folder.
inline std::string write_stripes(const std::string& name, int size, int cycles) {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio_texture_tests";
    std::filesystem::create_directories(dir);
    Plane<Rgba> p(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double v = 0.5 + 0.5 * std::cos(2 * M_PI * cycles * (x + 0.5) / size);
            const float l = srgb_to_linear(float(v));
            p.at(x, y) = {l, l, l, 1};
        }
    const auto path = dir / (name + ".png");
    save_display_image(p, path);
    return path.string();
}

/// The mean period of `values` (crossings of `level`, placed by linear interpolation): twice
/// the distance from the first crossing to the last over the number of half periods.
inline double measured_period(const std::vector<float>& values, float level) {
    std::vector<double> crossings;
    for (std::size_t i = 1; i < values.size(); ++i) {
        const float a = values[i - 1] - level, b = values[i] - level;
        if ((a < 0) != (b < 0))
            crossings.push_back(double(i - 1) + double(a / (a - b)));
    }
    if (crossings.size() < 3)
        return 0;
    return 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

/// The longest run [x0, x1) of row y on plane `plane`.
inline std::pair<int, int> longest_run(const Geometry& g, int y, std::uint32_t plane) {
    int best0 = 0, best1 = 0;
    for (int x = 0; x < g.width();) {
        if (g.plane_id.at(x, y) != plane) {
            ++x;
            continue;
        }
        int e = x;
        while (e < g.width() && g.plane_id.at(e, y) == plane)
            ++e;
        if (e - x > best1 - best0)
            best0 = x, best1 = e;
        x = e;
    }
    return {best0, best1};
}

} // namespace capriccio::test
