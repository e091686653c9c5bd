// The z-buffer brush: an extended plane joins its plane for the locks, demolished pixels become
// sky, a new plane passes through its points, and undo restores every byte.
#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/model/depth_brush.h"
#include "model_test_support.h"

#include <cmath>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::test;

namespace {

Operation depth_stroke(model::DepthBrushMode mode, std::vector<paint::StrokeSample> samples,
                       float radius) {
    Operation op;
    op.kind = OperationKind::DepthStroke;
    op.depth_stroke = {.mode = mode, .radius = radius};
    op.samples = std::move(samples);
    return op;
}

/// A pixel of object `name` well inside it (its neighbours within `margin` are the same object).
std::pair<int, int> inside_object(const EPix& e, const std::string& name, int margin) {
    const std::uint32_t id = e.objects.find(name);
    for (int y = margin; y < e.height() - margin; ++y)
        for (int x = margin; x < e.width() - margin; ++x) {
            bool all = true;
            for (int j = -margin; j <= margin && all; j += margin)
                for (int i = -margin; i <= margin && all; i += margin)
                    all = e.object->at(x + i, y + j) == id;
            if (all)
                return {x, y};
        }
    return {-1, -1};
}

Operation fill_locked(paint::LockSpec locks, int x, int y) {
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint.locks = locks;
    op.colour.flat = {1, 0, 1, 1};
    op.fill_x = float(x);
    op.fill_y = float(y);
    return op;
}

} // namespace

TEST(DepthBrush, ExtendedGroundJoinsItsPlaneForTheLocks) {
    auto doc = sample_document("boxes", 320, 200);
    const EPix& in = doc->input();
    // Brush the ground from a ground pixel over the block: the ground plane runs behind it.
    const auto [bx, by] = inside_object(in, "Block", 6);
    ASSERT_GE(bx, 0);
    int gy = by;
    while (gy < in.height() - 1 && !is_ground(*doc, bx, gy))
        ++gy;
    ASSERT_LT(gy, in.height() - 1);
    const std::uint32_t ground_material = doc->material().at(bx, gy);
    const Operation op = depth_stroke(model::DepthBrushMode::ExtendPlane,
                                      {{.x = float(bx) + 0.5f, .y = float(gy) + 0.5f},
                                       {.x = float(bx) + 0.5f, .y = float(by) + 0.5f}},
                                      4);
    doc->apply(op);
    // The block pixel now lies on the ground plane, with its material, farther than before.
    const Geometry& g = *doc->geometry();
    const GeometryPlane& plane = g.planes[g.plane_id.at(bx, gy)];
    const glm::dvec3 p = in.camera.pixel_centre_world(bx, by, doc->depth().at(bx, by));
    EXPECT_NEAR(glm::dot(plane.normal, p), plane.distance, 1e-3);
    EXPECT_GT(doc->depth().at(bx, by), in.depth.at(bx, by));
    EXPECT_EQ(doc->material().at(bx, by), ground_material);
    // A plane lock from the ground covers every pixel of the extension.
    const Plane<Rgba> before = doc->canvas();
    doc->apply(fill_locked({.plane = true}, bx, gy));
    int extended = 0;
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x) {
            if (in.object->at(x, y) != in.objects.find("Block"))
                continue;
            if (doc->depth().at(x, y) == in.depth.at(x, y))
                continue; // not brushed
            ++extended;
            ASSERT_FALSE(doc->canvas().at(x, y) == before.at(x, y)) << x << "," << y;
        }
    EXPECT_GT(extended, 20);
}

TEST(DepthBrush, DemolitionSendsPixelsToTheSky) {
    auto doc = sample_document("boxes", 320, 200);
    const EPix& in = doc->input();
    const auto [tx, ty] = inside_object(in, "Tall box", 5);
    ASSERT_GE(tx, 0);
    Operation op = depth_stroke(model::DepthBrushMode::Background,
                                {{.x = float(tx) + 0.5f, .y = float(ty) + 0.5f},
                                 {.x = float(tx) + 0.5f, .y = float(ty) - 8.5f}},
                                5);
    op.depth_stroke.exposed = model::ExposedColour::Background;
    doc->apply(op);
    EXPECT_TRUE(std::isinf(doc->depth().at(tx, ty)));
    EXPECT_EQ(doc->material().at(tx, ty), 0u);
    EXPECT_EQ(doc->geometry()->plane_id.at(tx, ty), 0u);
    // The sky colour of its row: the mean of the input's sky in that row.
    ASSERT_FALSE(in.has_surface(0, ty)) << "the test expects sky at the row's left end";
    EXPECT_NEAR(doc->canvas().at(tx, ty).b, in.colour.at(0, ty).b, 0.05f);
    // A background lock from the real sky now covers the demolished pixels too.
    const Plane<Rgba> before = doc->canvas();
    doc->apply(fill_locked({.background = true}, 0, 0));
    EXPECT_FALSE(doc->canvas().at(tx, ty) == before.at(tx, ty));
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x)
            if (std::isfinite(doc->depth().at(x, y))) {
                ASSERT_EQ(doc->canvas().at(x, y), before.at(x, y));
            }
}

TEST(DepthBrush, NewPlaneThroughThreePointsAndAVerticalOneThroughTwo) {
    auto doc = sample_document("courtyard", 320, 200);
    const EPix& in = doc->input();
    // Three ground pixels far from one line: the new plane is the ground itself.
    std::vector<glm::dvec2> ground{{60.5, 195.5}, {260.5, 185.5}, {160.5, 150.5}};
    for (const glm::dvec2& g : ground)
        ASSERT_TRUE(is_ground(*doc, int(g.x), int(g.y))) << g.x << "," << g.y;
    const model::WorldPlane flat = model::depth_stroke_plane(
        model::model_view(*doc), {.mode = model::DepthBrushMode::NewPlane, .plane_points = ground},
        {});
    EXPECT_NEAR(std::abs(flat.normal.z), 1.0, 1e-4);
    EXPECT_NEAR(flat.distance, 0.0, 1e-3);
    // Two ground points: a vertical plane.
    const model::WorldPlane wall = model::depth_stroke_plane(
        model::model_view(*doc),
        {.mode = model::DepthBrushMode::NewPlane, .plane_points = {ground[0], ground[1]}}, {});
    EXPECT_NEAR(wall.normal.z, 0.0, 1e-9);
    // Laid in with a brush, it writes its depth and the named material.
    Operation op = depth_stroke(model::DepthBrushMode::NewPlane,
                                {{.x = float(ground[0].x), .y = float(ground[0].y) - 20}}, 3);
    op.depth_stroke.plane_points = {ground[0], ground[1]};
    op.depth_stroke.material = "Screen";
    doc->apply(op);
    const int x = int(ground[0].x), y = int(ground[0].y) - 20;
    EXPECT_EQ(doc->material().at(x, y), doc->materials().find("Screen"));
    const glm::dvec3 p = in.camera.pixel_centre_world(x, y, doc->depth().at(x, y));
    EXPECT_NEAR(glm::dot(wall.normal, p), wall.distance, 1e-3);
    // Collinear points are refused.
    op.depth_stroke.plane_points = {ground[0], ground[0], ground[1]};
    EXPECT_THROW(doc->apply(op), ParameterError);
}

TEST(DepthBrush, UndoRestoresEveryByteAndTheGeometry) {
    auto doc = sample_document("city", 320, 200);
    const Plane<Rgba> canvas = doc->canvas();
    const Plane<float> depth = doc->depth();
    const Plane<std::uint32_t> material = doc->material();
    const Geometry geometry = *doc->geometry();
    doc->apply(depth_stroke(model::DepthBrushMode::Background,
                            {{.x = 100, .y = 80}, {.x = 220, .y = 90}}, 12));
    const Plane<float> demolished = doc->depth();
    EXPECT_NE(demolished, depth);
    ASSERT_TRUE(doc->undo());
    EXPECT_EQ(doc->canvas(), canvas);
    EXPECT_EQ(doc->depth(), depth);
    EXPECT_EQ(doc->material(), material);
    EXPECT_TRUE(*doc->geometry() == geometry);
    ASSERT_TRUE(doc->redo());
    EXPECT_EQ(doc->depth(), demolished);
    EXPECT_EQ(doc->replayed().depth(), demolished);
}

TEST(DepthBrush, BadStrokesAreRefusedWithoutATrace) {
    auto doc = sample_document("boxes", 320, 200);
    const Plane<float> depth = doc->depth();
    ASSERT_FALSE(doc->input().has_surface(0, 0));
    EXPECT_THROW(
        doc->apply(depth_stroke(model::DepthBrushMode::ExtendPlane, {{.x = 0.5f, .y = 0.5f}}, 4)),
        ParameterError); // nothing to extend in the sky
    EXPECT_THROW(
        doc->apply(depth_stroke(model::DepthBrushMode::Background, {{.x = 100, .y = 100}}, 0)),
        ParameterError);
    EXPECT_THROW(doc->apply(depth_stroke(model::DepthBrushMode::Background, {}, 4)),
                 ParameterError);
    EXPECT_THROW(
        doc->apply(depth_stroke(model::DepthBrushMode::NewPlane, {{.x = 100, .y = 100}}, 4)),
        ParameterError); // no points
    EXPECT_EQ(doc->depth(), depth);
    EXPECT_FALSE(doc->can_undo());
    EXPECT_EQ(doc->materials(), doc->input().materials);
}

TEST(DepthBrush, AStrokeGrownPieceByPieceEqualsTheStrokeAppliedAtOnce) {
    // A wavy stroke over the city, each mode: begun with two samples and extended a few at a
    // time (as the app does each frame), then committed; against apply with every sample.
    std::vector<paint::StrokeSample> samples;
    for (int i = 0; i < 40; ++i)
        samples.push_back(
            {.x = 60.0f + 5.0f * float(i), .y = 110.0f + 18.0f * std::sin(float(i) * 0.4f)});
    for (const auto mode :
         {model::DepthBrushMode::ExtendPlane, model::DepthBrushMode::Background}) {
        SCOPED_TRACE(int(mode));
        const Operation op = depth_stroke(mode, samples, 7);
        auto once = sample_document("city", 320, 200);
        once->apply(op);
        auto grown = sample_document("city", 320, 200);
        const Plane<float> depth = grown->depth();
        const Plane<Rgba> canvas = grown->canvas();
        const Geometry geometry = *grown->geometry();
        Operation first = op;
        first.samples.assign(samples.begin(), samples.begin() + 2);
        Rect reported;
        for (const Rect& r : grown->begin(first))
            reported = reported.united(r);
        for (std::size_t i = 2; i < samples.size(); i += 3) {
            const std::size_t n = std::min<std::size_t>(3, samples.size() - i);
            for (const Rect& r : grown->extend_stroke(std::span(samples).subspan(i, n)))
                reported = reported.united(r);
        }
        // While it grows, the geometry is the one it began on.
        EXPECT_TRUE(*grown->geometry() == geometry);
        grown->commit();
        EXPECT_EQ(grown->operations().size(), 1u);
        EXPECT_EQ(grown->operations().back(), op);
        EXPECT_EQ(grown->depth(), once->depth());
        EXPECT_EQ(grown->material(), once->material());
        EXPECT_EQ(grown->canvas(), once->canvas());
        EXPECT_EQ(grown->materials(), once->materials());
        EXPECT_TRUE(*grown->geometry() == *once->geometry());
        // Derived again only where the stroke wrote, it equals a derivation from scratch.
        EXPECT_TRUE(*grown->geometry() ==
                    derive_geometry(grown->model_epix(), grown->geometry()->options));
        EXPECT_NE(grown->depth(), depth);
        // Every pixel that changed was reported.
        for (int y = 0; y < depth.height(); ++y)
            for (int x = 0; x < depth.width(); ++x)
                if (!reported.contains(x, y)) {
                    const float a = grown->depth().at(x, y), b = depth.at(x, y);
                    ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << x << "," << y;
                }
        ASSERT_TRUE(grown->undo());
        EXPECT_EQ(grown->depth(), depth);
        EXPECT_EQ(grown->canvas(), canvas);
        EXPECT_TRUE(*grown->geometry() == geometry);
    }
}

TEST(DepthBrush, ACancelledStrokeInProgressLeavesNoTrace) {
    auto doc = sample_document("city", 320, 200);
    const Plane<float> depth = doc->depth();
    const Plane<std::uint32_t> material = doc->material();
    const auto materials = doc->materials();
    const Geometry geometry = *doc->geometry();
    Operation op = depth_stroke(model::DepthBrushMode::NewPlane, {{.x = 100, .y = 120}}, 9);
    op.depth_stroke.plane_points = {{60, 150}, {250, 160}};
    doc->begin(op);
    const std::vector<paint::StrokeSample> more{{.x = 140, .y = 125}, {.x = 200, .y = 130}};
    doc->extend_stroke(more);
    EXPECT_NE(doc->depth(), depth);
    EXPECT_NE(doc->materials(), materials); // "New plane" was added
    doc->cancel();
    EXPECT_EQ(doc->depth(), depth);
    EXPECT_EQ(doc->material(), material);
    EXPECT_EQ(doc->materials(), materials);
    EXPECT_TRUE(*doc->geometry() == geometry);
    EXPECT_FALSE(doc->can_undo());
}
