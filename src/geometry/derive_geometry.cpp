// The geometry of an EPix: the options resolved from the image (quantum, reference depth), then
// the per-pixel buffers (derive_pixels.cpp), the plane segmentation (segment_planes.cpp) and,
// for quantised depth, the planes fitted to it (fit_planes.cpp).
#include "capriccio/core/error.h"
#include "capriccio/core/parallel_for.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace capriccio {
namespace geometry_detail {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The smallest step between horizontal neighbours that differ by under 5 %: the quantum of
/// quantised depth, or a tiny float step for renders.
double estimate_quantum(const EPix& e, int threads) {
    const int h = e.height(), w = e.width();
    std::vector<float> row_min(std::size_t(h), kInf);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* d = e.depth.row(y).data();
                // On the bits, which order non-negative floats as integers: the minimum is an
                // integer one and the tests are integer masks, so the loop vectorises (float
                // selects and short-circuit tests kept it a loop of branches).
                std::int32_t m = std::bit_cast<std::int32_t>(kInf);
                for (int x = 0; x + 1 < w; ++x) {
                    const float a = d[x], b = d[x + 1];
                    const std::int32_t step = std::bit_cast<std::int32_t>(std::abs(b - a));
                    const std::int32_t limit = std::bit_cast<std::int32_t>(0.05f * std::abs(a));
                    const std::int32_t ea = std::bit_cast<std::int32_t>(a) & 0x7f800000;
                    const std::int32_t eb = std::bit_cast<std::int32_t>(b) & 0x7f800000;
                    const bool ok =
                        (ea != 0x7f800000) & (eb != 0x7f800000) & (step > 0) & (step < limit);
                    const std::int32_t v = ok ? step : std::bit_cast<std::int32_t>(kInf);
                    m = std::min(m, v);
                }
                row_min[std::size_t(y)] = std::bit_cast<float>(m);
            }
        },
        threads);
    const float q = *std::min_element(row_min.begin(), row_min.end());
    return std::isfinite(q) ? double(q) : 0.0;
}

/// The 10th-percentile depth of the surface (near surfaces suffer quantisation most).
double near_depth(const EPix& e) {
    std::vector<float> sample;
    const auto px = e.depth.pixels();
    for (std::size_t i = 0; i < px.size(); i += 61)
        if (std::isfinite(px[i]) && px[i] > 0)
            sample.push_back(px[i]);
    if (sample.empty())
        return 1.0;
    auto nth = sample.begin() + std::ptrdiff_t(sample.size() / 10);
    std::nth_element(sample.begin(), nth, sample.end());
    return double(*nth);
}

} // namespace

Setup make_setup(const EPix& e, const GeometryOptions& o) {
    Setup st;
    const Camera& c = e.camera;
    st.perspective = c.kind() == ProjectionKind::Perspective;
    st.fx = float(c.intrinsics().fx);
    st.fy = float(c.intrinsics().fy);
    st.cx = float(c.intrinsics().cx);
    st.cy = float(c.intrinsics().cy);
    const glm::dmat3 c2w(c.camera_to_world());
    st.camera_to_world = glm::mat3(c2w);
    st.normal_to_world = glm::mat3(glm::transpose(glm::inverse(c2w)));
    st.quantum = float(o.depth_quantum);
    // Quantisation noise in footprints at the near surfaces: the slope error of one pixel.
    const double f = 0.5 * (c.intrinsics().fx + c.intrinsics().fy);
    const double sigma =
        st.perspective ? o.depth_quantum * f / o.reference_depth : o.depth_quantum * f;
    st.quantised = sigma >= 0.02;
    st.radius = o.smoothing_radius >= 0
                    ? o.smoothing_radius
                    : (st.quantised ? std::min(12, int(std::ceil(4.0 * std::sqrt(sigma)))) : 0);
    const double residual = sigma / std::pow(1.0 + st.radius, 1.5);
    st.noise_deg = float(std::atan(residual) * 180.0 / M_PI);
    return st;
}

} // namespace geometry_detail

using namespace geometry_detail;

namespace {

void check_input(const EPix& e) {
    if (e.depth.width() != e.camera.width() || e.depth.height() != e.camera.height() ||
        e.depth.empty())
        throw ParameterError("geometry: the EPix has no depth of its camera's size");
    if (e.material.width() != e.depth.width() || e.material.height() != e.depth.height())
        throw ParameterError("geometry: the EPix's material plane is not of its depth's size");
}

/// The normal check's counts over `r`: pixels compared and disagreeing (rows in parallel).
std::pair<std::size_t, std::size_t> normal_check_counts(const Geometry& g, Rect r) {
    std::size_t compared = 0, disagreeing = 0;
    std::mutex total;
    parallel_for(
        r.y0, r.y1,
        [&](int y0, int y1) {
            std::size_t c = 0, d = 0;
            for (int y = y0; y < y1; ++y) {
                const glm::vec3* n = g.normal.row(y).data();
                const std::uint8_t* sil = g.silhouette.row(y).data();
                const std::uint8_t* cr = g.crease.row(y).data();
                const std::uint8_t* dis = g.normal_disagrees.row(y).data();
                for (int x = r.x0; x < r.x1; ++x) {
                    const bool surface = n[x].x != 0.0f || n[x].y != 0.0f || n[x].z != 0.0f;
                    const bool edge = sil[x] >= kEdgeThreshold || cr[x] >= 77;
                    c += surface && !edge;
                    d += dis[x];
                }
            }
            const std::lock_guard lock(total);
            compared += c;
            disagreeing += d;
        },
        g.options.threads, 64);
    return {compared, disagreeing};
}

} // namespace

Geometry derive_geometry(const EPix& e, const GeometryOptions& options) {
    check_input(e);
    Geometry g;
    g.camera = e.camera;
    g.options = options;
    if (!(g.options.depth_quantum > 0))
        g.options.depth_quantum = estimate_quantum(e, options.threads);
    if (!(g.options.reference_depth > 0))
        g.options.reference_depth = near_depth(e);
    const Setup st = make_setup(e, g.options);
    g.options.smoothing_radius = st.radius;
    const int w = e.width(), h = e.height();
    g.normal_check.imported = options.normal_source == NormalSource::Auto && e.normal.has_value();
    // Every buffer is written in full below (derive_pixels, segment_planes): a recycled block
    // spares the kernel's zeroing of fresh pages.
    g.normal = Plane<glm::vec3>::for_overwrite(w, h);
    g.curvature = Plane<float>::for_overwrite(w, h);
    g.silhouette = Plane<std::uint8_t>::for_overwrite(w, h);
    g.crease = Plane<std::uint8_t>::for_overwrite(w, h);
    g.material_edge = Plane<std::uint8_t>::for_overwrite(w, h);
    g.plane_id = Plane<std::uint32_t>::for_overwrite(w, h);
    if (g.normal_check.imported)
        g.normal_disagrees = Plane<std::uint8_t>::for_overwrite(w, h);
    derive_pixels(g, e, st, Rect::of_size(w, h));
    if (g.normal_check.imported)
        std::tie(g.normal_check.compared, g.normal_check.disagreeing) =
            normal_check_counts(g, Rect::of_size(w, h));
    // The fit rewrites the ids, and an update of such a geometry derives it in full: no runs
    // are kept for it.
    const bool fit = fits_planes(g, st);
    segment_planes(g, e, st, !fit);
    if (fit)
        fit_planes(g, e, st);
    return g;
}

std::size_t geometry_bytes(const Geometry& g) noexcept {
    auto bytes = [](const auto& plane) { return plane.size() * sizeof(*plane.data()); };
    return bytes(g.normal) + bytes(g.curvature) + bytes(g.silhouette) + bytes(g.crease) +
           bytes(g.material_edge) + bytes(g.plane_id) + bytes(g.normal_disagrees) +
           g.planes.size() * sizeof(GeometryPlane) +
           g.orientations.size() * sizeof(GeometryOrientation) + kept_bytes(g.segmentation);
}

Plane<std::uint32_t> orientation_ids(const Geometry& g) {
    Plane<std::uint32_t> out = Plane<std::uint32_t>::for_overwrite(g.width(), g.height());
    std::vector<std::uint32_t> of_plane(g.planes.size());
    for (std::size_t i = 0; i < g.planes.size(); ++i)
        of_plane[i] = g.planes[i].orientation;
    parallel_for(
        0, g.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const std::uint32_t* ids = g.plane_id.row(y).data();
                std::uint32_t* o = out.row(y).data();
                for (int x = 0; x < g.width(); ++x)
                    o[x] = of_plane[ids[x]];
            }
        },
        g.options.threads);
    return out;
}

void update_geometry(Geometry& g, const EPix& e, Rect region) {
    check_input(e);
    if (e.width() != g.width() || e.height() != g.height() || !(e.camera == g.camera))
        throw ParameterError("geometry: update with an EPix of another size or camera");
    const bool imported = g.options.normal_source == NormalSource::Auto && e.normal.has_value();
    if (imported != g.normal_check.imported) {
        g = derive_geometry(e, g.options);
        return;
    }
    const Setup st = make_setup(e, g.options);
    if (fits_planes(g, st)) {
        // The fitted normals replaced the per-pixel ones that the segmentation reads.
        g = derive_geometry(e, g.options);
        return;
    }
    // The counts change only where the pixels are derived again.
    const Rect changed =
        region.dilated(kHalo + st.radius).intersected(Rect::of_size(e.width(), e.height()));
    if (imported) {
        const auto [c, d] = normal_check_counts(g, changed);
        g.normal_check.compared -= c;
        g.normal_check.disagreeing -= d;
    }
    derive_pixels(g, e, st, changed);
    if (imported) {
        const auto [c, d] = normal_check_counts(g, changed);
        g.normal_check.compared += c;
        g.normal_check.disagreeing += d;
    }
    update_planes(g, e, st, changed);
}

} // namespace capriccio
