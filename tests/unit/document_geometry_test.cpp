// Plane and orientation locks on a document, with ids from the real geometry module.
#include "capriccio/document/document_geometry.h"
#include "capriccio/samples/sample_scenes.h"

#include <cstring>
#include <gtest/gtest.h>
#include <set>

using namespace capriccio;

namespace {

/// A stroke along row `y` from x0 to x1 with a locked gouache brush.
Operation locked_stroke(float x0, float x1, float y, paint::LockSpec locks) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.paint.mode = paint::PaintMode::Gouache;
    op.paint.locks = locks;
    op.colour.flat = {1.0f, 0.0f, 0.0f, 1.0f};
    op.brush.radius = 6;
    op.brush.hardness = 1;
    for (int i = 0; i <= 20; ++i) {
        const float t = float(i) / 20.0f;
        op.samples.push_back({.x = x0 + t * (x1 - x0), .y = y, .pressure = 1});
    }
    return op;
}

bool pixel_changed(const Document& d, int x, int y) {
    return std::memcmp(&d.canvas().at(x, y), &d.input().colour.at(x, y), sizeof(Rgba)) != 0;
}

} // namespace

TEST(DocumentGeometry, PlaneLockedStrokeAcrossPlanesPaintsOnlyTheFirst) {
    Document doc(render_sample_scene("boxes", {.width = 320, .height = 200}));
    const Geometry& g = *attach_geometry(doc); // the document keeps it
    // Find a row that crosses at least two planes, and start the stroke on the first.
    for (int y = 190; y > 10; y -= 5) {
        std::set<std::uint32_t> planes;
        int start = -1;
        for (int x = 20; x < 300; ++x) {
            const std::uint32_t p = g.plane_id.at(x, y);
            if (p != 0 && start < 0)
                start = x;
            if (p != 0)
                planes.insert(p);
        }
        if (planes.size() < 2 || start < 0)
            continue;
        const std::uint32_t first = g.plane_id.at(start + 3, y);
        if (first == 0)
            continue;
        doc.apply(locked_stroke(float(start + 3), 300.0f, float(y) + 0.5f, {.plane = true}));
        std::size_t painted = 0;
        for (int py = 0; py < 200; ++py)
            for (int px = 0; px < 320; ++px) {
                if (!pixel_changed(doc, px, py))
                    continue;
                ++painted;
                EXPECT_EQ(g.plane_id.at(px, py), first) << px << "," << py;
            }
        EXPECT_GT(painted, 50u);
        return;
    }
    FAIL() << "no row crosses two planes";
}

TEST(DocumentGeometry, OrientationFillPaintsEveryPlaneFacingThatWayAndNoOther) {
    Document doc(render_sample_scene("boxes", {.width = 320, .height = 200}));
    const Geometry& g = *attach_geometry(doc); // the document keeps it
    // The bottom centre is the ground, facing up like the tops of the boxes.
    const int x = 160, y = 195;
    const std::uint16_t up = g.orientation_at(x, y);
    ASSERT_NE(up, 0);
    Operation fill;
    fill.kind = OperationKind::Fill;
    fill.paint.locks = {.orientation = true};
    fill.colour.flat = {0.0f, 0.0f, 1.0f, 1.0f};
    fill.fill_x = float(x) + 0.5f;
    fill.fill_y = float(y) + 0.5f;
    doc.apply(fill);
    std::set<std::uint32_t> planes_painted;
    for (int py = 0; py < 200; ++py)
        for (int px = 0; px < 320; ++px) {
            const bool facing = g.orientation_at(px, py) == up;
            EXPECT_EQ(pixel_changed(doc, px, py), facing) << px << "," << py;
            if (facing)
                planes_painted.insert(g.plane_id.at(px, py));
        }
    EXPECT_GE(planes_painted.size(), 2u) << "box tops and ground share the orientation";
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(std::memcmp(doc.canvas().data(), doc.input().colour.data(),
                          doc.canvas().size() * sizeof(Rgba)),
              0);
}
