// Planes of quantised depth: the segmentation finds each plane from noisy normals; here each
// plane is fitted to the depth of all its pixels by least squares (thousands of staircase
// samples give its equation to a fraction of a quantum), grown over the neighbouring pixels
// whose depth lies on it (the outline pixels the smoothing bent), and its normal is given to
// every one of its pixels.
#include "capriccio/core/parallel_for.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace capriccio::geometry_detail {
namespace {

/// Weighted least-squares sums for depth = f(rx, ry) on one plane: perspective fits s = 1 / z
/// = a·rx + b·ry + c, orthographic z = a·rx + b·ry + c (both exact on a plane).
struct FitSums {
    glm::dmat3 ata{0.0};
    glm::dvec3 atb{0.0};
    glm::dvec3 sum_p{0.0}; ///< camera points, for the side the normal faces and the distance
    std::size_t pixels = 0;
};

/// The fitted function's coefficients (a, b, c), or false when the pixels do not fix them.
bool solve(const FitSums& f, glm::dvec3& abc) {
    const double det = glm::determinant(f.ata);
    if (!(std::abs(det) > 1e-300) || f.pixels < 3)
        return false;
    abc = glm::inverse(f.ata) * f.atb;
    return std::isfinite(abc.x) && std::isfinite(abc.y) && std::isfinite(abc.z);
}

} // namespace

bool fits_planes(const Geometry& g, const Setup& st) {
    return st.radius > 0 && !g.normal_check.imported;
}

void fit_planes(Geometry& g, const EPix& e, const Setup& st) {
    const int w = g.width(), h = g.height();
    const std::size_t count = g.planes.size();
    if (count <= 1)
        return;
    const auto& k = g.camera.intrinsics();
    auto rx_of = [&](int x) { return (x + 0.5 - k.cx) / k.fx; };
    auto ry_of = [&](int y) { return -(y + 0.5 - k.cy) / k.fy; };
    const bool persp = st.perspective;

    // The sums per plane. Quantisation is uniform in z, so in s = 1 / z its noise is q / z²:
    // each sample weighs z⁴ (normalised by the reference depth), the inverse of its variance.
    const double ref = g.options.reference_depth;
    std::vector<glm::dvec3> abc(count, glm::dvec3(0.0));
    std::vector<bool> fitted(count, false);
    std::vector<FitSums> sums(count);
    auto plane_depth = [&](std::uint32_t i, double rx, double ry) {
        const double v = abc[i].x * rx + abc[i].y * ry + abc[i].z;
        return persp ? 1.0 / v : v;
    };
    // One round of the fit over the pixels of each plane within `thr` of its previous fit (all
    // of them in the first round): a segment that took in a strip of another surface is fitted
    // again to the pixels that lie on its first fit, then again closer.
    auto fit_round = [&](double thr) {
        std::fill(sums.begin(), sums.end(), FitSums{});
        for (int y = 0; y < h; ++y) {
            const double ry = ry_of(y);
            const float* d = e.depth.row(y).data();
            const std::uint32_t* id = g.plane_id.row(y).data();
            for (int x = 0; x < w; ++x) {
                const std::uint32_t i = id[x];
                if (i == 0)
                    continue;
                const double z = d[x], rx = rx_of(x);
                if (fitted[i] && !(std::abs(z - plane_depth(i, rx, ry)) <= thr))
                    continue;
                const double zr = z / ref;
                const double wt = persp ? zr * zr * zr * zr : 1.0;
                const glm::dvec3 a(rx, ry, 1.0);
                FitSums& f = sums[i];
                f.ata += wt * glm::outerProduct(a, a);
                f.atb += wt * (persp ? 1.0 / z : z) * a;
                f.sum_p += persp ? glm::dvec3(rx * z, ry * z, z) : glm::dvec3(rx, ry, z);
                ++f.pixels;
            }
        }
        for (std::size_t i = 1; i < count; ++i)
            fitted[i] = solve(sums[i], abc[i]);
    };
    const double q = g.options.depth_quantum;
    for (double thr : {std::numeric_limits<double>::infinity(), 4.0 * q, 1.0 * q})
        fit_round(thr);

    // Each plane's world equation.
    const glm::dmat3 n2w(glm::transpose(glm::inverse(glm::dmat3(g.camera.camera_to_world()))));
    const glm::dmat4& c2w = g.camera.camera_to_world();
    for (std::size_t i = 1; i < count; ++i) {
        if (!fitted[i])
            continue;
        // On the plane n·p = d (camera space): perspective s = (n·(rx, ry, 1)) / d, so n
        // is along (a, b, c); orthographic z = a·rx + b·ry + c, so n is along (−a, −b, 1).
        glm::dvec3 n = persp ? abc[i] : glm::dvec3(-abc[i].x, -abc[i].y, 1.0);
        const glm::dvec3 mean = sums[i].sum_p / double(sums[i].pixels);
        n = glm::normalize(n);
        if (glm::dot(n, persp ? mean : glm::dvec3(0, 0, 1)) > 0)
            n = -n; // facing the camera
        const glm::dvec3 nw = glm::normalize(n2w * n);
        GeometryPlane& p = g.planes[i];
        p.normal = nw;
        p.distance = glm::dot(nw, glm::dvec3(c2w * glm::dvec4(mean, 1.0)));
    }

    // Pixels off their plane's fit leave it, and so do those of a segment that fixes no plane
    // (a line of pixels); the growth below takes back those that lie on a neighbouring plane.
    const double tol = 0.75 * q;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint32_t& i = g.plane_id.at(x, y);
            if (i != 0 && (!fitted[i] || !(std::abs(double(e.depth.at(x, y)) -
                                                    plane_depth(i, rx_of(x), ry_of(y))) <= tol)))
                i = 0;
        }

    // Growth: a pixel of no plane joins a neighbouring plane when its depth lies within the
    // quantisation of the plane's depth there and its own normal is not across a crease.
    const float cos_crease = float(std::cos(45.0 * M_PI / 180.0));
    std::vector<std::uint32_t> queue;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t i = g.plane_id.at(x, y);
            if (i != 0 && fitted[i])
                queue.push_back(std::uint32_t(y) * std::uint32_t(w) + std::uint32_t(x));
        }
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const int x = int(queue[head] % std::uint32_t(w)), y = int(queue[head] / std::uint32_t(w));
        const std::uint32_t i = g.plane_id.at(x, y);
        const glm::vec3 pn(g.planes[i].normal);
        const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
        for (int j = 0; j < 4; ++j) {
            const int qx = nx[j], qy = ny[j];
            if (qx < 0 || qy < 0 || qx >= w || qy >= h || g.plane_id.at(qx, qy) != 0)
                continue;
            const float z = e.depth.at(qx, qy);
            const glm::vec3 qn = g.normal.at(qx, qy);
            if (qn == glm::vec3(0.0f) || glm::dot(qn, pn) < cos_crease)
                continue;
            const double zp = plane_depth(i, rx_of(qx), ry_of(qy));
            if (!(std::abs(double(z) - zp) <= tol))
                continue;
            g.plane_id.at(qx, qy) = i;
            queue.push_back(std::uint32_t(qy) * std::uint32_t(w) + std::uint32_t(qx));
        }
    }

    // Counts and bounds after the growth, ids by size again, normals from the planes.
    std::vector<GeometryPlane> planes(g.planes.begin() + 1, g.planes.end());
    for (GeometryPlane& p : planes) {
        p.pixels = 0;
        p.bounds = Rect{};
    }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (const std::uint32_t i = g.plane_id.at(x, y); i != 0) {
                ++planes[i - 1].pixels;
                planes[i - 1].bounds = planes[i - 1].bounds.united(Rect{x, y, x + 1, y + 1});
            }
    // A segment that fixed no plane has no pixels left: it leaves the table.
    std::vector<GeometryPlane> kept;
    std::vector<std::uint32_t> kept_of(planes.size(), 0);
    for (std::size_t i = 0; i < planes.size(); ++i)
        if (planes[i].pixels > 0) {
            kept_of[i] = std::uint32_t(kept.size());
            kept.push_back(planes[i]);
        }
    const std::vector<std::uint32_t> kept_id = number_planes(g, std::move(kept));
    std::vector<std::uint32_t> id_of(planes.size(), 0);
    for (std::size_t i = 0; i < planes.size(); ++i)
        id_of[i] = planes[i].pixels > 0 ? kept_id[kept_of[i]] : 0;
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < w; ++x) {
                    std::uint32_t& id = g.plane_id.at(x, y);
                    if (id == 0)
                        continue;
                    id = id_of[id - 1];
                    const GeometryPlane& p = g.planes[id];
                    g.orientation_id.at(x, y) = p.orientation;
                    g.normal.at(x, y) = glm::vec3(p.normal);
                }
        },
        g.options.threads);
}

} // namespace capriccio::geometry_detail
