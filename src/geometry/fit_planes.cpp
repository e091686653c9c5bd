// Planes of quantised depth: the segmentation finds each plane from noisy normals; here each
// plane is fitted to the depth of all its pixels by least squares (thousands of staircase
// samples give its equation to a fraction of a quantum), grown over the neighbouring pixels
// whose depth lies on it (the outline pixels the smoothing bent), joined by the planes found
// among the pixels left over (faces too thin for the segmentation's normals), and its normal is
// given to every one of its pixels.
#include "capriccio/core/parallel_for.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace capriccio::geometry_detail {
namespace {

/// Planes found among the pixels of no plane take this many at least: fewer would find facets
/// in the noise of curved surfaces.
constexpr std::size_t kMinFoundPixels = 4 * kMinPlanePixels;

/// Weighted least-squares sums for depth = f(rx, ry) on one plane: perspective fits s = 1 / z
/// = a·rx + b·ry + c, orthographic z = a·rx + b·ry + c (both exact on a plane).
struct FitSums {
    glm::dmat3 ata{0.0};
    glm::dvec3 atb{0.0};
    std::size_t pixels = 0;
};

/// The weighted least-squares sums of one fit, a pixel at a time. Quantisation is uniform in
/// z, so in s = 1 / z its noise is q / z²: each sample weighs z⁴ (normalised by the reference
/// depth), the inverse of its variance.
struct FitAccumulator {
    // The six distinct sums of the symmetric normal matrix.
    double sxx = 0, sxy = 0, sx = 0, syy = 0, sy = 0, s1 = 0;
    glm::dvec3 atb{0.0}, sum_p{0.0};
    std::size_t pixels = 0;

    void add(double z, double rx, double ry, bool persp, double inv_ref) noexcept {
        const double zr = z * inv_ref;
        const double wt = persp ? (zr * zr) * (zr * zr) : 1.0;
        const double b = persp ? 1.0 / z : z;
        const double wx = wt * rx, wy = wt * ry;
        sxx += wx * rx;
        sxy += wx * ry;
        sx += wx;
        syy += wy * ry;
        sy += wy;
        s1 += wt;
        atb += glm::dvec3(wx * b, wy * b, wt * b);
        sum_p += persp ? glm::dvec3(rx * z, ry * z, z) : glm::dvec3(rx, ry, z);
        ++pixels;
    }
    FitSums sums() const {
        return {glm::dmat3(sxx, sxy, sx, sxy, syy, sy, sx, sy, s1), atb, pixels};
    }
};

/// The fitted function's coefficients (a, b, c), or false when the pixels do not fix them:
/// fewer than three, or all on one line (a row of pixels), where the determinant of the normal
/// equations vanishes against the product of their diagonal.
bool solve(const FitSums& f, glm::dvec3& abc) {
    const double det = glm::determinant(f.ata);
    const double scale = f.ata[0][0] * f.ata[1][1] * f.ata[2][2];
    if (f.pixels < 3 || !(std::abs(det) > 1e-10 * scale))
        return false;
    abc = glm::inverse(f.ata) * f.atb;
    return std::isfinite(abc.x) && std::isfinite(abc.y) && std::isfinite(abc.z);
}

/// The stages of the fit over one geometry; plane ids index `abc`, `fitted` and `sums`.
class PlaneFitter : PixelGrid {
public:
    PlaneFitter(Geometry& g, const EPix& e, const Setup& st)
        : PixelGrid(g.camera, st.perspective), m_g(g), m_e(e), m_persp(st.perspective),
          m_q(g.options.depth_quantum), m_ref(g.options.reference_depth), m_noise_deg(st.noise_deg),
          m_radius(st.radius),
          m_n2w(glm::transpose(glm::inverse(glm::dmat3(g.camera.camera_to_world())))) {
        resize(g.planes.size());
    }

    /// Fits `planes` in four rounds: all their pixels, then those within 4, 1 and 0.6 quanta
    /// of the previous fit, so that a segment that took in a strip of another surface is
    /// fitted to its own (a plane's own pixels lie within half a quantum of it, so the last
    /// round leaves out most of a surface beside it that keeps within a quantum); then pixels
    /// off the fit leave the plane, and so do those of a plane the pixels do not fix (a line
    /// of pixels).
    void fit(const std::vector<std::uint32_t>& planes) {
        list_pixels(planes);
        for (double thr : {std::numeric_limits<double>::infinity(), 4.0 * m_q, m_q, 0.6 * m_q})
            fit_round(thr);
        for (const std::uint32_t i : planes)
            if (m_fitted[i])
                world_plane(i);
        for_planes([&](std::uint32_t i) {
            for (std::size_t k = m_start[i]; k < m_start[i + 1]; ++k) {
                const std::uint32_t p = m_list[k];
                const auto [x, y] = position(p);
                if (!m_fitted[i] || !on_plane(i, x, y))
                    m_g.plane_id.pixels()[p] = 0;
            }
        });
    }

    /// Grows the fitted planes over the neighbouring pixels of no plane whose depth lies on
    /// them and whose own normal is not across a crease (45°); with `rim`, over `rim` pixels
    /// whatever their normal (the smoothing bends the normals along an outline).
    void grow(int rim = 0) {
        const float cos_crease = float(std::cos(45.0 * M_PI / 180.0));
        std::vector<std::uint32_t> queue;
        std::vector<int> steps; // with `rim`: each queued pixel's steps from its plane
        // The pixels of planes (every plane left is fitted) beside a pixel of none, in raster
        // order: the others would claim nothing, so the claims are those of all of them.
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x) {
                if (m_g.plane_id.at(x, y) == 0)
                    continue;
                bool beside_none = false;
                for_neighbours(x, y, [&](int qx, int qy) {
                    beside_none = beside_none || m_g.plane_id.at(qx, qy) == 0;
                });
                if (beside_none) {
                    queue.push_back(index(x, y));
                    if (rim > 0)
                        steps.push_back(0);
                }
            }
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const auto [x, y] = position(queue[head]);
            const std::uint32_t i = m_g.plane_id.at(x, y);
            const glm::vec3 pn(m_g.planes[i].normal);
            const int step = rim > 0 ? steps[head] : 0;
            if (rim > 0 && step >= rim)
                continue;
            for_neighbours(x, y, [&](int qx, int qy) {
                const glm::vec3 qn = m_g.normal.at(qx, qy);
                if (m_g.plane_id.at(qx, qy) != 0 || qn == glm::vec3(0.0f) ||
                    (rim == 0 && !(glm::dot(qn, pn) >= cos_crease)) || !on_plane(i, qx, qy))
                    return;
                m_g.plane_id.at(qx, qy) = i;
                queue.push_back(index(qx, qy));
                if (rim > 0)
                    steps.push_back(step + 1);
            });
        }
    }

    /// Finds planes among the pixels of no plane. Each connected region of them (4-neighbours
    /// with normals within 45°, across no silhouette and into no crease of 13° plus twice the
    /// normals' expected noise) gives its planes one at a time (extract_planes): a thin face
    /// is one, a face beside another (a side wall under its roof, where the noisy normals join
    /// them) is one each, and a curved surface gives none.
    void discover() {
        // A crease that a region of one plane does not cross: without it a thin face joined
        // its neighbours through the pixels the smoothing bent. Where the normals are noisy
        // (8-bit depth) noise alone would cut planes into fragments, so the angle grows with it.
        const double crease_deg = std::min(90.0, 13.0 + 2.0 * m_noise_deg);
        const double crease_strength = 255.0 * std::sqrt(1.0 - std::cos(crease_deg * M_PI / 180.0));
        const int region_crease = int(std::min(255.0, std::ceil(crease_strength)));
        const float cos_crease = float(std::cos(45.0 * M_PI / 180.0));
        std::vector<std::uint32_t> queue;
        std::vector<std::uint8_t> seen(std::size_t(m_w) * std::size_t(m_h), 0);
        m_free.assign(seen.size(), 0);
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x) {
                if (seen[index(x, y)] || m_g.plane_id.at(x, y) != 0 ||
                    m_g.normal.at(x, y) == glm::vec3(0.0f))
                    continue;
                seen[index(x, y)] = 1;
                queue.assign(1, index(x, y));
                for (std::size_t head = 0; head < queue.size(); ++head) {
                    const auto [px, py] = position(queue[head]);
                    const glm::vec3 pn = m_g.normal.at(px, py);
                    for_neighbours(px, py, [&](int qx, int qy) {
                        const glm::vec3 qn = m_g.normal.at(qx, qy);
                        if (seen[index(qx, qy)] || m_g.plane_id.at(qx, qy) != 0 ||
                            m_g.silhouette.at(qx, qy) >= kEdgeThreshold ||
                            m_g.crease.at(qx, qy) >= region_crease || qn == glm::vec3(0.0f) ||
                            !(glm::dot(qn, pn) >= cos_crease))
                            return;
                        seen[index(qx, qy)] = 1;
                        queue.push_back(index(qx, qy));
                    });
                }
                // Regions too small to found a plane get none: noisy depth would otherwise
                // give one to nearly every pixel, and a table entry to each.
                if (queue.size() >= kMinFoundPixels)
                    extract_planes(queue);
            }
    }

    /// Takes planes from `region` (pixels of no plane) one at a time: of the fit to all its
    /// pixels left and the fits to windows around seeds spread over them, the one most of them
    /// lie on; grown over the connected pixels on it (the largest piece of them) and fitted
    /// again until it stops growing. Stops when the best takes fewer than kMinFoundPixels, or
    /// under 30% of the pixels left.
    void extract_planes(std::vector<std::uint32_t> region) {
        constexpr int kSeeds = 16, kMaxPlanes = 32, kMaxRegrowths = 4;
        constexpr std::size_t kScoreSamples = 4096;
        const int half = std::max(3, m_radius);
        for (const std::uint32_t p : region)
            m_free[p] = 1;
        std::sort(region.begin(), region.end()); // raster order: the seeds spread over it
        std::vector<std::uint32_t> support, grown;
        for (int found = 0; found < kMaxPlanes && region.size() >= kMinFoundPixels; ++found) {
            // The candidates, scored on a sample of the region.
            const std::size_t step = std::max<std::size_t>(1, region.size() / kScoreSamples);
            glm::dvec3 best(0.0), best_mean(0.0), abc(0.0), mean(0.0);
            std::size_t best_score = 0;
            for (int c = 0; c <= kSeeds; ++c) {
                if (c == 0) {
                    support = region;
                } else {
                    const auto [sx, sy] =
                        position(region[region.size() * std::size_t(c - 1) / kSeeds]);
                    support.clear();
                    for (int y = std::max(0, sy - half); y <= std::min(m_h - 1, sy + half); ++y)
                        for (int x = std::max(0, sx - half); x <= std::min(m_w - 1, sx + half); ++x)
                            if (m_free[index(x, y)])
                                support.push_back(index(x, y));
                }
                if (!fit_pixels(support, abc, mean))
                    continue;
                std::size_t score = 0;
                for (std::size_t k = 0; k < region.size(); k += step) {
                    const auto [x, y] = position(region[k]);
                    score += on_fit(abc, x, y);
                }
                if (score > best_score) {
                    best_score = score;
                    best = abc;
                    best_mean = mean;
                    grown = support;
                }
            }
            if (best_score == 0)
                break;
            abc = best;
            mean = best_mean;
            std::size_t before = 0;
            for (int round = 0; round < kMaxRegrowths && grown.size() > before; ++round) {
                before = grown.size();
                grow_on_fit(abc, grown);
                keep_largest_piece(grown);
                if (!fit_pixels(grown, abc, mean))
                    break;
            }
            grow_on_fit(abc, grown);
            keep_largest_piece(grown);
            // A plane takes 30% of the pixels left at least: each face of a region of a few
            // does, one of the many facets of a curved surface (those within the tolerance of a
            // fit) does not.
            if (grown.size() < kMinFoundPixels || 10 * grown.size() < 3 * region.size())
                break;
            const std::uint32_t id = std::uint32_t(m_abc.size());
            resize(id + 1);
            m_g.planes.resize(id + 1);
            m_abc[id] = abc;
            m_mean[id] = mean;
            m_fitted[id] = 1;
            world_plane(id);
            for (const std::uint32_t p : grown) {
                m_g.plane_id.pixels()[p] = id;
                m_free[p] = 0;
            }
            std::erase_if(region, [&](std::uint32_t p) { return !m_free[p]; });
        }
        for (const std::uint32_t p : region)
            m_free[p] = 0;
    }

    /// Joins each plane to a larger plane on which 90% of its pixels lie, a neighbour (a band
    /// of a grazing ground that the segmentation cut off at a step of the depth's levels) or
    /// one of the largest facing the same way (the other part of a face cut in two), and fits
    /// the joined planes again.
    void merge() {
        const std::size_t n = m_abc.size();
        std::vector<std::size_t> size(n, 0);
        for (const std::uint32_t i : m_g.plane_id.pixels())
            ++size[i];
        // Neighbouring pairs (smaller plane, larger fitted plane), and how many pixels of the
        // smaller lie on the larger: the first kMaxCandidates larger neighbours met in raster
        // order, so that a plane bordering very many others costs no more than a few.
        constexpr std::size_t kMaxCandidates = 8, kLargestPlanes = 64;
        std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> on(n);
        auto candidate = [&](std::uint32_t j, std::uint32_t i) {
            if (i == 0 || j == 0 || i == j || !m_fitted[i] || size[i] <= size[j] ||
                on[j].size() >= kMaxCandidates)
                return;
            for (const auto& c : on[j])
                if (c.first == i)
                    return;
            on[j].push_back({i, 0});
        };
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x) {
                const std::uint32_t j = m_g.plane_id.at(x, y);
                if (x + 1 < m_w) {
                    candidate(j, m_g.plane_id.at(x + 1, y));
                    candidate(m_g.plane_id.at(x + 1, y), j);
                }
                if (y + 1 < m_h) {
                    candidate(j, m_g.plane_id.at(x, y + 1));
                    candidate(m_g.plane_id.at(x, y + 1), j);
                }
            }
        // And the largest planes facing the same way (within 5°) wherever they are: a face
        // that something nearer cuts in two is two regions of one plane.
        std::vector<std::uint32_t> largest;
        for (std::uint32_t i = 1; i < n; ++i)
            if (m_fitted[i] && size[i] > 0)
                largest.push_back(i);
        std::stable_sort(largest.begin(), largest.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return size[a] > size[b]; });
        largest.resize(std::min<std::size_t>(largest.size(), kLargestPlanes));
        const double cos_facing = std::cos(5.0 * M_PI / 180.0);
        for (std::uint32_t j = 1; j < n; ++j) {
            if (size[j] == 0)
                continue;
            std::size_t added = 0;
            for (const std::uint32_t i : largest)
                if (added < kMaxCandidates && size[i] > size[j] &&
                    glm::dot(m_g.planes[i].normal, m_g.planes[j].normal) >= cos_facing) {
                    bool known = false;
                    for (const auto& c : on[j])
                        known = known || c.first == i;
                    if (!known) {
                        on[j].push_back({i, 0});
                        ++added;
                    }
                }
        }
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x)
                for (auto& c : on[m_g.plane_id.at(x, y)])
                    c.second += on_plane(c.first, x, y);
        // Largest first, so that a plane joins a plane that stays.
        std::vector<std::uint32_t> order(n), root(n);
        for (std::uint32_t i = 0; i < n; ++i)
            order[i] = root[i] = i;
        std::stable_sort(order.begin(), order.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return size[a] > size[b]; });
        bool merged = false;
        for (const std::uint32_t j : order)
            for (const auto& [i, count] : on[j])
                if (root[j] == j && root[i] == i && 10 * count >= 9 * size[j]) {
                    root[j] = i;
                    merged = true;
                }
        if (!merged)
            return;
        for (std::uint32_t& i : m_g.plane_id.pixels())
            i = root[i];
        std::vector<std::uint8_t> took(n, 0);
        for (std::uint32_t i = 1; i < n; ++i)
            took[root[i]] |= std::uint8_t(root[i] != i);
        std::vector<std::uint32_t> joined;
        for (std::uint32_t i = 1; i < n; ++i)
            if (took[i])
                joined.push_back(i);
        fit(joined);
    }

    /// Gives a plane the orientation of a larger plane facing within 10° of it when 85% of its
    /// pixels lie on a plane of that orientation too; the others leave it. A face only a level
    /// or two of depth deep (an entablature's front) leaves its own tilt uncertain by degrees,
    /// and pixels of a surface beside it (a column's top) tilt it further; the faces of a
    /// building are mostly parallel to its larger ones.
    void snap_orientations() {
        const std::size_t n = m_abc.size();
        std::vector<std::uint32_t> all;
        for (std::uint32_t i = 1; i < n; ++i)
            if (m_fitted[i])
                all.push_back(i);
        list_pixels(all);
        auto size = [&](std::uint32_t i) { return m_start[i + 1] - m_start[i]; };
        std::stable_sort(all.begin(), all.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return size(a) > size(b); });
        constexpr std::size_t kReferences = 64;
        const double cos_snap = std::cos(10.0 * M_PI / 180.0);
        const double cos_same = std::cos(0.01 * M_PI / 180.0);
        for (std::size_t k = 1; k < all.size(); ++k) {
            const std::uint32_t i = all[k];
            if (size(i) < kMinPlanePixels)
                break;
            const glm::dvec3 own = camera_normal(m_abc[i]);
            std::size_t best_on = 0;
            glm::dvec3 best(0.0);
            for (std::size_t r = 0; r < std::min(k, kReferences); ++r) {
                const glm::dvec3 ref = camera_normal(m_abc[all[r]]);
                const double c = std::abs(glm::dot(own, ref));
                if (c < cos_snap || c > cos_same)
                    continue;
                const glm::dvec3 abc = offset_fit(ref, i);
                std::size_t on = 0;
                for (std::size_t q = m_start[i]; q < m_start[i + 1]; ++q) {
                    const auto [x, y] = position(m_list[q]);
                    on += on_fit(abc, x, y);
                }
                if (on > best_on) {
                    best_on = on;
                    best = abc;
                }
            }
            if (20 * best_on >= 17 * size(i)) {
                m_abc[i] = best;
                // The mean moved along its ray onto the new plane: a point of it.
                const glm::dvec3 m = m_mean[i];
                m_mean[i] = m_persp ? m / glm::dot(best, m)
                                    : glm::dvec3(m.x, m.y, best.x * m.x + best.y * m.y + best.z);
                world_plane(i);
                for (std::size_t q = m_start[i]; q < m_start[i + 1]; ++q) {
                    const auto [x, y] = position(m_list[q]);
                    if (!on_plane(i, x, y))
                        m_g.plane_id.pixels()[m_list[q]] = 0;
                }
            }
        }
    }

    /// The fit of the plane of camera-space normal `n` that the most listed pixels of plane i
    /// lie on: its offset is the middle of the densest window of theirs a quantum wide (a
    /// plane's own pixels lie within half a quantum of it; a mean would lean towards the
    /// surface beside it).
    glm::dvec3 offset_fit(const glm::dvec3& n, std::uint32_t i) const {
        auto fit_of = [&](double d) {
            return m_persp ? n / d : glm::dvec3(-n.x / n.z, -n.y / n.z, d / n.z);
        };
        auto point = [&](std::uint32_t p) { return camera_point(p, m_e.depth.pixels()[p]); };
        std::vector<double> offsets;
        double depth_to_offset = 0; // how an error in z scales into n·p: n·r (or n.z)
        for (std::size_t q = m_start[i]; q < m_start[i + 1]; ++q) {
            const glm::dvec3 p = point(m_list[q]);
            offsets.push_back(glm::dot(n, p));
            depth_to_offset += std::abs(m_persp ? glm::dot(n, p) / p.z : n.z);
        }
        if (offsets.empty())
            return glm::dvec3(0.0);
        depth_to_offset /= double(offsets.size());
        std::sort(offsets.begin(), offsets.end());
        const double width = 1.0 * m_q * depth_to_offset;
        std::size_t best = 0, best_count = 0;
        for (std::size_t lo = 0, hi = 0; lo < offsets.size(); ++lo) {
            while (hi < offsets.size() && offsets[hi] <= offsets[lo] + width)
                ++hi;
            if (hi - lo > best_count) {
                best_count = hi - lo;
                best = lo;
            }
        }
        return fit_of(offsets[best] + 0.5 * width);
    }

    /// Counts and bounds, ids by size (planes left with fewer than kMinPlanePixels leave the
    /// table, their pixels on no plane), the planes' normals on their pixels, and orientation 0
    /// on every pixel of no plane (the segmentation's numbers are stale).
    void finish() {
        Geometry& g = m_g;
        std::vector<GeometryPlane> planes(g.planes.begin() + 1, g.planes.end());
        for (GeometryPlane& p : planes) {
            p.pixels = 0;
            p.bounds = Rect{};
        }
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x)
                if (const std::uint32_t i = g.plane_id.at(x, y); i != 0) {
                    ++planes[i - 1].pixels;
                    planes[i - 1].bounds = planes[i - 1].bounds.united(Rect{x, y, x + 1, y + 1});
                }
        std::vector<GeometryPlane> kept;
        std::vector<std::uint32_t> kept_of(planes.size(), 0);
        for (std::size_t i = 0; i < planes.size(); ++i)
            if (planes[i].pixels >= kMinPlanePixels) {
                kept_of[i] = std::uint32_t(kept.size());
                kept.push_back(planes[i]);
            }
        const std::vector<std::uint32_t> kept_id = number_planes(g, std::move(kept));
        std::vector<std::uint32_t> id_of(planes.size(), 0);
        for (std::size_t i = 0; i < planes.size(); ++i)
            id_of[i] = planes[i].pixels >= kMinPlanePixels ? kept_id[kept_of[i]] : 0;
        parallel_for(
            0, m_h,
            [&](int y0, int y1) {
                for (int y = y0; y < y1; ++y)
                    for (int x = 0; x < m_w; ++x) {
                        std::uint32_t& id = g.plane_id.at(x, y);
                        id = id == 0 ? 0 : id_of[id - 1];
                        if (id != 0)
                            g.normal.at(x, y) = glm::vec3(g.planes[id].normal);
                    }
            },
            g.options.threads);
    }

private:
    void resize(std::size_t n) {
        m_abc.resize(n, glm::dvec3(0.0));
        m_fitted.resize(n, 0);
        m_mean.resize(n, glm::dvec3(0.0));
    }
    /// Whether the pixel's depth lies within the quantisation (0.75 quanta) of fit abc's.
    bool on_fit(const glm::dvec3& abc, int x, int y) const noexcept {
        return !off_fit(abc, m_e.depth.at(x, y), rx_of(x), ry_of(y), 0.75 * m_q);
    }
    bool on_plane(std::uint32_t i, int x, int y) const noexcept { return on_fit(m_abc[i], x, y); }

    /// Fits `abc` (and the mean of the pixels fitted) to the depth of `pixels` in the rounds
    /// of `fit`; false when they do not fix a plane.
    bool fit_pixels(const std::vector<std::uint32_t>& pixels, glm::dvec3& abc,
                    glm::dvec3& mean) const {
        const double inv_ref = 1.0 / m_ref;
        bool fitted = false;
        for (double thr : {std::numeric_limits<double>::infinity(), 4.0 * m_q, m_q, 0.6 * m_q}) {
            FitAccumulator acc;
            for (const std::uint32_t p : pixels) {
                const auto [x, y] = position(p);
                const double z = m_e.depth.pixels()[p];
                if (!fitted || !off_fit(abc, z, rx_of(x), ry_of(y), thr))
                    acc.add(z, rx_of(x), ry_of(y), m_persp, inv_ref);
            }
            glm::dvec3 solved;
            if (solve(acc.sums(), solved)) {
                abc = solved;
                mean = acc.sum_p / double(acc.pixels);
                fitted = true;
            } else if (!fitted) {
                return false;
            }
        }
        return true;
    }

    /// Replaces `pixels` with the free pixels on fit `abc` that connect (4-neighbours whose
    /// normals are within 45° of the fit's) to those of them on it.
    void grow_on_fit(const glm::dvec3& abc, std::vector<std::uint32_t>& pixels) {
        const glm::vec3 n(glm::normalize(m_n2w * camera_normal(abc)));
        const float cos_crease = float(std::cos(45.0 * M_PI / 180.0));
        constexpr std::uint8_t kFree = 1, kTaken = 2;
        std::vector<std::uint32_t> out;
        for (const std::uint32_t p : pixels) {
            const auto [x, y] = position(p);
            if (m_free[p] == kFree && on_fit(abc, x, y)) {
                m_free[p] = kTaken;
                out.push_back(p);
            }
        }
        for (std::size_t head = 0; head < out.size(); ++head) {
            const auto [x, y] = position(out[head]);
            for_neighbours(x, y, [&](int qx, int qy) {
                const std::uint32_t q = index(qx, qy);
                if (m_free[q] != kFree ||
                    !(std::abs(glm::dot(m_g.normal.at(qx, qy), n)) >= cos_crease) ||
                    !on_fit(abc, qx, qy))
                    return;
                m_free[q] = kTaken;
                out.push_back(q);
            });
        }
        for (const std::uint32_t p : out)
            m_free[p] = kFree;
        pixels = std::move(out);
    }

    /// Lists the pixels of `planes` (m_start, m_list: raster order within a plane) and deals the
    /// planes to one group per thread, largest first to the least loaded.
    void list_pixels(const std::vector<std::uint32_t>& planes) {
        const std::size_t n = m_abc.size();
        std::vector<std::uint8_t> listed(n, 0);
        for (const std::uint32_t i : planes)
            listed[i] = i != 0;
        m_start.assign(n + 1, 0);
        const auto ids = m_g.plane_id.pixels();
        for (const std::uint32_t i : ids)
            m_start[i + 1] += listed[i];
        for (std::size_t i = 0; i < n; ++i)
            m_start[i + 1] += m_start[i];
        m_list.resize(m_start[n]);
        std::vector<std::size_t> next(m_start.begin(), m_start.end() - 1);
        for (std::size_t p = 0; p < ids.size(); ++p)
            if (listed[ids[p]])
                m_list[next[ids[p]]++] = std::uint32_t(p);
        std::vector<std::uint32_t> by_size;
        for (const std::uint32_t i : planes)
            if (i != 0)
                by_size.push_back(i);
        auto size = [&](std::uint32_t i) { return m_start[i + 1] - m_start[i]; };
        std::stable_sort(by_size.begin(), by_size.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return size(a) > size(b); });
        const int threads = resolve_thread_count(m_g.options.threads);
        m_groups.assign(std::size_t(threads), {});
        std::vector<std::size_t> load(std::size_t(threads), 0);
        for (const std::uint32_t i : by_size) {
            const auto least = std::min_element(load.begin(), load.end()) - load.begin();
            m_groups[std::size_t(least)].push_back(i);
            load[std::size_t(least)] += size(i);
        }
    }

    /// Calls body(i) for every listed plane, the groups on their threads. Each plane's result
    /// is computed by one thread in raster order: the same for any thread count.
    template <class F>
    void for_planes(F body) {
        parallel_for(
            0, int(m_groups.size()),
            [&](int g0, int g1) {
                for (int gi = g0; gi < g1; ++gi)
                    for (const std::uint32_t i : m_groups[std::size_t(gi)])
                        body(i);
            },
            int(m_groups.size()), 1);
    }

    /// Keeps the largest 4-connected piece of `pixels` (free pixels of the region): the fit
    /// to a whole region also crosses its other faces, in stripes apart from its own.
    void keep_largest_piece(std::vector<std::uint32_t>& pixels) {
        constexpr std::uint8_t kFree = 1, kListed = 2, kSeen = 3;
        for (const std::uint32_t p : pixels)
            m_free[p] = kListed;
        std::vector<std::uint32_t> piece, largest;
        for (const std::uint32_t start : pixels) {
            if (m_free[start] != kListed)
                continue;
            m_free[start] = kSeen;
            piece.assign(1, start);
            for (std::size_t head = 0; head < piece.size(); ++head) {
                const auto [x, y] = position(piece[head]);
                for_neighbours(x, y, [&](int qx, int qy) {
                    const std::uint32_t q = index(qx, qy);
                    if (m_free[q] == kListed) {
                        m_free[q] = kSeen;
                        piece.push_back(q);
                    }
                });
            }
            if (piece.size() > largest.size())
                std::swap(piece, largest);
        }
        for (const std::uint32_t p : pixels)
            m_free[p] = kFree;
        std::sort(largest.begin(), largest.end());
        pixels = std::move(largest);
    }

    /// Whether depth z at ray (rx, ry) lies further than `thr` from the fit `abc`.
    bool off_fit(const glm::dvec3& abc, double z, double rx, double ry, double thr) const noexcept {
        const double v = abc.x * rx + abc.y * ry + abc.z; // s or z of the fit
        // |z − 1/v| ≤ thr as |z·v − 1| ≤ thr·|v|, without a division.
        return m_persp ? !(std::abs(z * v - 1.0) <= thr * std::abs(v)) : !(std::abs(z - v) <= thr);
    }

    /// One round of the fit of the listed planes, over their pixels within `thr` of the
    /// previous fit.
    void fit_round(double thr) {
        const double inv_ref = 1.0 / m_ref;
        const bool trimmed = thr < std::numeric_limits<double>::infinity();
        for_planes([&](std::uint32_t i) {
            FitAccumulator acc;
            const bool was_fitted = m_fitted[i] != 0;
            const glm::dvec3 abc = m_abc[i];
            const float* depth = m_e.depth.pixels().data();
            const std::uint32_t w = std::uint32_t(m_w);
            // The row, by counting from the plane's first pixel: the list is in raster order.
            std::uint32_t y = m_start[i] < m_start[i + 1] ? m_list[m_start[i]] / w : 0;
            std::uint32_t row_start = y * w;
            for (std::size_t k = m_start[i]; k < m_start[i + 1]; ++k) {
                const std::uint32_t p = m_list[k];
                while (p >= row_start + w) {
                    row_start += w;
                    ++y;
                }
                const double z = depth[p];
                const double rx = rx_of(int(p - row_start)), ry = ry_of(int(y));
                if (was_fitted && trimmed && off_fit(abc, z, rx, ry, thr))
                    continue;
                acc.add(z, rx, ry, m_persp, inv_ref);
            }
            // A trimmed round that keeps too few pixels to fix a plane keeps the previous fit.
            glm::dvec3 solved;
            if (solve(acc.sums(), solved)) {
                m_abc[i] = solved;
                m_mean[i] = acc.sum_p / double(acc.pixels);
                m_fitted[i] = 1;
            } else if (!was_fitted) {
                m_fitted[i] = 0;
            }
        });
    }

    /// The unit camera-space normal of fit abc, either way. On the plane n·p = d (camera
    /// space): perspective s = (n·(rx, ry, 1)) / d, so n is along (a, b, c); orthographic
    /// z = a·rx + b·ry + c, so n is along (−a, −b, 1).
    glm::dvec3 camera_normal(const glm::dvec3& abc) const {
        return glm::normalize(m_persp ? abc : glm::dvec3(-abc.x, -abc.y, 1.0));
    }

    /// Plane i's world equation from its fit.
    void world_plane(std::uint32_t i) {
        glm::dvec3 n = camera_normal(m_abc[i]);
        const glm::dvec3 mean = m_mean[i];
        if (glm::dot(n, m_persp ? mean : glm::dvec3(0, 0, 1)) > 0)
            n = -n; // facing the camera
        const glm::dvec3 nw = glm::normalize(m_n2w * n);
        GeometryPlane& p = m_g.planes[i];
        p.normal = nw;
        p.distance = glm::dot(nw, glm::dvec3(m_g.camera.camera_to_world() * glm::dvec4(mean, 1.0)));
    }

    Geometry& m_g;
    const EPix& m_e;
    bool m_persp;
    double m_q, m_ref;
    double m_noise_deg; ///< expected normal noise of the smoothed depth, degrees
    int m_radius;       ///< the normals' smoothing radius
    glm::dmat3 m_n2w;
    std::vector<glm::dvec3> m_abc;
    std::vector<std::uint8_t> m_fitted; // bytes, not vector<bool>: threads write their own
    /// The camera-space mean of the pixels each plane was fitted to: the side its normal faces
    /// and its distance.
    std::vector<glm::dvec3> m_mean;
    std::vector<std::size_t> m_start;                 ///< plane i's pixels: m_list[m_start[i] …]
    std::vector<std::uint32_t> m_list;                ///< pixel indices, by plane
    std::vector<std::vector<std::uint32_t>> m_groups; ///< listed planes, one group a thread
    std::vector<std::uint8_t> m_free; ///< per pixel: of the region extract_planes works on
};

} // namespace

bool fits_planes(const Geometry& g, const Setup& st) {
    return st.quantised && !g.normal_check.imported;
}

void fit_planes(Geometry& g, const EPix& e, const Setup& st) {
    PlaneFitter fitter(g, e, st);
    std::vector<std::uint32_t> all(g.planes.size() - 1);
    std::iota(all.begin(), all.end(), 1u);
    fitter.fit(all);
    fitter.merge();
    fitter.grow();
    fitter.discover();
    fitter.merge();
    fitter.grow();
    // The smoothing bends the normals along an outline: the pixels there that lie on a plane
    // join it whatever their normal, two steps from it at most.
    fitter.grow(2);
    // The planes that lost a column are fitted again to what is left of them.
    if (const auto changed = fit_cylinders(g, e, st); !changed.empty())
        fitter.fit(changed);
    fitter.snap_orientations();
    fitter.finish();
}

} // namespace capriccio::geometry_detail
