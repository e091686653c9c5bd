// Locks captured at the first pixel: a locked pixel is never written, anti-aliased material
// edges follow the Cryptomatte coverage, the accumulation lock caps the total effect.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/io/load.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/paint/lock.h"
#include "capriccio/samples/sample_scenes.h"
#include "test_support.h"

#include <cmath>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

/// 1..6 for the six axis directions (±x, ±y, ±z), 0 for other normals.
int axis_face(const glm::vec3& n) {
    for (int axis = 0; axis < 3; ++axis)
        if (std::abs(std::abs(n[axis]) - 1.0f) < 1e-4f)
            return 1 + 2 * axis + (n[axis] < 0 ? 1 : 0);
    return 0;
}

/// Plane ids as the geometry module will give them, made here from the sample scene's exact
/// objects and normals: object × 8 + face for the axis-aligned faces, 0 on curved surfaces.
Plane<std::uint32_t> plane_ids(const EPix& e) {
    Plane<std::uint32_t> ids(e.width(), e.height(), 0u);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const int face = axis_face(e.normal->at(x, y));
            ids.at(x, y) = face == 0 ? 0u : e.object->at(x, y) * 8u + std::uint32_t(face);
        }
    return ids;
}

/// Orientation ids: the axis face, else a quantised direction (64 × 32 buckets) above 6.
Plane<std::uint32_t> orientation_ids(const EPix& e) {
    Plane<std::uint32_t> ids(e.width(), e.height(), 0u);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const glm::vec3 n = e.normal->at(x, y);
            if (glm::dot(n, n) < 0.5f)
                continue;
            const int face = axis_face(n);
            const int az = int((std::atan2(n.y, n.x) + M_PI) / (2 * M_PI) * 63.999);
            const int el = int(std::acos(std::clamp(double(n.z), -1.0, 1.0)) / M_PI * 31.999);
            ids.at(x, y) = face != 0 ? std::uint32_t(face) : std::uint32_t(7 + az + 64 * el);
        }
    return ids;
}

bool same_bytes(const Rgba& a, const Rgba& b) {
    return std::memcmp(&a, &b, sizeof(Rgba)) == 0;
}

Operation fill_op(int x, int y, LockSpec locks, Rgba colour, PaintMode mode = PaintMode::Gouache) {
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint = {.mode = mode, .locks = locks};
    op.colour = {.flat = colour, .checkpoint = {}};
    op.fill_x = float(x);
    op.fill_y = float(y);
    return op;
}

Operation stroke_op(std::vector<StrokeSample> samples, Brush brush, LockSpec locks, Rgba colour,
                    PaintMode mode = PaintMode::Gouache) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.paint = {.mode = mode, .locks = locks};
    op.colour = {.flat = colour, .checkpoint = {}};
    op.brush = brush;
    op.samples = std::move(samples);
    return op;
}

constexpr Rgba kMagenta{1, 0, 1, 1};

} // namespace

TEST(PaintLock, PlaneLockedStrokeAcrossTwoPlanesWritesOnlyTheFirst) {
    const EPix e = render_sample_scene("boxes", {.width = 480, .height = 300});
    Document doc(e);
    doc.set_plane_ids(plane_ids(e));
    const Plane<std::uint32_t>& ids = *doc.lock_sources().plane;
    // Find, along a row, a boundary between two planes wide enough on both sides.
    int y = -1, xb = -1;
    for (int yy = 100; yy < 250 && y < 0; yy += 5)
        for (int x = 30; x + 30 < e.width(); ++x) {
            const std::uint32_t a = ids.at(x - 1, yy), b = ids.at(x, yy);
            if (a != 0 && b != 0 && a != b && ids.at(x - 25, yy) == a && ids.at(x + 24, yy) == b) {
                y = yy;
                xb = x;
                break;
            }
        }
    ASSERT_GE(y, 0) << "no plane boundary found";
    const std::uint32_t first = ids.at(xb - 20, y), other = ids.at(xb + 20, y);
    doc.apply(stroke_op(
        {{.x = float(xb) - 20, .y = float(y) + 0.5f}, {.x = float(xb) + 20, .y = float(y) + 0.5f}},
        {.radius = 6, .hardness = 0.5f}, {.plane = true}, kMagenta));
    int written = 0;
    for (int yy = 0; yy < e.height(); ++yy)
        for (int x = 0; x < e.width(); ++x) {
            const bool changed = !same_bytes(doc.canvas().at(x, yy), e.colour.at(x, yy));
            if (ids.at(x, yy) != first) {
                ASSERT_FALSE(changed)
                    << "pixel " << x << "," << yy << " of plane " << ids.at(x, yy) << " written";
            }
            written += changed;
        }
    EXPECT_GT(written, 100);
    EXPECT_NE(first, other);
    // The automatic lock picks the plane too.
    Document auto_doc(e);
    auto_doc.set_plane_ids(plane_ids(e));
    auto_doc.apply(stroke_op(
        {{.x = float(xb) - 20, .y = float(y) + 0.5f}, {.x = float(xb) + 20, .y = float(y) + 0.5f}},
        {.radius = 6, .hardness = 0.5f}, {.automatic = true}, kMagenta));
    EXPECT_EQ(auto_doc.canvas(), doc.canvas());
}

TEST(PaintLock, OrientationLockPaintsEveryPlaneFacingThatWayAndNoOther) {
    const EPix e = render_sample_scene("boxes", {.width = 480, .height = 300});
    const Plane<std::uint32_t> orient = orientation_ids(e), planes = plane_ids(e);
    // A pixel on a face looking along −y (towards the camera).
    int sx = -1, sy = -1;
    for (int y = 0; y < e.height() && sx < 0; ++y)
        for (int x = 0; x < e.width(); ++x)
            if (axis_face(e.normal->at(x, y)) == 4) {
                sx = x;
                sy = y;
                break;
            }
    ASSERT_GE(sx, 0);
    for (bool with_ids : {true, false}) {
        Document doc(e);
        if (with_ids)
            doc.set_orientation_ids(orient); // else the lock compares normals
        doc.apply(fill_op(sx, sy, {.orientation = true}, kMagenta));
        std::set<std::uint32_t> painted_planes;
        for (int y = 0; y < e.height(); ++y)
            for (int x = 0; x < e.width(); ++x) {
                // Without ids the lock takes normals within its 5° tolerance: the flat faces
                // and a sliver of the curved surfaces.
                const glm::vec3 n = e.normal->at(x, y);
                const bool facing =
                    with_ids ? orient.at(x, y) == 4 : -n.y >= float(std::cos(5 * M_PI / 180));
                ASSERT_TRUE(!(orient.at(x, y) == 4) || facing);
                const Rgba& c = doc.canvas().at(x, y);
                if (facing) {
                    ASSERT_TRUE(same_bytes(c, kMagenta)) << x << "," << y;
                    painted_planes.insert(planes.at(x, y));
                } else {
                    ASSERT_TRUE(same_bytes(c, e.colour.at(x, y))) << x << "," << y;
                }
            }
        EXPECT_GE(painted_planes.size(), 3u) << "with ids " << with_ids;
    }
}

TEST(PaintLock, MaterialLockFollowsTheCryptomatteCoverage) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const EPix e = load_epix(data_root / "blender/court_persp.exr");
    ASSERT_TRUE(e.material_coverage) << "the file should carry a Cryptomatte material layer";
    const IdCoverage& cov = *e.material_coverage;
    // A pixel fully inside some material.
    int sx = -1, sy = -1;
    for (int y = e.height() / 2; y < e.height() && sx < 0; ++y)
        for (int x = e.width() / 3; x < e.width(); ++x)
            if (e.material.at(x, y) != 0 && cov.coverage_of(e.material.at(x, y), x, y) > 0.999f) {
                sx = x;
                sy = y;
                break;
            }
    ASSERT_GE(sx, 0);
    const std::uint32_t m = e.material.at(sx, sy);
    Document doc(e);
    const float opacity = 0.8f;
    Operation op = fill_op(sx, sy, {.material = true}, kMagenta);
    op.fill_opacity = opacity;
    doc.apply(op);
    int partial = 0, full = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const float k = opacity * std::min(cov.coverage_of(m, x, y), 1.0f);
            const Rgba u = e.colour.at(x, y), c = doc.canvas().at(x, y);
            ASSERT_NEAR(c.r, u.r * (1 - k) + k, 1e-5f) << x << "," << y;
            ASSERT_NEAR(c.g, u.g * (1 - k), 1e-5f) << x << "," << y;
            ASSERT_NEAR(c.a, u.a * (1 - k) + k, 1e-5f) << x << "," << y;
            if (k == 0.0f) {
                ASSERT_TRUE(same_bytes(u, c));
            }
            partial += k > 0.05f * opacity && k < 0.95f * opacity;
            full += k >= opacity * 0.999f;
        }
    EXPECT_GT(partial, 20) << "anti-aliased edge pixels are painted in part";
    EXPECT_GT(full, 100);
}

TEST(PaintLock, AccumulationLockCapsOverlappingStrokes) {
    const EPix e = render_sample_scene("boxes", {.width = 240, .height = 150});
    const Brush brush{.radius = 10, .hardness = 1, .opacity = 0.5f};
    const Rgba white{1, 1, 1, 1};
    auto horizontal = stroke_op({{.x = 40, .y = 75.5f}, {.x = 200, .y = 75.5f}}, brush, {}, white);
    auto vertical = stroke_op({{.x = 120.5f, .y = 20}, {.x = 120.5f, .y = 130}}, brush, {}, white);
    const Rgba u = e.colour.at(120, 75);
    const auto at = [](const Document& d) { return d.canvas().at(120, 75); };

    Document capped(e);
    horizontal.paint.locks.accumulation = vertical.paint.locks.accumulation = true;
    capped.apply(horizontal);
    EXPECT_FLOAT_EQ(at(capped).r, u.r * 0.5f + 0.5f);
    capped.apply(vertical);
    EXPECT_FLOAT_EQ(at(capped).r, u.r * 0.5f + 0.5f) << "50% + 50% under the lock stays 50%";
    EXPECT_FLOAT_EQ(at(capped).g, u.g * 0.5f + 0.5f);
    // Once released, strokes build up again.
    Operation release;
    release.kind = OperationKind::ReleaseAccumulation;
    capped.apply(release);
    capped.apply(vertical);
    EXPECT_NEAR(at(capped).r, u.r * 0.25f + 0.75f, 1e-6f);

    Document free(e);
    horizontal.paint.locks.accumulation = vertical.paint.locks.accumulation = false;
    free.apply(horizontal);
    free.apply(vertical);
    EXPECT_NEAR(at(free).r, u.r * 0.25f + 0.75f, 1e-6f) << "without the lock they build up";
    // Within one stroke the dabs overlap heavily, yet the stroke stays at its opacity.
    EXPECT_FLOAT_EQ(free.canvas().at(60, 75).r, e.colour.at(60, 75).r * 0.5f + 0.5f);
}

// The accumulation lock caps what each pixel received, not what the strokes were: a pixel an
// earlier accumulating fill's material lock held back received nothing, so a later accumulating
// fill with no other lock paints it (it once painted only outside the tiles the earlier fill had
// touched, leaving a rectangle of tiles bare).
TEST(PaintLock, AccumulationCountsOnlyWhatTheOtherLocksLetThrough) {
    const EPix e = render_sample_scene("boxes", {.width = 320, .height = 200});
    Document doc(e);
    const int bx = 100, by = 100; // on the left box
    const std::uint32_t box = e.material.at(bx, by);
    Operation first = fill_op(bx, by, {.material = true, .accumulation = true}, {0, 1, 0, 1});
    first.fill_opacity = 0.5f;
    doc.apply(first);
    const Plane<Rgba> after_first = doc.canvas();
    Operation second = fill_op(5, 5, {.accumulation = true}, {0, 0, 1, 1});
    second.fill_opacity = 0.5f;
    doc.apply(second);
    std::size_t box_pixels = 0, others = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            // The sample has Cryptomatte coverage: the box's anti-aliased rim got part of the
            // first fill and may take the rest of the 50 % from the second.
            const float matte = e.material_coverage ? e.material_coverage->coverage_of(box, x, y)
                                                    : float(e.material.at(x, y) == box);
            if (matte > 0 && matte < 1)
                continue;
            const Rgba u = e.colour.at(x, y), was = after_first.at(x, y), c = doc.canvas().at(x, y);
            if (matte == 1) {
                ++box_pixels;
                ASSERT_EQ(std::memcmp(&c, &was, sizeof(Rgba)), 0)
                    << x << "," << y << ": the box had its 50 % already";
            } else {
                ++others;
                ASSERT_NEAR(c.b, u.b * 0.5f + 0.5f, 1e-5f) << x << "," << y;
                ASSERT_NEAR(c.r, u.r * 0.5f, 1e-5f) << x << "," << y;
                ASSERT_NEAR(doc.accumulation().at(x, y), 0.5f, 1e-6f) << x << "," << y;
            }
        }
    EXPECT_GT(box_pixels, 1000u);
    EXPECT_GT(others, 40000u);
    for (float v : doc.accumulation().pixels())
        ASSERT_LE(v, 0.5f + 1e-6f) << "no pixel received more than 50 %";

    // Strokes too: a stroke held back by a plane lock leaves its other pixels free.
    const EPix b = render_sample_scene("boxes", {.width = 240, .height = 150});
    Document strokes(b);
    strokes.set_plane_ids(*b.object);
    const Brush brush{.radius = 12, .hardness = 1, .opacity = 0.5f};
    const std::vector<StrokeSample> across{{.x = 20, .y = 100.5f}, {.x = 220, .y = 100.5f}};
    strokes.apply(stroke_op(across, brush, {.plane = true, .accumulation = true}, {1, 1, 1, 1}));
    const Plane<Rgba> once = strokes.canvas();
    strokes.apply(stroke_op(across, brush, {.accumulation = true}, {1, 1, 1, 1}));
    const std::uint32_t plane = (*b.object).at(20, 100);
    std::size_t painted = 0;
    for (int y = 92; y < 110; ++y)
        for (int x = 30; x < 210; ++x) {
            if ((*b.object).at(x, y) == plane)
                continue;
            EXPECT_NEAR(strokes.canvas().at(x, y).g, b.colour.at(x, y).g * 0.5f + 0.5f, 1e-5f)
                << x << "," << y;
            painted += !(strokes.canvas().at(x, y) == once.at(x, y));
        }
    EXPECT_GT(painted, 500u);
}

TEST(PaintLock, ColourDepthAndBackgroundLocks) {
    const EPix e = render_sample_scene("boxes", {.width = 240, .height = 150});
    int sky_x = -1, sky_y = -1, sx = -1, sy = -1;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            if (!std::isfinite(e.depth.at(x, y)) && sky_x < 0) {
                sky_x = x;
                sky_y = y;
            }
            if (std::isfinite(e.depth.at(x, y)) && sx < 0 && y > 75) {
                sx = x;
                sy = y;
            }
        }
    ASSERT_GE(sky_x, 0);
    ASSERT_GE(sx, 0);
    const LockSources sources = LockSources::from(e);
    std::vector<float> mask(std::size_t(e.width()));
    auto check = [&](const LockSpec& spec, int x, int y, auto expected) {
        const CapturedLock lock = capture_lock(spec, sources, x, y);
        for (int yy = 0; yy < e.height(); ++yy) {
            lock_mask_row(lock, sources, yy, 0, e.width(), mask.data());
            for (int xx = 0; xx < e.width(); ++xx)
                ASSERT_EQ(mask[std::size_t(xx)], expected(xx, yy) ? 1.0f : 0.0f) << xx << "," << yy;
        }
    };
    check({.background = true}, sx, sy,
          [&](int x, int y) { return !std::isfinite(e.depth.at(x, y)); });
    check({.automatic = true}, sky_x, sky_y,
          [&](int x, int y) { return !std::isfinite(e.depth.at(x, y)); });
    const float d0 = e.depth.at(sx, sy);
    check({.depth_range = true, .depth_below = 1, .depth_above = 2}, sx, sy,
          [&](int x, int y) { return e.depth.at(x, y) >= d0 - 1 && e.depth.at(x, y) <= d0 + 2; });
    const Rgba c0 = e.colour.at(sx, sy);
    check({.colour = true, .colour_tolerance = 0.02f}, sx, sy, [&](int x, int y) {
        const Rgba c = e.colour.at(x, y);
        return std::max({std::abs(c.r - c0.r), std::abs(c.g - c0.g), std::abs(c.b - c0.b)}) <=
               0.02f;
    });
    const std::uint32_t m0 = e.material.at(sx, sy);
    check({.material = true, .depth_range = true, .depth_below = 1, .depth_above = 1}, sx, sy,
          [&](int x, int y) {
              return e.material.at(x, y) == m0 && e.depth.at(x, y) >= d0 - 1 &&
                     e.depth.at(x, y) <= d0 + 1;
          });
    EXPECT_THROW(capture_lock({.plane = true}, sources, sx, sy), ParameterError);
}
