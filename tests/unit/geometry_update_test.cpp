// Incremental update after a local change of the depth equals a full derivation bit for bit;
// and the derivation survives holes, NaN and quantised depth.
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

EPix sample(const std::string& name, bool ortho) {
    SampleOptions o;
    o.width = 320;
    o.height = 200;
    o.orthographic = ortho;
    return render_sample_scene(name, o);
}

/// `e` with its depth rounded to centimetres: quantised, so smoothed and its planes fitted.
EPix in_centimetres(EPix e) {
    for (float& d : e.depth.pixels())
        if (std::isfinite(d))
            d = std::round(d * 100.0f) / 100.0f;
    return e;
}

/// A z-buffer paint: pushes the depth inside `r` back by a bump, and cuts a hole.
void paint(EPix& e, Rect r) {
    for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) {
            float& d = e.depth.at(x, y);
            if (std::isfinite(d))
                d *= 1.0f + 0.02f * float(std::sin(0.3 * x) * std::cos(0.2 * y));
            if ((x + y) % 17 == 0)
                d = std::numeric_limits<float>::infinity();
            e.material.at(x, y) = 1;
        }
}

} // namespace

TEST(GeometryUpdate, EqualsFullDerivationBitForBit) {
    for (NormalSource source : {NormalSource::Auto, NormalSource::Depth})
        for (bool ortho : {false, true})
            for (const char* name : {"boxes", "city"}) {
                SCOPED_TRACE(std::string(name) + (ortho ? " ortho" : " persp") +
                             (source == NormalSource::Auto ? " imported" : " from depth"));
                EPix e = sample(name, ortho);
                GeometryOptions o;
                o.normal_source = source;
                Geometry g = derive_geometry(e, o);
                for (Rect r :
                     {Rect{100, 60, 164, 124}, Rect{0, 0, 40, 30}, Rect{290, 180, 320, 200}}) {
                    paint(e, r);
                    update_geometry(g, e, r);
                    const Geometry full = derive_geometry(e, g.options);
                    ASSERT_TRUE(g == full);
                }
            }
}

TEST(GeometryUpdate, QuantisedDepthWithSmoothingToo) {
    const EPix e = in_centimetres(sample("boxes", false));
    // From the depth the planes are fitted to it (a function of the whole image).
    for (NormalSource source : {NormalSource::Auto, NormalSource::Depth}) {
        EPix painted = e;
        GeometryOptions o;
        o.normal_source = source;
        Geometry g = derive_geometry(painted, o);
        ASSERT_GT(g.options.smoothing_radius, 0);
        const Rect r{150, 90, 200, 140};
        paint(painted, r);
        update_geometry(g, painted, r);
        EXPECT_TRUE(g == derive_geometry(painted, g.options));
    }
}

TEST(GeometryUpdate, QuantisedDepthSameForAnyThreadCount) {
    const EPix e = in_centimetres(sample("city", false));
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    o.threads = 1;
    const Geometry one = derive_geometry(e, o);
    ASSERT_GT(one.options.smoothing_radius, 0); // the planes are fitted to the depth
    o.threads = 5;
    Geometry five = derive_geometry(e, o);
    five.options.threads = 1;
    EXPECT_TRUE(one == five);
}

TEST(GeometryRobustness, TinyAndHugeDepthsGiveFiniteNormals) {
    // s = 1 / z near the float range's ends: the differences may overflow, the normals may not.
    EPix e = sample("boxes", false);
    for (int y = 40; y < 80; ++y)
        for (int x = 40; x < 240; ++x)
            e.depth.at(x, y) = (x % 4 == 0)   ? 1e-38f
                               : (x % 4 == 1) ? 1e-30f * float(1 + y % 3)
                               : (x % 4 == 2) ? 3e38f
                                              : 1e-20f * float(x);
    for (NormalSource source : {NormalSource::Auto, NormalSource::Depth}) {
        GeometryOptions o;
        o.normal_source = source;
        const Geometry g = derive_geometry(e, o);
        for (const glm::vec3& n : g.normal.pixels()) {
            ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
            const float l2 = glm::dot(n, n);
            ASSERT_TRUE(l2 == 0.0f || std::abs(l2 - 1.0f) < 1e-4f) << l2;
        }
        for (float c : g.curvature.pixels())
            ASSERT_TRUE(std::isfinite(c));
    }
}

TEST(GeometryRobustness, NanAndHolesAreBackground) {
    EPix e = sample("boxes", false);
    for (int y = 50; y < 60; ++y)
        for (int x = 50; x < 200; ++x)
            e.depth.at(x, y) = (x % 3 == 0)   ? std::numeric_limits<float>::quiet_NaN()
                               : (x % 3 == 1) ? -1.0f
                                              : 0.0f;
    const Geometry g = derive_geometry(e);
    for (int y = 50; y < 60; ++y)
        for (int x = 50; x < 200; ++x) {
            ASSERT_EQ(g.normal.at(x, y), glm::vec3(0.0f));
            ASSERT_EQ(g.plane_id.at(x, y), 0u);
        }
    for (const glm::vec3& n : g.normal.pixels())
        ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    for (float c : g.curvature.pixels())
        ASSERT_TRUE(std::isfinite(c));
}

TEST(GeometryRobustness, GrazingGroundReachingTheHorizonIsOnePlane) {
    const EPix e = sample("city", false);
    const Geometry g = derive_geometry(e);
    const std::uint32_t ground = e.objects.find("Ground");
    std::size_t n = 0, in_first = 0;
    std::uint32_t id = 0;
    for (int y = e.height() - 1; y >= 0; --y)
        for (int x = 0; x < e.width(); ++x)
            if (e.object->at(x, y) == ground) {
                if (id == 0)
                    id = g.plane_id.at(x, y);
                ++n;
                in_first += g.plane_id.at(x, y) == id;
            }
    ASSERT_NE(id, 0u);
    EXPECT_GE(double(in_first), 0.97 * double(n)) << in_first << " of " << n;
}

// The per-pixel buffers are derived per band of rows with rings of the intermediate rows, and
// the smoothing of quantised depth reads up to 12 rows around each: the result must not depend
// on where the bands start (thread count) nor on the rectangle re-derived (any update region,
// odd sizes and image borders included).
TEST(GeometryUpdate, SmoothedDepthSameForAnyBandsAndRegions) {
    for (bool ortho : {false, true}) {
        SCOPED_TRACE(ortho ? "ortho" : "persp");
        EPix e = sample("courtyard", ortho);
        for (float& d : e.depth.pixels())
            if (std::isfinite(d))
                d = std::round(d * 4.0f) / 4.0f; // 25 cm steps: a wide smoothing radius
        GeometryOptions o;
        o.threads = 1;
        const Geometry one = derive_geometry(e, o);
        ASSERT_GE(one.options.smoothing_radius, 4);
        for (int threads : {2, 3, 7}) {
            GeometryOptions t = one.options;
            t.threads = threads;
            Geometry g = derive_geometry(e, t);
            g.options.threads = 1;
            ASSERT_TRUE(g == one) << threads << " threads";
        }
        Geometry g = one;
        for (Rect r : {Rect{0, 0, 1, 1}, Rect{317, 3, 320, 197}, Rect{37, 41, 38, 160},
                       Rect{150, 0, 151, 200}}) {
            paint(e, r);
            update_geometry(g, e, r);
            ASSERT_TRUE(g == derive_geometry(e, g.options)) << r.x0 << "," << r.y0;
        }
    }
}

// The update keeps the segmentation's runs and rescans only the 64-column blocks and rows a
// change reaches: after many changes of any size and place (across block borders and the
// image's, flattening a patch into a new plane, cutting holes), every buffer and both tables
// equal a full derivation's. The width is no multiple of the blocks'.
TEST(GeometryUpdate, ManyChangesAnywhereEqualFullDerivation) {
    for (bool ortho : {false, true}) {
        SCOPED_TRACE(ortho ? "ortho" : "persp");
        SampleOptions so;
        so.width = 611;
        so.height = 283;
        so.orthographic = ortho;
        EPix e = render_sample_scene("city", so);
        GeometryOptions o;
        o.normal_source = NormalSource::Depth;
        Geometry g = derive_geometry(e, o);
        ASSERT_NE(g.segmentation.runs, nullptr); // the runs are kept
        std::uint32_t seed = 12345;
        auto next = [&](int n) {
            seed = seed * 1664525u + 1013904223u;
            return int((seed >> 8) % std::uint32_t(n));
        };
        for (int step = 0; step < 24; ++step) {
            const int w = 1 + next(step % 3 == 0 ? 200 : 40), h = 1 + next(60);
            const int x0 = next(e.width() + 20) - 10, y0 = next(e.height() + 20) - 10;
            const Rect r =
                Rect{x0, y0, x0 + w, y0 + h}.intersected(Rect::of_size(e.width(), e.height()));
            if (step % 4 == 1) { // a flat patch facing the camera: a plane of its own
                const float d = 3.0f + 0.5f * float(step);
                for (int y = r.y0; y < r.y1; ++y)
                    for (int x = r.x0; x < r.x1; ++x)
                        e.depth.at(x, y) = d;
            } else {
                paint(e, r);
            }
            update_geometry(g, e, r);
            const Geometry full = derive_geometry(e, g.options);
            ASSERT_TRUE(g == full) << "step " << step << " at " << r.x0 << "," << r.y0 << " "
                                   << r.width() << "×" << r.height();
            ASSERT_EQ(g.planes, full.planes);
        }
    }
}

// Copies of a geometry share its kept runs until one of them is updated, which then keeps its
// own: the other's next update starts from the runs of its own image.
TEST(GeometryUpdate, ACopyKeepsTheRunsOfItsOwnImage) {
    const EPix before = sample("city", false);
    Geometry g = derive_geometry(before);
    Geometry copy = g;
    EPix after = before;
    const Rect r{100, 60, 164, 124};
    paint(after, r);
    update_geometry(g, after, r);
    ASSERT_FALSE(g.plane_id == copy.plane_id); // the change reached the planes
    update_geometry(copy, before, Rect{0, 0, 8, 8});
    EXPECT_TRUE(copy == derive_geometry(before, copy.options));
}

namespace {

/// The boxes at 1200 × 900 with their normals from the depth (no imported normals to check: the
/// buffers take 23 bytes a pixel).
EPix large_boxes() {
    SampleOptions so;
    so.width = 1200;
    so.height = 900;
    return render_sample_scene("boxes", so);
}

GeometryOptions from_depth() {
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    return o;
}

/// The most a geometry of `pixels` may hold: the buffers, the kept runs' budget (a byte a pixel,
/// at least 4 MiB; 0 where none may be kept), and its tables.
std::size_t bytes_allowed(const Geometry& g, bool runs) {
    const std::size_t pixels = std::size_t(g.width()) * std::size_t(g.height());
    return 23 * pixels + (runs ? std::max(pixels, std::size_t(4) << 20) : 0) +
           (g.planes.size() + g.orientations.size()) * 128;
}

/// Holes in every third column of `r`: runs of two pixels, a third of a run a pixel.
void cut_columns(EPix& e, Rect r) {
    for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0 + 2; x < r.x1; x += 3)
            e.depth.at(x, y) = std::numeric_limits<float>::infinity();
}

} // namespace

// Runs that would take more than a byte a pixel (at least 4 MiB) are not kept: a geometry holds
// at most its buffers' 23 bytes a pixel and that (issue 3: 200 MB at 3840 × 2160). Its update
// then segments the whole image again, with the same result.
TEST(GeometryUpdate, TooManyRunsAreNotKeptAndTheUpdateStillEqualsAFullDerivation) {
    EPix e = large_boxes();
    const Geometry kept = derive_geometry(e, from_depth());
    ASSERT_NE(kept.segmentation.runs, nullptr);
    EXPECT_LE(geometry_bytes(kept), bytes_allowed(kept, true));
    cut_columns(e, Rect::of_size(e.width(), e.height()));
    Geometry g = derive_geometry(e, from_depth());
    EXPECT_EQ(g.segmentation.runs, nullptr);
    EXPECT_LE(geometry_bytes(g), bytes_allowed(g, false));
    const Rect r{300, 200, 400, 300};
    paint(e, r);
    update_geometry(g, e, r);
    EXPECT_TRUE(g == derive_geometry(e, g.options));
}

// The budget holds after updates too: holes cut region by region multiply the runs (the
// reviewer's case: 36 bytes a pixel after a hundred updates, before the updates checked it).
TEST(GeometryUpdate, UpdatesThatMultiplyTheRunsKeepWithinTheBudget) {
    EPix e = large_boxes();
    Geometry g = derive_geometry(e, from_depth());
    ASSERT_NE(g.segmentation.runs, nullptr);
    bool dropped = false;
    for (int step = 0; step < 60; ++step) {
        const int x0 = (step % 10) * 110 + 20, y0 = (step / 10) * 140 + 20;
        const Rect area{x0, y0, x0 + 100, y0 + 100};
        cut_columns(e, area);
        update_geometry(g, e, area);
        ASSERT_LE(geometry_bytes(g), bytes_allowed(g, true)) << "step " << step;
        dropped |= g.segmentation.runs == nullptr;
    }
    EXPECT_TRUE(dropped); // the runs outgrew the budget on the way
    EXPECT_TRUE(g == derive_geometry(e, g.options));
}
