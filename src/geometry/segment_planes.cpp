// Plane segmentation: neighbouring pixels whose normals agree (and that are not both on a
// silhouette) are connected; connected regions are found as runs per row joined by union-find;
// a region whose normals spread is curved and gets no plane; planar regions with the same world
// plane equation become one plane; planes facing the same way share an orientation.
#include "capriccio/core/parallel_for.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include <glm/geometric.hpp>

namespace capriccio::geometry_detail {
namespace {

struct Run {
    int x0 = 0, x1 = 0;
    glm::dvec3 sum_n{0.0}, sum_p{0.0};
    double sum_z = 0;
};

struct Region {
    glm::dvec3 sum_n{0.0}, sum_p{0.0};
    double sum_z = 0;
    std::size_t pixels = 0;
    Rect bounds;
    void add(const Run& r, int y) {
        sum_n += r.sum_n;
        sum_p += r.sum_p;
        sum_z += r.sum_z;
        pixels += std::size_t(r.x1 - r.x0);
        bounds = bounds.united(Rect{r.x0, y, r.x1, y + 1});
    }
    void add(const Region& o) {
        sum_n += o.sum_n;
        sum_p += o.sum_p;
        sum_z += o.sum_z;
        pixels += o.pixels;
        bounds = bounds.united(o.bounds);
    }
};

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

/// Sums over the pixels [x0, x1) of a run: normals, depths and camera x (rx·z in perspective).
struct RunSums {
    glm::dvec3 n{0.0};
    double z = 0, rx = 0;
};

/// In four interleaved partial sums, added up at the end: one sum is a chain of dependent
/// additions, four pixels' worth of time each.
template <bool Persp>
RunSums run_sums(const glm::vec3* n, const float* d, const double* rx, int x0, int x1) noexcept {
    double nx[4] = {}, ny[4] = {}, nz[4] = {}, z[4] = {}, px[4] = {};
    int x = x0;
    for (; x + 4 <= x1; x += 4)
        for (int k = 0; k < 4; ++k) {
            const double zk = d[x + k];
            nx[k] += double(n[x + k].x);
            ny[k] += double(n[x + k].y);
            nz[k] += double(n[x + k].z);
            z[k] += zk;
            px[k] += Persp ? rx[x + k] * zk : rx[x + k];
        }
    for (int k = 0; x < x1; ++x, ++k) {
        const double zk = d[x];
        nx[k] += double(n[x].x);
        ny[k] += double(n[x].y);
        nz[k] += double(n[x].z);
        z[k] += zk;
        px[k] += Persp ? rx[x] * zk : rx[x];
    }
    auto total = [](const double* v) { return (v[0] + v[1]) + (v[2] + v[3]); };
    return {{total(nx), total(ny), total(nz)}, total(z), total(px)};
}

/// link[x] = whether pixel x of run a and pixel x of run b are connected: both flat, not both
/// on a silhouette, normals within the merge angle. For the vertical links b is the next row,
/// for the horizontal ones it is the same row one pixel on. Comparisons of the bits joined by &
/// (float comparisons and short-circuit tests keep the loop from vectorising); cos_merge is
/// positive, so a negative cosine's bits (a negative integer) fall below its bits too.
void link_row(const glm::vec3* na, const glm::vec3* nb, const std::uint8_t* sil_a,
              const std::uint8_t* sil_b, const std::uint8_t* flat_a, const std::uint8_t* flat_b,
              float cos_merge, int count, std::uint8_t* __restrict link) noexcept {
    const std::int32_t merge_limit = std::bit_cast<std::int32_t>(cos_merge);
    static_assert(kEdgeThreshold == 128); // the top bit of the byte
    for (int x = 0; x < count; ++x) {
        const float c = na[x].x * nb[x].x + na[x].y * nb[x].y + na[x].z * nb[x].z;
        const int both_silhouette = (sil_a[x] >> 7) & (sil_b[x] >> 7);
        link[x] = std::uint8_t(flat_a[x] & flat_b[x] & (both_silhouette ^ 1) &
                               int(std::bit_cast<std::int32_t>(c) >= merge_limit));
    }
}

double rad(double deg) {
    return deg * M_PI / 180.0;
}

} // namespace

std::vector<std::uint32_t> number_planes(Geometry& g, std::vector<GeometryPlane> planes) {
    std::vector<std::uint32_t> by_size(planes.size());
    std::iota(by_size.begin(), by_size.end(), 0u);
    std::stable_sort(by_size.begin(), by_size.end(), [&](std::uint32_t a, std::uint32_t b) {
        return planes[a].pixels > planes[b].pixels;
    });
    const double cos_orient = std::cos(rad(kOrientationToleranceDeg));
    std::vector<std::uint32_t> id_of(planes.size());
    g.planes.assign(1, GeometryPlane{});
    g.orientations.assign(1, GeometryOrientation{});
    for (std::uint32_t i : by_size) {
        GeometryPlane p = planes[i];
        p.orientation = 0;
        std::size_t o = 1;
        while (o < g.orientations.size() &&
               glm::dot(g.orientations[o].normal, p.normal) < cos_orient)
            ++o;
        if (o == g.orientations.size() && o <= 0xffff)
            g.orientations.push_back({p.normal, 0, 0});
        if (o < g.orientations.size()) {
            g.orientations[o].pixels += p.pixels;
            g.orientations[o].planes += 1;
            p.orientation = std::uint16_t(o);
        }
        id_of[i] = std::uint32_t(g.planes.size());
        g.planes.push_back(p);
    }
    return id_of;
}

void segment_planes(Geometry& g, const EPix& e, const Setup& st) {
    const int w = g.width(), h = g.height();
    const int threads = g.options.threads;
    const double noise = st.noise_deg;
    const float cos_merge = float(std::cos(rad(0.5 + 2.0 * noise)));
    const double cos_planar = std::cos(rad(2.0 + noise));
    const double cos_plane = std::cos(rad(kPlaneAngleToleranceDeg + noise));
    // A pixel whose normal turns by more than this per pixel is on a curved surface.
    const float curve_per_px = float(std::tan(rad(0.1 + noise)));
    const float footprint_scale = 2.0f / (st.fx + st.fy);
    const auto& c2w = g.camera.camera_to_world();
    const auto& k = g.camera.intrinsics();

    // The camera ray's x per column, as camera_point computes it.
    std::vector<double> rx_of(static_cast<std::size_t>(w));
    for (int x = 0; x < w; ++x)
        rx_of[std::size_t(x)] = (x + 0.5 - k.cx) / k.fx;

    // Runs per row and the vertical connections, in parallel.
    std::vector<std::vector<Run>> runs(static_cast<std::size_t>(h));
    // Reused between calls: a fresh buffer of the image's size costs page faults.
    // (A local reference, so that the workers of parallel_for see this thread's buffer.)
    static thread_local std::vector<std::uint8_t> down_storage;
    std::vector<std::uint8_t>& down = down_storage;
    down.resize(std::size_t(w) * std::size_t(h)); // rows 0 … h − 2 are all written below
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            std::vector<std::uint8_t> flat(static_cast<std::size_t>(w)),
                flat_next(static_cast<std::size_t>(w)), right(static_cast<std::size_t>(w), 0);
            auto flat_of = [&](int y, std::vector<std::uint8_t>& out) {
                const glm::vec3* n = g.normal.row(y).data();
                const float* kappa = g.curvature.row(y).data();
                const float* d = e.depth.row(y).data();
                // Comparisons of the bits (integers order non-negative floats alike) joined by
                // &: float comparisons and short-circuit tests keep the loop from vectorising.
                // The background's 0 · inf curvature is NaN, whose bits exceed any limit's.
                const bool persp = st.perspective;
                const std::int32_t half = std::bit_cast<std::int32_t>(0.5f);
                const std::int32_t curve_limit = std::bit_cast<std::int32_t>(curve_per_px);
                std::uint8_t* o = out.data();
                // The projection is a template parameter: a select with a multiplication in
                // one arm is a branch too.
                // (The width is a local: a byte store could, for all the compiler knows,
                // change a captured one.)
                auto flat_row = [&, w]<bool Persp>() {
                    for (int x = 0; x < w; ++x) {
                        const float fp = Persp ? d[x] * footprint_scale : footprint_scale;
                        const float n2 = n[x].x * n[x].x + n[x].y * n[x].y + n[x].z * n[x].z;
                        const float bend = std::abs(kappa[x]) * fp;
                        o[x] = std::uint8_t((std::bit_cast<std::int32_t>(n2) > half) &
                                            (std::bit_cast<std::int32_t>(bend) < curve_limit));
                    }
                };
                persp ? flat_row.template operator()<true>()
                      : flat_row.template operator()<false>();
            };
            if (y0 < y1)
                flat_of(y0, flat);
            for (int y = y0; y < y1; ++y) {
                const glm::vec3* n = g.normal.row(y).data();
                const std::uint8_t* sil = g.silhouette.row(y).data();
                const float* d = e.depth.row(y).data();
                if (y > y0)
                    flat.swap(flat_next); // flat_next holds row y, computed for row y − 1
                if (y + 1 < h) {
                    flat_of(y + 1, flat_next);
                    const glm::vec3* nn = g.normal.row(y + 1).data();
                    const std::uint8_t* sn = g.silhouette.row(y + 1).data();
                    std::uint8_t* dr = down.data() + std::size_t(y) * std::size_t(w);
                    link_row(n, nn, sil, sn, flat.data(), flat_next.data(), cos_merge, w, dr);
                }
                // Whether each pixel joins its right neighbour (right[w − 1] is never read).
                link_row(n, n + 1, sil, sil + 1, flat.data(), flat.data() + 1, cos_merge, w - 1,
                         right.data());
                auto& row_runs = runs[std::size_t(y)];
                const double ry = -(y + 0.5 - k.cy) / k.fy;
                for (int x = 0; x < w;) {
                    if (!flat[std::size_t(x)]) {
                        ++x;
                        continue;
                    }
                    Run r;
                    r.x0 = x;
                    while (x + 1 < w && right[std::size_t(x)])
                        ++x;
                    r.x1 = ++x;
                    // The camera points' sum, moved to the world once per run (the transform
                    // is affine): Σ rx·z (rx in orthographic) and Σ z; ry is the row's.
                    const RunSums t = st.perspective
                                          ? run_sums<true>(n, d, rx_of.data(), r.x0, r.x1)
                                          : run_sums<false>(n, d, rx_of.data(), r.x0, r.x1);
                    r.sum_n = t.n;
                    r.sum_z = t.z;
                    const double count = double(r.x1 - r.x0);
                    const glm::dvec3 pc(t.rx, ry * (st.perspective ? r.sum_z : count), r.sum_z);
                    r.sum_p = glm::dvec3(c2w * glm::dvec4(pc, count));
                    row_runs.push_back(r);
                }
            }
        },
        threads);

    // Union-find over runs; the root of a region is its first run in raster order.
    std::vector<std::uint32_t> first(std::size_t(h) + 1, 0);
    for (int y = 0; y < h; ++y)
        first[std::size_t(y) + 1] =
            first[std::size_t(y)] + std::uint32_t(runs[std::size_t(y)].size());
    const std::uint32_t run_count = first[std::size_t(h)];
    std::vector<std::uint32_t> parent(run_count);
    std::iota(parent.begin(), parent.end(), 0u);
    for (int y = 0; y + 1 < h; ++y) {
        const auto& a = runs[std::size_t(y)];
        const auto& b = runs[std::size_t(y) + 1];
        const std::uint8_t* dr = down.data() + std::size_t(y) * std::size_t(w);
        std::size_t i = 0, j = 0;
        while (i < a.size() && j < b.size()) {
            const int lo = std::max(a[i].x0, b[j].x0), hi = std::min(a[i].x1, b[j].x1);
            bool linked = false;
            for (int x = lo; x < hi && !linked; ++x)
                linked = dr[x] != 0;
            if (linked) {
                std::uint32_t ra = find(parent, first[std::size_t(y)] + std::uint32_t(i));
                std::uint32_t rb = find(parent, first[std::size_t(y) + 1] + std::uint32_t(j));
                if (ra != rb)
                    parent[std::max(ra, rb)] = std::min(ra, rb);
            }
            if (a[i].x1 <= b[j].x1)
                ++i;
            else
                ++j;
        }
    }
    std::vector<std::uint32_t> region_of(run_count);
    std::vector<Region> regions;
    for (int y = 0; y < h; ++y)
        for (std::size_t i = 0; i < runs[std::size_t(y)].size(); ++i) {
            const std::uint32_t r = first[std::size_t(y)] + std::uint32_t(i);
            const std::uint32_t root = find(parent, r);
            if (root == r) {
                region_of[r] = std::uint32_t(regions.size());
                regions.emplace_back();
            } else {
                region_of[r] = region_of[root];
            }
            regions[region_of[r]].add(runs[std::size_t(y)][i], y);
        }

    // Planar regions, largest first, become planes or join the plane they lie in.
    std::vector<std::uint32_t> order;
    for (std::uint32_t i = 0; i < regions.size(); ++i) {
        const Region& r = regions[i];
        if (glm::length(r.sum_n) >= cos_planar * double(r.pixels))
            order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return regions[a].pixels > regions[b].pixels;
    });
    struct Seed {
        glm::dvec3 normal;
        double distance;
        Region total;
    };
    std::vector<Seed> seeds;
    std::vector<std::uint32_t> seed_of_region(regions.size(), 0); // 0 = none, else seed + 1
    for (std::uint32_t i : order) {
        const Region& r = regions[i];
        const glm::dvec3 m = glm::normalize(r.sum_n);
        const double n = double(r.pixels);
        const double dist = glm::dot(m, r.sum_p) / n;
        const double z = r.sum_z / n;
        const double footprint = (st.perspective ? z : 1.0) * footprint_scale;
        const double tol = footprint + 3.0 * g.options.depth_quantum;
        std::uint32_t found = 0;
        for (std::size_t s = 0; s < seeds.size() && found == 0; ++s)
            if (glm::dot(m, seeds[s].normal) >= cos_plane &&
                std::abs(dist - seeds[s].distance) <= tol)
                found = std::uint32_t(s + 1);
        if (found == 0 && r.pixels >= kMinPlanePixels) {
            seeds.push_back({m, dist, {}});
            found = std::uint32_t(seeds.size());
        }
        if (found != 0) {
            seeds[found - 1].total.add(r);
            seed_of_region[i] = found;
        }
    }

    std::vector<GeometryPlane> found_planes(seeds.size());
    for (std::size_t s = 0; s < seeds.size(); ++s) {
        const Region& t = seeds[s].total;
        GeometryPlane& p = found_planes[s];
        p.normal = glm::normalize(t.sum_n);
        p.distance = glm::dot(p.normal, t.sum_p) / double(t.pixels);
        p.pixels = t.pixels;
        p.bounds = t.bounds;
    }
    const std::vector<std::uint32_t> plane_of_seed = number_planes(g, std::move(found_planes));

    // Per-pixel ids, in parallel.
    std::vector<std::uint32_t> plane_of_region(regions.size(), 0);
    for (std::size_t i = 0; i < regions.size(); ++i)
        plane_of_region[i] = seed_of_region[i] ? plane_of_seed[seed_of_region[i] - 1] : 0;
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                auto ids = g.plane_id.row(y);
                auto orient = g.orientation_id.row(y);
                std::fill(ids.begin(), ids.end(), 0u);
                std::fill(orient.begin(), orient.end(), std::uint16_t(0));
                const auto& row_runs = runs[std::size_t(y)];
                for (std::size_t i = 0; i < row_runs.size(); ++i) {
                    const std::uint32_t p =
                        plane_of_region[region_of[first[std::size_t(y)] + std::uint32_t(i)]];
                    const std::uint16_t o = g.planes[p].orientation;
                    for (int x = row_runs[i].x0; x < row_runs[i].x1; ++x) {
                        ids[std::size_t(x)] = p;
                        orient[std::size_t(x)] = o;
                    }
                }
            }
        },
        threads);
}

} // namespace capriccio::geometry_detail
