// Round columns of quantised depth. Where the depth is a staircase of a few levels, the plane
// fitting finds a column as two or three planar facets side by side (each off the column's
// normals by up to half its angle), or, a level or two deep, as part of the plane of what it
// stands under. Two passes find its cylinder:
// - strips: narrow runs between two silhouettes with farther surfaces beyond, stacked over
//   rows; each strip whose pixels lie on one cylinder along it;
// - facet pairs: two neighbouring facets give the axis (along both) and, with their
//   neighbours facing across it, the circle; it is grown over the connected pixels on it and
//   takes the facets it explains.
// A cylinder's pixels get its normals and no plane (a curved surface has none). Circles are
// fitted to the depth along the pixels' rays (Gauss-Newton from Kasa's algebraic fit).
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace capriccio::geometry_detail {
namespace {

/// A cylinder in camera space: the line through `centre` along unit `axis`, and its radius.
struct Cylinder {
    glm::dvec3 axis{0.0}, centre{0.0};
    double radius = 0;
};

/// Strips of a column inside a plane: runs of this many pixels at most, over this many rows.
constexpr int kMaxStripWidth = 64;
constexpr std::size_t kMinStripRows = 8;
/// Beyond a column's outline (this many silhouette pixels at most) the surface is farther by
/// this share of its depth (and 4 quanta) at least.
constexpr int kMaxOutline = 3;
constexpr float kFartherShare = 0.05f;
/// Facet pairs tried at most, largest first: each costs a fit, and noise can make many.
constexpr std::size_t kMaxPairs = 1024;
/// The circle is fitted to this many of its pixels at most.
constexpr std::size_t kFitSamples = 8192;
/// A facet takes part in a cylinder when this share of its pixels lies on it.
constexpr double kFacetShare = 0.8;
/// A cylinder's pixels turn this far around its axis at least: a larger radius over a narrow
/// arc is a plane, or planes meeting at a shallow crease.
constexpr double kMinArcDeg = 60.0;
/// Facets of a column are this far apart in angle at least, and at most.
constexpr double kMinFacetAngleDeg = 10.0, kMaxFacetAngleDeg = 80.0;

class CylinderFitter : PixelGrid {
public:
    CylinderFitter(Geometry& g, const EPix& e, const Setup& st)
        : PixelGrid(g.camera, st.perspective), m_g(g), m_e(e), m_persp(st.perspective),
          m_q(g.options.depth_quantum), m_n2w(st.normal_to_world),
          m_w2n(glm::inverse(glm::dmat3(st.normal_to_world))) {
        label_facets();
        m_changed.assign(g.planes.size(), 0);
    }

    /// Tries the neighbouring facet pairs, largest first; each facet joins one cylinder at most.
    void try_facet_pairs() {
        std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs(m_border.begin(),
                                                                   m_border.end());
        auto pair_size = [&](std::uint64_t key) {
            return m_size[key >> 32] + m_size[key & 0xffffffffu];
        };
        std::sort(pairs.begin(), pairs.end(), [&](const auto& a, const auto& b) {
            return pair_size(a.first) != pair_size(b.first)
                       ? pair_size(a.first) > pair_size(b.first)
                       : a.first < b.first;
        });
        const double cos_min = std::cos(kMinFacetAngleDeg * M_PI / 180.0);
        const double cos_max = std::cos(kMaxFacetAngleDeg * M_PI / 180.0);
        std::size_t tried = 0;
        for (const auto& [key, border] : pairs) {
            const std::uint32_t a = std::uint32_t(key >> 32), b = std::uint32_t(key & 0xffffffffu);
            if (m_used[a] || m_used[b] || border < 4 || m_size[a] < kMinPlanePixels ||
                m_size[b] < kMinPlanePixels)
                continue;
            if (++tried > kMaxPairs)
                break;
            const glm::dvec3 na = m_normal[a], nb = m_normal[b];
            const double c = std::abs(glm::dot(na, nb));
            if (c > cos_min || c < cos_max)
                continue;
            try_pair(a, b, glm::normalize(glm::cross(na, nb)));
        }
    }

    /// Columns inside a plane (where the depth is a level or two deep, the plane fitting
    /// joins a column to what it stands under): each long strip of narrow runs between two
    /// silhouettes with farther surfaces beyond whose pixels lie on one cylinder along it.
    void try_strips() {
        std::vector<Run> runs;
        const auto strips = collect_strips(runs);
        std::vector<std::uint32_t> order;
        for (const auto& [id, list] : strips)
            order.push_back(id);
        std::sort(order.begin(), order.end());
        for (const std::uint32_t id : order)
            try_strip(strips.at(id));
    }

    /// The planes that lost pixels to cylinders, in order.
    std::vector<std::uint32_t> changed_planes() const {
        std::vector<std::uint32_t> changed;
        for (std::uint32_t i = 0; i < m_changed.size(); ++i)
            if (m_changed[i])
                changed.push_back(i);
        return changed;
    }

private:
    struct Run {
        int y, x0, x1; // pixels x0 … x1 − 1
        std::uint32_t strip;
    };

    /// The runs (into `runs`) of surface pixels off silhouettes between two silhouettes
    /// beyond which the surface is farther (or the sky), 4 to kMaxStripWidth pixels wide,
    /// joined over rows where they overlap at a like depth: strip id to its runs, top down.
    std::unordered_map<std::uint32_t, std::vector<const Run*>>
    collect_strips(std::vector<Run>& runs) const {
        const float jump = float(4.0 * m_q);
        std::vector<Run> previous, current;
        std::vector<std::uint32_t> parent;
        auto find = [&](std::uint32_t i) {
            while (parent[i] != i)
                i = parent[i] = parent[parent[i]];
            return i;
        };
        const auto depth = m_e.depth.pixels();
        for (int y = 0; y < m_h; ++y) {
            current.clear();
            std::size_t above = 0; // the first run above that may overlap the next run
            for (int x = 0; x < m_w;) {
                // A run: surface pixels off silhouettes, between two silhouettes beyond which
                // the surface is farther (or the sky).
                auto inside = [&](int qx) {
                    const std::uint32_t p = index(qx, y);
                    return m_g.normal.pixels()[p] != glm::vec3(0.0f) && !m_done[p] && !edge(p);
                };
                if (!inside(x)) {
                    ++x;
                    continue;
                }
                int x1 = x + 1;
                while (x1 < m_w && inside(x1))
                    ++x1;
                const float middle = depth[index((x + x1) / 2, y)];
                // How much farther counts, and how near two rows' runs are to join (orthographic
                // depth may be negative).
                const float margin = std::abs(middle) * kFartherShare + jump;
                // The first pixel past the silhouette band from `from` in direction `step`.
                auto farther = [&](int from, int step) {
                    int qx = from;
                    for (int k = 0; k < kMaxOutline && qx >= 0 && qx < m_w && !inside(qx); ++k)
                        qx += step;
                    if (qx < 0 || qx >= m_w || m_g.normal.pixels()[index(qx, y)] == glm::vec3(0.0f))
                        return true;
                    return depth[index(qx, y)] > middle + margin;
                };
                if (x1 - x >= 4 && x1 - x <= kMaxStripWidth && farther(x - 1, -1) &&
                    farther(x1, 1)) {
                    Run r{y, x, x1, std::uint32_t(parent.size())};
                    parent.push_back(r.strip);
                    // The runs above are in x order, as this row's are found: one walk.
                    while (above < previous.size() && previous[above].x1 <= r.x0)
                        ++above;
                    for (std::size_t k = above; k < previous.size() && previous[k].x0 < r.x1; ++k) {
                        const Run& up = previous[k];
                        if (std::abs(depth[index((up.x0 + up.x1) / 2, up.y)] - middle) <= margin) {
                            const std::uint32_t a = find(up.strip), b = find(r.strip);
                            parent[std::max(a, b)] = std::min(a, b);
                        }
                    }
                    current.push_back(r);
                    runs.push_back(r);
                }
                x = x1;
            }
            std::swap(previous, current);
        }
        std::unordered_map<std::uint32_t, std::vector<const Run*>> strips;
        for (const Run& r : runs)
            strips[find(r.strip)].push_back(&r);
        return strips;
    }

    /// Gives the strip's pixels on its cylinder that cylinder's normals, when the strip is
    /// long and most of its pixels lie on one along it.
    void try_strip(const std::vector<const Run*>& list) {
        std::size_t width = 0, rows = 0;
        for (std::size_t i = 0; i < list.size(); ++i) {
            width += std::size_t(list[i]->x1 - list[i]->x0);
            rows += i == 0 || list[i]->y != list[i - 1]->y; // the runs are top down
        }
        // A column's strip is long: twice as many rows as it is wide (on average) at least.
        if (rows < kMinStripRows || 2 * width > rows * list.size())
            return;
        // The axis: the line through the runs' middle points.
        std::vector<std::uint32_t> pixels;
        std::vector<glm::dvec3> middles;
        for (const Run* r : list) {
            for (int x = r->x0; x < r->x1; ++x)
                pixels.push_back(index(x, r->y));
            middles.push_back(point(index((r->x0 + r->x1) / 2, r->y)));
        }
        glm::dvec3 mean(0.0);
        for (const glm::dvec3& m : middles)
            mean += m;
        mean /= double(middles.size());
        glm::dmat3 cov(0.0);
        for (const glm::dvec3& m : middles)
            cov += glm::outerProduct(m - mean, m - mean);
        glm::dvec3 axis = middles.back() - middles.front(); // power iteration's start
        for (int i = 0; i < 32 && glm::length(axis) > 0; ++i)
            axis = glm::normalize(cov * axis);
        if (!(glm::length(axis) > 0.5))
            return;
        // Two starts for the circle: the algebraic fit, and the circle as wide as the
        // strip behind its middle (where the depth is a level or two deep, that is the
        // better one); the one more pixels lie on wins.
        auto count_on = [&](const Cylinder& c) {
            std::size_t n = 0;
            for (const std::uint32_t p : pixels)
                n += on(c, p);
            return n;
        };
        Cylinder c, wide;
        const bool algebraic = fit(pixels, axis, c);
        if (strip_circle(list, axis, wide) && refine(pixels, wide) &&
            (!algebraic || count_on(wide) > count_on(c)))
            c = wide;
        else if (!algebraic)
            return;
        const std::size_t on_it = count_on(c);
        if (double(on_it) < kFacetShare * double(pixels.size()) || arc_deg(c, pixels) < kMinArcDeg)
            return;
        std::erase_if(pixels, [&](std::uint32_t p) { return !on(c, p); });
        take(c, pixels);
    }

    glm::dvec3 point(std::uint32_t p) const noexcept {
        return camera_point(p, m_e.depth.pixels()[p]);
    }
    bool edge(std::uint32_t p) const noexcept {
        return m_g.silhouette.pixels()[p] >= kEdgeThreshold;
    }

    /// Facets: the 4-connected pieces of each plane, with their camera-space normals, sizes
    /// and the borders between them (pixel pairs across no silhouette).
    void label_facets() {
        const auto ids = m_g.plane_id.pixels();
        m_facet.assign(ids.size(), kNone);
        std::vector<std::uint32_t> queue;
        for (std::uint32_t p = 0; p < ids.size(); ++p) {
            if (ids[p] == 0 || m_facet[p] != kNone)
                continue;
            const std::uint32_t f = std::uint32_t(m_size.size());
            m_start.push_back(m_list.size());
            m_size.push_back(0);
            m_normal.push_back(glm::normalize(m_w2n * m_g.planes[ids[p]].normal));
            m_facet[p] = f;
            queue.assign(1, p);
            for (std::size_t head = 0; head < queue.size(); ++head) {
                ++m_size[f];
                m_list.push_back(queue[head]);
                const auto [x, y] = position(queue[head]);
                for_neighbours(x, y, [&](int qx, int qy) {
                    const std::uint32_t q = index(qx, qy);
                    if (ids[q] == ids[p] && m_facet[q] == kNone) {
                        m_facet[q] = f;
                        queue.push_back(q);
                    }
                });
            }
        }
        m_start.push_back(m_list.size());
        m_used.assign(m_size.size(), 0);
        m_mark.assign(ids.size(), 0);
        m_done.assign(ids.size(), 0);
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x) {
                const std::uint32_t p = index(x, y);
                auto border = [&](std::uint32_t q) {
                    const std::uint32_t a = m_facet[p], b = m_facet[q];
                    if (a == kNone || b == kNone || a == b || edge(p) || edge(q))
                        return;
                    ++m_border[(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b)];
                };
                if (x + 1 < m_w)
                    border(index(x + 1, y));
                if (y + 1 < m_h)
                    border(index(x, y + 1));
            }
        m_adjacent.assign(m_size.size(), {});
        for (const auto& [key, n] : m_border) {
            m_adjacent[key >> 32].push_back(std::uint32_t(key & 0xffffffffu));
            m_adjacent[key & 0xffffffffu].push_back(std::uint32_t(key >> 32));
        }
        for (auto& list : m_adjacent)
            std::sort(list.begin(), list.end());
    }

    /// The circle across `axis` that the points of `pixels` lie nearest (Kåsa's algebraic fit,
    /// about their mean); false when they do not fix one.
    bool fit_circle(const std::vector<std::uint32_t>& pixels, const glm::dvec3& axis,
                    Cylinder& out) const {
        if (pixels.size() < 3)
            return false;
        const glm::dvec3 e1 = glm::normalize(
            glm::cross(axis, std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
        const glm::dvec3 e2 = glm::cross(axis, e1);
        glm::dvec3 mean(0.0);
        for (const std::uint32_t p : pixels)
            mean += point(p);
        mean /= double(pixels.size());
        glm::dmat3 ata(0.0);
        glm::dvec3 atb(0.0);
        for (const std::uint32_t p : pixels) {
            const glm::dvec3 d = point(p) - mean;
            const glm::dvec3 row(glm::dot(d, e1), glm::dot(d, e2), 1.0);
            const double rr = row.x * row.x + row.y * row.y;
            ata += glm::outerProduct(row, row);
            atb -= rr * row;
        }
        if (!(std::abs(glm::determinant(ata)) > 1e-12 * ata[0][0] * ata[1][1] * ata[2][2]))
            return false;
        const glm::dvec3 def = glm::inverse(ata) * atb;
        const double cu = -0.5 * def.x, cv = -0.5 * def.y;
        const double r2 = cu * cu + cv * cv - def.z;
        if (!(r2 > 0) || !std::isfinite(r2))
            return false;
        out.axis = axis;
        out.centre = mean + cu * e1 + cv * e2;
        out.radius = std::sqrt(r2);
        return true;
    }

    /// Refines `c`'s circle (its axis kept) to the least squares of the depth errors along
    /// the pixels' rays, by Gauss-Newton from its algebraic fit; the pixels whose ray misses
    /// it, or whose error is over a quantum once it is near, are left out.
    bool refine_circle(const std::vector<std::uint32_t>& pixels, Cylinder& c) const {
        const glm::dvec3 e1 = glm::normalize(glm::cross(
            c.axis, std::abs(c.axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
        const glm::dvec3 e2 = glm::cross(c.axis, e1);
        auto moved = [&](const glm::dvec3& step) {
            Cylinder m = c;
            m.centre += step.x * e1 + step.y * e2;
            m.radius += step.z;
            return m;
        };
        const double h = 1e-4 * std::max(c.radius, 1e-3);
        for (int iteration = 0; iteration < 8; ++iteration) {
            const double limit = iteration < 2 ? std::numeric_limits<double>::infinity() : m_q;
            glm::dmat3 jtj(0.0);
            glm::dvec3 jtr(0.0);
            const Cylinder cu = moved({h, 0, 0}), cv = moved({0, h, 0}), cr = moved({0, 0, h});
            for (const std::uint32_t p : pixels) {
                const double z = m_e.depth.pixels()[p];
                const double t = depth_on(c, p);
                const glm::dvec3 j((depth_on(cu, p) - t) / h, (depth_on(cv, p) - t) / h,
                                   (depth_on(cr, p) - t) / h);
                const double r = z - t;
                if (!std::isfinite(r) || !std::isfinite(j.x + j.y + j.z) || !(std::abs(r) <= limit))
                    continue;
                jtj += glm::outerProduct(j, j);
                jtr += r * j;
            }
            if (!(std::abs(glm::determinant(jtj)) > 0))
                return c.radius > 0;
            const glm::dvec3 step = glm::inverse(jtj) * jtr;
            if (!std::isfinite(step.x + step.y + step.z))
                return c.radius > 0;
            c = moved(step);
            if (!(c.radius > 0))
                return false;
        }
        return true;
    }

    /// The depth at which pixel p's ray meets the near side of `c`; NaN when it misses.
    double depth_on(const Cylinder& c, std::uint32_t p) const noexcept {
        const auto [o, d] = ray(p);
        auto across = [&](const glm::dvec3& v) { return v - glm::dot(v, c.axis) * c.axis; };
        const glm::dvec3 oc = across(o - c.centre), dc = across(d);
        const double a = glm::dot(dc, dc), b = 2.0 * glm::dot(oc, dc),
                     k = glm::dot(oc, oc) - c.radius * c.radius;
        const double disc = b * b - 4.0 * a * k;
        if (!(disc >= 0) || !(a > 0))
            return std::numeric_limits<double>::quiet_NaN();
        return (-b - std::sqrt(disc)) / (2.0 * a);
    }
    /// Whether pixel p's depth lies on `c`: within the quantisation, or a hundredth of its
    /// radius (a column modelled with flat facets is that far from its cylinder).
    bool on(const Cylinder& c, std::uint32_t p) const noexcept {
        return std::abs(depth_on(c, p) - double(m_e.depth.pixels()[p])) <=
               std::max(0.75 * m_q, 0.01 * c.radius);
    }

    /// The pixels on `c` connected (across no silhouette) to those of `seed` on it, less the
    /// facets (or pieces of used facets) of which under kFacetShare lie on it; the facets it
    /// takes in `taken`.
    std::vector<std::uint32_t> grow(const Cylinder& c, const std::vector<std::uint32_t>& seed,
                                    std::vector<std::uint32_t>& taken) {
        std::vector<std::uint32_t> out;
        for (const std::uint32_t p : seed)
            if (!m_mark[p] && !m_done[p] && on(c, p)) {
                m_mark[p] = 1;
                out.push_back(p);
            }
        for (std::size_t head = 0; head < out.size(); ++head) {
            const auto [x, y] = position(out[head]);
            for_neighbours(x, y, [&](int qx, int qy) {
                const std::uint32_t q = index(qx, qy);
                if (m_mark[q] || m_done[q] || edge(q) ||
                    m_g.normal.pixels()[q] == glm::vec3(0.0f) ||
                    (m_facet[q] != kNone && m_used[m_facet[q]]) || !on(c, q))
                    return;
                m_mark[q] = 1;
                out.push_back(q);
            });
        }
        std::unordered_map<std::uint32_t, std::size_t> count;
        for (const std::uint32_t p : out) {
            m_mark[p] = 0;
            if (m_facet[p] != kNone)
                ++count[m_facet[p]];
        }
        taken.clear();
        for (const auto& [f, n] : count)
            if (double(n) >= kFacetShare * double(m_size[f]))
                taken.push_back(f);
        std::sort(taken.begin(), taken.end());
        std::erase_if(out, [&](std::uint32_t p) {
            return m_facet[p] != kNone &&
                   !std::binary_search(taken.begin(), taken.end(), m_facet[p]);
        });
        return out;
    }

    /// The facets of a column seen from the pair (a, b): the two, and their neighbours that
    /// face across the same axis (within 5°) and turn from both by kMinFacetAngleDeg at least
    /// (the facet on the pair's other side).
    std::vector<std::uint32_t> seed_facets(std::uint32_t a, std::uint32_t b,
                                           const glm::dvec3& axis) const {
        const double sin_axis = std::sin(5.0 * M_PI / 180.0);
        const double cos_min = std::cos(kMinFacetAngleDeg * M_PI / 180.0);
        std::vector<std::uint32_t> facets{a, b};
        for (const std::uint32_t ab : {a, b})
            for (const std::uint32_t f : m_adjacent[ab]) {
                const glm::dvec3 n = m_normal[f];
                if (f != a && f != b && !m_used[f] && std::abs(glm::dot(n, axis)) < sin_axis &&
                    std::abs(glm::dot(n, m_normal[a])) < cos_min &&
                    std::abs(glm::dot(n, m_normal[b])) < cos_min &&
                    std::find(facets.begin(), facets.end(), f) == facets.end())
                    facets.push_back(f);
            }
        return facets;
    }

    /// The angle around c's axis that the points where the pixels' rays meet it span,
    /// degrees (the rays that miss it left out).
    double arc_deg(const Cylinder& c, const std::vector<std::uint32_t>& pixels) const {
        std::vector<glm::dvec3> across;
        glm::dvec3 mid(0.0);
        for (const std::uint32_t p : pixels) {
            const auto [o, d] = ray(p);
            const double t = depth_on(c, p);
            if (!std::isfinite(t))
                continue;
            const glm::dvec3 v = o + t * d - c.centre;
            across.push_back(v - glm::dot(v, c.axis) * c.axis);
            mid += glm::normalize(across.back());
        }
        if (!(glm::length(mid) > 0))
            return 0.0;
        const glm::dvec3 u = glm::normalize(mid), v = glm::cross(c.axis, u);
        double lo = 0, hi = 0;
        for (const glm::dvec3& w : across) {
            const double angle = std::atan2(glm::dot(w, v), glm::dot(w, u));
            lo = std::min(lo, angle);
            hi = std::max(hi, angle);
        }
        return (hi - lo) * 180.0 / M_PI;
    }

    /// At most kFitSamples of `pixels`, evenly spread.
    static std::vector<std::uint32_t> sample_of(const std::vector<std::uint32_t>& pixels) {
        std::vector<std::uint32_t> sample;
        const std::size_t step = pixels.size() / kFitSamples + 1;
        for (std::size_t i = 0; i < pixels.size(); i += step)
            sample.push_back(pixels[i]);
        return sample;
    }
    /// The circle of the pixels (a sample of them), fitted and refined.
    bool fit(const std::vector<std::uint32_t>& pixels, const glm::dvec3& axis, Cylinder& c) const {
        const std::vector<std::uint32_t> sample = sample_of(pixels);
        return fit_circle(sample, axis, c) && refine_circle(sample, c);
    }
    bool refine(const std::vector<std::uint32_t>& pixels, Cylinder& c) const {
        return refine_circle(sample_of(pixels), c);
    }

    void try_pair(std::uint32_t a, std::uint32_t b, const glm::dvec3& axis) {
        // The seed: an even sample of the facets' pixels (kFitSamples), so that a pair with a
        // large plane costs no more than a column's.
        const std::vector<std::uint32_t> facets = seed_facets(a, b, axis);
        std::size_t total = 0;
        for (const std::uint32_t f : facets)
            total += m_size[f];
        const std::size_t step = total / kFitSamples + 1;
        std::vector<std::uint32_t> seed;
        for (const std::uint32_t f : facets)
            for (std::size_t i = m_start[f]; i < m_start[f + 1]; i += step)
                seed.push_back(m_list[i]);
        Cylinder c;
        // A seed whose fit turns little around its axis is a plane's (or planes'), and is not
        // grown. (The seed's facets may be a third of the cylinder's arc.)
        if (!fit(seed, axis, c) || arc_deg(c, seed) < kMinArcDeg / 3)
            return;
        std::vector<std::uint32_t> taken;
        std::vector<std::uint32_t> pixels = grow(c, seed, taken);
        // Fitted again to all it took, and grown again from them.
        if (!fit(pixels, axis, c))
            return;
        pixels = grow(c, pixels, taken);
        if (taken.size() < 2 || !std::binary_search(taken.begin(), taken.end(), a) ||
            !std::binary_search(taken.begin(), taken.end(), b) ||
            pixels.size() < 4 * kMinPlanePixels || arc_deg(c, pixels) < kMinArcDeg)
            return;
        for (const std::uint32_t f : taken)
            m_used[f] = 1;
        take(c, pixels);
    }

    /// Gives `pixels` the normals of `c` and no plane.
    void take(const Cylinder& c, const std::vector<std::uint32_t>& pixels) {
        for (const std::uint32_t p : pixels) {
            const auto [o, d] = ray(p);
            const glm::dvec3 on_surface = o + depth_on(c, p) * d;
            const glm::dvec3 v = on_surface - c.centre;
            glm::dvec3 n = glm::normalize(v - glm::dot(v, c.axis) * c.axis);
            if (glm::dot(n, m_persp ? on_surface : glm::dvec3(0, 0, 1)) > 0)
                n = -n; // facing the camera
            m_g.normal.pixels()[p] = glm::vec3(glm::normalize(glm::dmat3(m_n2w) * n));
            if (const std::uint32_t id = m_g.plane_id.pixels()[p]; id != 0)
                m_changed[id] = 1;
            m_g.plane_id.pixels()[p] = 0;
            m_done[p] = 1;
        }
    }

    /// The circle across `axis` as wide as the runs, its front at their middles.
    bool strip_circle(const std::vector<const Run*>& runs, const glm::dvec3& axis,
                      Cylinder& c) const {
        const Intrinsics k = m_g.camera.intrinsics();
        double radius = 0;
        glm::dvec3 centre(0.0);
        for (const Run* r : runs) {
            const std::uint32_t middle = index((r->x0 + r->x1) / 2, r->y);
            const auto [o, d] = ray(middle);
            const double z = m_e.depth.pixels()[middle];
            const double half = 0.5 * double(r->x1 - r->x0) * (m_persp ? z : 1.0) / k.fx;
            glm::dvec3 back = d - glm::dot(d, axis) * axis;
            if (!(glm::length(back) > 0))
                return false;
            back = glm::normalize(back);
            radius += half;
            centre += o + z * d + half * back;
        }
        c.axis = axis;
        c.radius = radius / double(runs.size());
        c.centre = centre / double(runs.size());
        return c.radius > 0 && std::isfinite(c.radius);
    }

    static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
    Geometry& m_g;
    const EPix& m_e;
    bool m_persp;
    double m_q;
    glm::mat3 m_n2w;
    glm::dmat3 m_w2n;
    std::vector<std::uint32_t> m_facet;                        ///< per pixel: its facet, or kNone
    std::vector<std::size_t> m_size;                           ///< per facet: pixels
    std::vector<glm::dvec3> m_normal;                          ///< per facet: camera-space normal
    std::vector<std::uint8_t> m_used;                          ///< per facet: taken by a cylinder
    std::unordered_map<std::uint64_t, std::uint32_t> m_border; ///< facet pair → border pixels
    std::vector<std::vector<std::uint32_t>> m_adjacent;        ///< per facet: its neighbours
    std::vector<std::size_t> m_start;    ///< facet f's pixels: m_list[m_start[f] …]
    std::vector<std::uint32_t> m_list;   ///< pixels, by facet
    std::vector<std::uint8_t> m_mark;    ///< per pixel: scratch of grow
    std::vector<std::uint8_t> m_done;    ///< per pixel: taken by a cylinder
    std::vector<std::uint8_t> m_changed; ///< per plane: it lost pixels to a cylinder
};

} // namespace

std::vector<std::uint32_t> fit_cylinders(Geometry& g, const EPix& e, const Setup& st) {
    CylinderFitter fitter(g, e, st);
    // Strips first: between silhouettes a column's cylinder is the better fixed.
    fitter.try_strips();
    fitter.try_facet_pairs();
    return fitter.changed_planes();
}

} // namespace capriccio::geometry_detail
