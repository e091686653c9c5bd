// Plane segmentation: neighbouring pixels whose normals agree (and that are not both on a
// silhouette) are connected; connected regions are found as runs per row joined by union-find;
// a region whose normals spread is curved and gets no plane; planar regions with the same world
// plane equation become one plane; planes facing the same way share an orientation.
//
// The runs are kept (SegmentationRuns) so that an update redoes only what a change reaches: a
// run's sums are those of its pieces in blocks of kBlock columns, added in order, so the pieces
// of the blocks a change does not touch are reused as they are, and the result stays that of a
// full segmentation bit for bit. The links between rows are kept too: the runs each run of a
// row is connected to in the next, and the pixels' links as bits.
#include "capriccio/core/parallel_for.h"
#include "core/simd_clones.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>
#include <vector>

#include <glm/geometric.hpp>

namespace capriccio::geometry_detail {

/// Sums over the pixels of a run or of a piece of one: normals, depths and camera x (rx·z in
/// perspective).
struct RunSums {
    glm::dvec3 n{0.0};
    double z = 0, rx = 0;
};

/// A run's pixels within one block of kBlock columns, their sums kept as floats (a few dozen
/// pixels' worth, well within a float's precision; the kept runs are a few bytes a pixel);
/// `continues`: the run goes on into the next block (whose first piece starts at this one's end).
struct RunPiece {
    std::int32_t x0 = 0;
    std::uint32_t x1 : 31 = 0, continues : 1 = 0;
    glm::vec3 n{0.0f};
    float z = 0, rx = 0;
};

inline constexpr std::uint32_t kUnlabelled = ~std::uint32_t(0);

/// A maximal run of connected flat pixels of a row, with its sums kept as floats (a row's
/// worth of pixels at most): world normals, and camera points, which lie within the depth of
/// the camera (world points may lie far from the world's origin).
struct Run {
    int x0 = 0, x1 = 0;
    /// The plane its pixels hold (kUnlabelled until its row is labelled).
    std::uint32_t plane = kUnlabelled;
    glm::vec3 sum_n{0.0f}, sum_pc{0.0f};
};

/// Runs i of a row and j of the next row are connected: some pixel of one is linked to the
/// pixel below or above it in the other.
struct RunLink {
    std::uint32_t i = 0, j = 0;
};

struct SegmentationRuns {
    std::vector<std::vector<RunPiece>> pieces; ///< per row, in x order
    std::vector<std::vector<Run>> runs;        ///< per row, in x order
    std::vector<std::vector<RunLink>> links;   ///< per row, to the next row's runs
    /// Bit x of row y (in words_per_row words a row): pixel (x, y) is linked to (x, y + 1).
    std::vector<std::uint64_t> down;
    std::size_t words_per_row = 0;

    /// The bytes the runs, pieces, links and bits take (not the vectors' spare capacity).
    std::size_t bytes() const noexcept {
        std::size_t n = down.size() * sizeof(std::uint64_t);
        for (std::size_t y = 0; y < runs.size(); ++y)
            n += pieces[y].size() * sizeof(RunPiece) + runs[y].size() * sizeof(Run) +
                 links[y].size() * sizeof(RunLink);
        return n;
    }
};

namespace {

/// Columns of a block of run pieces: an update rescans the blocks a change reaches.
constexpr int kBlock = 64;
/// The most the kept runs may take, in bytes a pixel of the image (or kKeptBytesAtLeast):
/// a noisy depth of a few pixels a run would make them larger than the image's buffers. With
/// the buffers' 23 bytes a pixel, a 3840 × 2160 geometry then holds at most 199 MB (issue 3:
/// 200); the city sample's runs take 0.86 bytes a pixel there.
constexpr std::size_t kKeptBytesPerPixel = 1;
constexpr std::size_t kKeptBytesAtLeast = std::size_t(4) << 20;

/// Sums over connected runs: world normals, camera points (z is the depth: −z in orthographic
/// and perspective alike is along the view), pixels and bounds.
struct Region {
    glm::dvec3 sum_n{0.0}, sum_pc{0.0};
    std::size_t pixels = 0;
    Rect bounds;
    /// A region of its first run in raster order, which the others follow (rows in order).
    static Region of(const Run& r, int y) {
        return {glm::dvec3(r.sum_n), glm::dvec3(r.sum_pc), std::size_t(r.x1 - r.x0),
                Rect{r.x0, y, r.x1, y + 1}};
    }
    void add_following(const Run& r, int y) {
        sum_n += glm::dvec3(r.sum_n);
        sum_pc += glm::dvec3(r.sum_pc);
        pixels += std::size_t(r.x1 - r.x0);
        bounds.x0 = std::min(bounds.x0, r.x0);
        bounds.x1 = std::max(bounds.x1, r.x1);
        bounds.y1 = y + 1;
    }
    void add(const Region& o) {
        sum_n += o.sum_n;
        sum_pc += o.sum_pc;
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
/// positive, so a negative cosine's bits (a negative integer) fall below its bits too. The
/// baseline copy stays scalar (GCC 12 finds no vector type for the normals' strided loads).
CAPRICCIO_SIMD_CLONES_NOINLINE void link_row(const glm::vec3* na, const glm::vec3* nb,
                                             const std::uint8_t* sil_a, const std::uint8_t* sil_b,
                                             const std::uint8_t* flat_a, const std::uint8_t* flat_b,
                                             float cos_merge, int count,
                                             std::uint8_t* __restrict link) noexcept {
    const std::int32_t merge_limit = std::bit_cast<std::int32_t>(cos_merge);
    static_assert(kEdgeThreshold == 128); // the top bit of the byte
    for (int x = 0; x < count; ++x) {
        const float c = na[x].x * nb[x].x + na[x].y * nb[x].y + na[x].z * nb[x].z;
        const int both_silhouette = (sil_a[x] >> 7) & (sil_b[x] >> 7);
        link[x] = std::uint8_t(flat_a[x] & flat_b[x] & (both_silhouette ^ 1) &
                               int(std::bit_cast<std::int32_t>(c) >= merge_limit));
    }
}

/// out[x] = whether pixel x of a row may lie on a plane: a surface whose normal turns by
/// little per pixel. Comparisons of the bits (integers order non-negative floats alike) joined
/// by &: float comparisons and short-circuit tests keep the loop from vectorising. The
/// background's 0 · inf curvature is NaN, whose bits exceed any limit's. The projection is a
/// template parameter: a select with a multiplication in one arm is a branch too.
template <bool Persp>
CAPRICCIO_SIMD_CLONES_NOINLINE void flat_row(const glm::vec3* n, const float* kappa, const float* d,
                                             float footprint_scale, float curve_per_px, int count,
                                             std::uint8_t* __restrict out) noexcept {
    const std::int32_t half = std::bit_cast<std::int32_t>(0.5f);
    const std::int32_t curve_limit = std::bit_cast<std::int32_t>(curve_per_px);
    for (int x = 0; x < count; ++x) {
        const float fp = Persp ? d[x] * footprint_scale : footprint_scale;
        const float n2 = n[x].x * n[x].x + n[x].y * n[x].y + n[x].z * n[x].z;
        const float bend = std::abs(kappa[x]) * fp;
        out[x] = std::uint8_t((std::bit_cast<std::int32_t>(n2) > half) &
                              (std::bit_cast<std::int32_t>(bend) < curve_limit));
    }
}

/// Stores link bytes (0 or 1) of columns [x0, x1) as bits x0 … x1 − 1 of `row` (link[x − x0]).
/// Whole words eight bytes at a time: the multiplication gathers the low bit of each byte of a
/// word into its top byte (the products' bits never overlap, so nothing carries).
void store_bits(const std::uint8_t* link, int x0, int x1, std::uint64_t* row) noexcept {
    auto store_one = [&](int x) {
        const std::uint64_t bit = std::uint64_t(1) << (x & 63);
        row[x >> 6] = (row[x >> 6] & ~bit) | (link[x - x0] ? bit : 0);
    };
    int x = x0;
    for (; x < x1 && (x & 63) != 0; ++x)
        store_one(x);
    for (; x + 64 <= x1; x += 64) {
        std::uint64_t word = 0;
        for (int k = 0; k < 8; ++k) {
            std::uint64_t bytes;
            std::memcpy(&bytes, link + (x - x0) + 8 * k, 8);
            word |= ((bytes * 0x0102040810204080ull) >> 56) << (8 * k);
        }
        row[x >> 6] = word;
    }
    for (; x < x1; ++x)
        store_one(x);
}

/// Whether any of bits lo … hi − 1 (lo < hi) of `row` is set.
bool any_bit(const std::uint64_t* row, int lo, int hi) noexcept {
    const int first = lo >> 6, last = (hi - 1) >> 6;
    const std::uint64_t head = ~std::uint64_t(0) << (lo & 63);
    const std::uint64_t tail = ~std::uint64_t(0) >> (63 - ((hi - 1) & 63));
    if (first == last)
        return (row[first] & head & tail) != 0;
    if (row[first] & head)
        return true;
    for (int i = first + 1; i < last; ++i)
        if (row[i])
            return true;
    return (row[last] & tail) != 0;
}

/// The links of row y's runs to row y + 1's: the pairs that overlap where a down bit is set.
void link_runs(const SegmentationRuns& s, int y, std::vector<RunLink>& out) {
    const auto& a = s.runs[std::size_t(y)];
    const auto& b = s.runs[std::size_t(y) + 1];
    const std::uint64_t* down = s.down.data() + std::size_t(y) * s.words_per_row;
    out.clear();
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const int lo = std::max(a[i].x0, b[j].x0), hi = std::min(a[i].x1, b[j].x1);
        if (lo < hi && any_bit(down, lo, hi))
            out.push_back({std::uint32_t(i), std::uint32_t(j)});
        if (a[i].x1 <= b[j].x1)
            ++i;
        else
            ++j;
    }
}

/// The index of the first of a row's pieces that starts at or after column x.
std::size_t first_piece_from(const std::vector<RunPiece>& pieces, int x) noexcept {
    return std::size_t(std::lower_bound(pieces.begin(), pieces.end(), x,
                                        [](const RunPiece& p, int c) { return p.x0 < c; }) -
                       pieces.begin());
}

double rad(double deg) {
    return deg * M_PI / 180.0;
}

/// What the pixels of a run outside a change hold: its new plane, another, or
/// unknown (a run made by the update: they hold those of the run they were part of).
enum class Held : std::uint8_t { Same, Other, Unknown };

/// The label stage's buffers, of the runs' and regions' counts.
struct LabelScratch {
    std::vector<std::uint32_t> first, parent, region_of, order, seed_of_region, plane_of_region,
        plane_of_run;
    std::vector<Held> held;
    std::vector<int> rows;
    std::vector<Region> regions;
    std::size_t bytes() const noexcept {
        return (first.capacity() + parent.capacity() + region_of.capacity() + order.capacity() +
                seed_of_region.capacity() + plane_of_region.capacity() + plane_of_run.capacity()) *
                   sizeof(std::uint32_t) +
               held.capacity() + rows.capacity() * sizeof(int) +
               regions.capacity() * sizeof(Region);
    }
};
/// The most the label stage's buffers keep between calls (a city at 3840 × 2160 needs 1 MB).
constexpr std::size_t kScratchBytesKept = std::size_t(16) << 20;

/// One segmentation of a geometry: its thresholds, and the stages that a full segmentation and
/// an update share.
class Segmenter {
public:
    Segmenter(Geometry& g, const EPix& e, const Setup& st)
        : m_g(g), m_e(e), m_st(st), m_w(g.width()), m_h(g.height()) {
        const double noise = st.noise_deg;
        m_cos_merge = float(std::cos(rad(0.5 + 2.0 * noise)));
        m_cos_planar = std::cos(rad(2.0 + noise));
        m_cos_plane = std::cos(rad(kPlaneAngleToleranceDeg + noise));
        m_curve_per_px = float(std::tan(rad(0.1 + noise)));
        m_footprint_scale = 2.0f / (st.fx + st.fy);
        const auto& k = g.camera.intrinsics();
        m_rx.resize(std::size_t(m_w));
        for (int x = 0; x < m_w; ++x)
            m_rx[std::size_t(x)] = (x + 0.5 - k.cx) / k.fx;
    }

    /// out[x − x0] = whether pixel (x, y) may lie on a plane (flat_row), for x in [x0, x1).
    void flat_span(int y, int x0, int x1, std::uint8_t* out) const {
        const glm::vec3* n = m_g.normal.row(y).data() + x0;
        const float* kappa = m_g.curvature.row(y).data() + x0;
        const float* d = m_e.depth.row(y).data() + x0;
        m_st.perspective
            ? flat_row<true>(n, kappa, d, m_footprint_scale, m_curve_per_px, x1 - x0, out)
            : flat_row<false>(n, kappa, d, m_footprint_scale, m_curve_per_px, x1 - x0, out);
    }

    /// The links of row y to row y + 1 over columns [x0, x1), stored as bits; `flat` and
    /// `flat_below` are the two rows' flat spans from x0, `link` room for x1 − x0 bytes.
    void store_down(SegmentationRuns& s, int y, int x0, int x1, const std::uint8_t* flat,
                    const std::uint8_t* flat_below, std::uint8_t* link) const {
        link_row(m_g.normal.row(y).data() + x0, m_g.normal.row(y + 1).data() + x0,
                 m_g.silhouette.row(y).data() + x0, m_g.silhouette.row(y + 1).data() + x0, flat,
                 flat_below, m_cos_merge, x1 - x0, link);
        store_bits(link, x0, x1, s.down.data() + std::size_t(y) * s.words_per_row);
    }

    /// Appends the pieces of row y's blocks from column b0 (a block's start) to b1 (a block's
    /// end, or the width). `flat` is the row's flat span from b0 up to column b1 (the links of
    /// the last column read the next one's); `right` room for b1 − b0 bytes.
    void scan_pieces(int y, int b0, int b1, const std::uint8_t* flat, std::uint8_t* right,
                     std::vector<RunPiece>& out) const {
        const glm::vec3* n = m_g.normal.row(y).data();
        const std::uint8_t* sil = m_g.silhouette.row(y).data();
        const float* d = m_e.depth.row(y).data();
        // Whether each pixel joins its right neighbour (never read for the image's last one).
        link_row(n + b0, n + b0 + 1, sil + b0, sil + b0 + 1, flat, flat + 1, m_cos_merge,
                 std::min(b1, m_w - 1) - b0, right);
        for (int b = b0; b < b1; b += kBlock) {
            const int end = std::min(b + kBlock, m_w);
            for (int x = b; x < end;) {
                if (!flat[x - b0]) {
                    ++x;
                    continue;
                }
                RunPiece p;
                p.x0 = x;
                while (x + 1 < end && right[x - b0])
                    ++x;
                p.continues = x + 1 == end && end < m_w && right[x - b0];
                p.x1 = std::uint32_t(++x) & 0x7fffffffu; // a width is under 2³¹
                const RunSums t = m_st.perspective
                                      ? run_sums<true>(n, d, m_rx.data(), p.x0, int(p.x1))
                                      : run_sums<false>(n, d, m_rx.data(), p.x0, int(p.x1));
                p.n = glm::vec3(t.n);
                p.z = float(t.z);
                p.rx = float(t.rx);
                out.push_back(p);
            }
        }
    }

    /// The runs of row y, its pieces joined where they continue (their sums added in order),
    /// after the pieces of its blocks [b0, b1) were scanned, given its runs before
    /// (`previous`, none for a new row): those that end by b0 are as they were (their pieces
    /// are, and so is the break after them), and so is every run from the first that starts at
    /// or past b1 where one started before. Runs of the same pixels as before keep their labels.
    void assemble_runs(int y, const std::vector<RunPiece>& pieces, int b0, int b1,
                       const std::vector<Run>& previous, std::vector<Run>& runs) const {
        runs.clear();
        std::size_t k = 0;
        for (; k < previous.size() && previous[k].x1 <= b0; ++k)
            runs.push_back(previous[k]);
        const int from = k < previous.size() ? std::min(previous[k].x0, b0) : b0;
        std::size_t i = first_piece_from(pieces, from);
        while (i < pieces.size()) {
            const int x = pieces[i].x0; // a run starts here
            while (k < previous.size() && previous[k].x0 < x)
                ++k;
            if (x >= b1 && k < previous.size() && previous[k].x0 == x) {
                runs.insert(runs.end(), previous.begin() + std::ptrdiff_t(k), previous.end());
                return;
            }
            Run r = run_from(y, pieces, i);
            if (k < previous.size() && previous[k].x0 == r.x0 && previous[k].x1 == r.x1) {
                r.plane = previous[k].plane;
            }
            runs.push_back(r);
        }
    }

    /// Joins the runs into connected regions, the planar regions into planes, and writes the
    /// ids: of every pixel, or (with `changed`, the pixels whose buffers changed) only those
    /// whose id changes.
    void label(SegmentationRuns& s, const Rect* changed);

private:
    /// The run of row y that starts with piece i, and i moved past its pieces.
    Run run_from(int y, const std::vector<RunPiece>& pieces, std::size_t& i) const {
        const auto& k = m_g.camera.intrinsics();
        const double ry = -(y + 0.5 - k.cy) / k.fy;
        Run r;
        r.x0 = pieces[i].x0;
        RunSums t{glm::dvec3(pieces[i].n), double(pieces[i].z), double(pieces[i].rx)};
        while (pieces[i].continues && i + 1 < pieces.size()) {
            ++i;
            t.n += glm::dvec3(pieces[i].n);
            t.z += double(pieces[i].z);
            t.rx += double(pieces[i].rx);
        }
        r.x1 = int(pieces[i].x1);
        ++i;
        // The camera points' sum: Σ rx·z (rx in orthographic) and Σ z; ry is the row's.
        r.sum_n = glm::vec3(t.n);
        const double count = double(r.x1 - r.x0);
        r.sum_pc = glm::vec3(glm::dvec3(t.rx, ry * (m_st.perspective ? t.z : count), t.z));
        return r;
    }

    /// The sum of a region's world points: its camera points' moved once (the transform is
    /// affine).
    glm::dvec3 world_sum(const Region& r) const {
        return glm::dvec3(m_g.camera.camera_to_world() * glm::dvec4(r.sum_pc, double(r.pixels)));
    }

    /// Writes the ids of row y's runs, inside `changed` and wherever a run's plane is another
    /// than the one its pixels hold.
    void relabel_row(int y, const std::vector<Run>& runs, const std::uint32_t* plane_of_run,
                     const Held* held, Rect changed);

    Geometry& m_g;
    const EPix& m_e;
    const Setup& m_st;
    int m_w, m_h;
    float m_cos_merge = 1, m_curve_per_px = 0, m_footprint_scale = 1;
    double m_cos_planar = 1, m_cos_plane = 1;
    std::vector<double> m_rx; ///< the camera ray's x per column, as camera_point computes it
};

void Segmenter::label(SegmentationRuns& s, const Rect* changed) {
    const int h = m_h;
    auto& runs = s.runs;
    // Reused between calls: fresh buffers of their sizes cost page faults on every update.
    static thread_local LabelScratch scratch;
    // Union-find over runs; the root of a region is its first run in raster order.
    auto& first = scratch.first;
    first.assign(std::size_t(h) + 1, 0);
    for (int y = 0; y < h; ++y)
        first[std::size_t(y) + 1] =
            first[std::size_t(y)] + std::uint32_t(runs[std::size_t(y)].size());
    const std::uint32_t run_count = first[std::size_t(h)];
    auto& parent = scratch.parent;
    parent.resize(run_count);
    std::iota(parent.begin(), parent.end(), 0u);
    for (int y = 0; y + 1 < h; ++y)
        for (const RunLink& l : s.links[std::size_t(y)]) {
            const std::uint32_t ra = find(parent, first[std::size_t(y)] + l.i);
            const std::uint32_t rb = find(parent, first[std::size_t(y) + 1] + l.j);
            if (ra != rb)
                parent[std::max(ra, rb)] = std::min(ra, rb);
        }
    auto& region_of = scratch.region_of;
    region_of.resize(run_count);
    auto& regions = scratch.regions;
    regions.clear();
    for (int y = 0; y < h; ++y)
        for (std::size_t i = 0; i < runs[std::size_t(y)].size(); ++i) {
            const std::uint32_t r = first[std::size_t(y)] + std::uint32_t(i);
            const std::uint32_t root = find(parent, r);
            const Run& run = runs[std::size_t(y)][i];
            if (root == r) {
                region_of[r] = std::uint32_t(regions.size());
                regions.push_back(Region::of(run, y));
            } else {
                region_of[r] = region_of[root];
                regions[region_of[r]].add_following(run, y);
            }
        }

    // Planar regions, largest first, become planes or join the plane they lie in.
    auto& order = scratch.order;
    order.clear();
    for (std::uint32_t i = 0; i < regions.size(); ++i) {
        const Region& r = regions[i];
        if (glm::length(r.sum_n) >= m_cos_planar * double(r.pixels))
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
    auto& seed_of_region = scratch.seed_of_region; // 0 = none, else seed + 1
    seed_of_region.assign(regions.size(), 0);
    for (std::uint32_t i : order) {
        const Region& r = regions[i];
        const glm::dvec3 m = glm::normalize(r.sum_n);
        const double n = double(r.pixels);
        const double dist = glm::dot(m, world_sum(r)) / n;
        const double z = r.sum_pc.z / n;
        const double footprint = (m_st.perspective ? z : 1.0) * m_footprint_scale;
        const double tol = footprint + 3.0 * m_g.options.depth_quantum;
        std::uint32_t found = 0;
        for (std::size_t k = 0; k < seeds.size() && found == 0; ++k)
            if (glm::dot(m, seeds[k].normal) >= m_cos_plane &&
                std::abs(dist - seeds[k].distance) <= tol)
                found = std::uint32_t(k + 1);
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
    for (std::size_t k = 0; k < seeds.size(); ++k) {
        const Region& t = seeds[k].total;
        GeometryPlane& p = found_planes[k];
        p.normal = glm::normalize(t.sum_n);
        p.distance = glm::dot(p.normal, world_sum(t)) / double(t.pixels);
        p.pixels = t.pixels;
        p.bounds = t.bounds;
    }
    const std::vector<std::uint32_t> plane_of_seed = number_planes(m_g, std::move(found_planes));

    // Per-pixel ids: of the changed rows, and of the rows where a run's plane is another than
    // its pixels hold (every row when the numbering moved).
    auto& plane_of_region = scratch.plane_of_region;
    plane_of_region.resize(regions.size());
    for (std::size_t i = 0; i < regions.size(); ++i)
        plane_of_region[i] = seed_of_region[i] ? plane_of_seed[seed_of_region[i] - 1] : 0;
    auto& plane_of_run = scratch.plane_of_run;
    plane_of_run.resize(run_count);
    auto& held = scratch.held;
    held.resize(run_count);
    auto& rows = scratch.rows;
    rows.clear();
    const Rect all = Rect::of_size(m_w, m_h);
    const Rect c = changed ? *changed : all;
    for (int y = 0; y < h; ++y) {
        bool differs = y >= c.y0 && y < c.y1;
        for (std::size_t i = 0; i < runs[std::size_t(y)].size(); ++i) {
            Run& run = runs[std::size_t(y)][i];
            const std::uint32_t r = first[std::size_t(y)] + std::uint32_t(i);
            const std::uint32_t plane = plane_of_region[region_of[r]];
            const bool same = plane == run.plane;
            differs |= !same;
            held[r] = run.plane == kUnlabelled ? Held::Unknown : same ? Held::Same : Held::Other;
            plane_of_run[r] = plane;
            run.plane = plane;
        }
        if (differs)
            rows.push_back(y);
    }
    parallel_for(
        0, int(rows.size()),
        [&](int i0, int i1) {
            for (int i = i0; i < i1; ++i) {
                const int y = rows[std::size_t(i)];
                const std::size_t f = first[std::size_t(y)];
                relabel_row(y, runs[std::size_t(y)], plane_of_run.data() + f, held.data() + f, c);
            }
        },
        m_g.options.threads, 64);
    if (scratch.bytes() > kScratchBytesKept) // a noisy image's: not kept for the next
        scratch = LabelScratch{};
}

void Segmenter::relabel_row(int y, const std::vector<Run>& runs, const std::uint32_t* plane_of_run,
                            const Held* held, Rect changed) {
    std::uint32_t* ids = m_g.plane_id.row(y).data();
    // Inside the change every pixel is written; outside it only flat pixels have ids, and the
    // part of a run on either side of the change was one run before (the links there are as
    // they were), all of whose pixels hold one id: the run's own when it is that run.
    const bool in_change = y >= changed.y0 && y < changed.y1;
    const int c0 = in_change ? changed.x0 : 0, c1 = in_change ? changed.x1 : 0;
    auto fill = [&](int x0, int x1, std::uint32_t p) { std::fill(ids + x0, ids + x1, p); };
    int unwritten = c0; // the change's pixels before it are written
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const std::uint32_t p = plane_of_run[i];
        auto write_if_changed = [&](int x0, int x1) {
            if (x0 < x1 && held[i] != Held::Same && (held[i] == Held::Other || ids[x0] != p))
                fill(x0, x1, p);
        };
        const Run& r = runs[i];
        write_if_changed(r.x0, std::min(r.x1, c0));
        write_if_changed(std::max(r.x0, c1), r.x1);
        const int a = std::max(r.x0, c0), b = std::min(r.x1, c1);
        if (a < b) {
            fill(unwritten, a, 0); // no run: no plane
            fill(a, b, p);
            unwritten = b;
        }
    }
    if (unwritten < c1)
        fill(unwritten, c1, 0);
}

} // namespace

std::size_t kept_bytes(const SegmentationMemo& memo) noexcept {
    return memo.runs ? memo.runs->bytes() : 0;
}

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

namespace {

/// Keeps `s` with the geometry when it is within its budget, else keeps none.
void keep_runs(Geometry& g, std::shared_ptr<SegmentationRuns> s) {
    const std::size_t budget = std::max(
        kKeptBytesAtLeast, kKeptBytesPerPixel * std::size_t(g.width()) * std::size_t(g.height()));
    g.segmentation.runs = s->bytes() <= budget ? std::move(s) : nullptr;
}

} // namespace

void segment_planes(Geometry& g, const EPix& e, const Setup& st, bool keep) {
    const int w = g.width(), h = g.height();
    g.segmentation.runs.reset();
    Segmenter seg(g, e, st);
    auto s = std::make_shared<SegmentationRuns>();
    s->pieces.resize(std::size_t(h));
    s->runs.resize(std::size_t(h));
    s->words_per_row = (std::size_t(w) + 63) / 64;
    s->down.assign(s->words_per_row * std::size_t(h), 0); // the last row's stay 0
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            const std::size_t width = std::size_t(w);
            std::vector<std::uint8_t> flat(width), flat_next(width), link(width);
            if (y0 < y1)
                seg.flat_span(y0, 0, w, flat.data());
            for (int y = y0; y < y1; ++y) {
                if (y > y0)
                    flat.swap(flat_next); // flat_next holds row y, computed for row y − 1
                if (y + 1 < h) {
                    seg.flat_span(y + 1, 0, w, flat_next.data());
                    seg.store_down(*s, y, 0, w, flat.data(), flat_next.data(), link.data());
                }
                auto& pieces = s->pieces[std::size_t(y)];
                seg.scan_pieces(y, 0, w, flat.data(), link.data(), pieces);
                seg.assemble_runs(y, pieces, 0, w, {}, s->runs[std::size_t(y)]);
            }
        },
        g.options.threads);
    s->links.resize(std::size_t(h));
    parallel_for(
        0, h - 1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                link_runs(*s, y, s->links[std::size_t(y)]);
        },
        g.options.threads);
    seg.label(*s, nullptr);
    if (keep)
        keep_runs(g, std::move(s));
}

void update_planes(Geometry& g, const EPix& e, const Setup& st, Rect changed) {
    const int w = g.width(), h = g.height();
    changed = changed.intersected(Rect::of_size(w, h));
    if (changed.empty())
        return;
    // Taken from the geometry while they are changed: if the update throws, it keeps none (the
    // next update segments the whole image again) rather than runs half updated.
    std::shared_ptr<SegmentationRuns> kept = std::move(g.segmentation.runs);
    // A change over much of the image is as quick to segment again in full.
    if (!kept || std::size_t(changed.width()) * std::size_t(changed.height()) * 4 >
                     std::size_t(w) * std::size_t(h)) {
        segment_planes(g, e, st);
        return;
    }
    if (kept.use_count() > 1) // shared with a copy of the geometry, which keeps its own
        kept = std::make_shared<SegmentationRuns>(*kept);
    SegmentationRuns& s = *kept;
    Segmenter seg(g, e, st);
    // The blocks whose pieces read a changed pixel: block b's read columns b … b + kBlock.
    const int b0 = changed.x0 == 0 ? 0 : (changed.x0 - 1) / kBlock * kBlock;
    const int b1 = std::min(w, ((changed.x1 - 1) / kBlock + 1) * kBlock);
    const int f1 = std::min(w, b1 + 1); // flat is read one column past the blocks
    const int fw = f1 - b0;
    // Flat over the changed rows and the one above and below, whose links to them changed.
    const int ya = std::max(0, changed.y0 - 1), yb = std::min(h, changed.y1 + 1);
    std::vector<std::uint8_t> flat(std::size_t(fw) * std::size_t(yb - ya));
    auto flat_row = [&](int y) { return flat.data() + std::size_t(y - ya) * std::size_t(fw); };
    parallel_for(
        ya, yb,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                seg.flat_span(y, b0, f1, flat_row(y));
        },
        g.options.threads);
    parallel_for(
        ya, yb,
        [&](int y0, int y1) {
            std::vector<std::uint8_t> link(static_cast<std::size_t>(fw));
            std::vector<RunPiece> fresh;
            std::vector<Run> previous;
            for (int y = y0; y < y1; ++y) {
                if (y + 1 < yb)
                    seg.store_down(s, y, b0, b1, flat_row(y), flat_row(y + 1), link.data());
                if (y < changed.y0 || y >= changed.y1)
                    continue;
                fresh.clear();
                seg.scan_pieces(y, b0, b1, flat_row(y), link.data(), fresh);
                auto& pieces = s.pieces[std::size_t(y)];
                const auto lo = pieces.begin() + std::ptrdiff_t(first_piece_from(pieces, b0));
                const auto hi = pieces.begin() + std::ptrdiff_t(first_piece_from(pieces, b1));
                const auto at = pieces.erase(lo, hi);
                pieces.insert(at, fresh.begin(), fresh.end());
                auto& runs = s.runs[std::size_t(y)];
                previous.swap(runs);
                seg.assemble_runs(y, pieces, b0, b1, previous, runs);
            }
        },
        g.options.threads);
    // The links of the changed rows, and of the row above to the first of them.
    parallel_for(
        ya, std::min(h - 1, changed.y1),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                link_runs(s, y, s.links[std::size_t(y)]);
        },
        g.options.threads);
    seg.label(s, &changed);
    keep_runs(g, std::move(kept)); // changes can make more runs than the budget
}

} // namespace capriccio::geometry_detail
