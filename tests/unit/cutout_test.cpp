// Cut-outs placed at depth: their size follows the perspective, they hide and are hidden by
// the model, they become a material later strokes lock to, and one undo takes them away.
#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/io/image_export.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/cutout_art.h"
#include "model_test_support.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::test;

namespace {

struct Snapshot {
    Plane<Rgba> canvas;
    Plane<float> depth;
    Plane<std::uint32_t> material;
    IdTable materials;
    bool operator==(const Snapshot&) const = default;
};

Snapshot snapshot(const Document& d) {
    return {d.canvas(), d.depth(), d.material(), d.materials()};
}

/// The bottom-most ground pixel of column x above row `below`.
int ground_row(const Document& doc, int x, int below) {
    for (int y = below; y >= 0; --y)
        if (is_ground(doc, x, y))
            return y;
    return -1;
}

} // namespace

TEST(Cutout, SizeInThePictureIsInverseToDepth) {
    auto doc = sample_document("boxes", 960, 600);
    const Rgba magenta{0.9f, 0.1f, 0.9f, 1};
    const model::Cutout cut = solid_cutout("Board", 200, 100, 1.0, magenta); // 2 m by 1 m
    const int x = 816; // a column of open ground from the bottom to the horizon
    const int near_y = ground_row(*doc, x, doc->input().height() - 20);
    ASSERT_GT(near_y, 0);
    const float near_depth = doc->depth().at(x, near_y);
    int far_y = near_y;
    while (far_y > 0 &&
           !(is_ground(*doc, x, far_y) && doc->depth().at(x, far_y) > 1.6f * near_depth))
        --far_y;
    ASSERT_GT(far_y, 0) << "no ground 1.6 times as far in column " << x;

    // The width of the board across its middle, to a fraction of a pixel:
    // each pixel's coverage is read back from how far its colour moved towards the board's.
    auto measure = [&](int y) {
        const Plane<Rgba> before = doc->canvas();
        const Operation op = place(cut, float(x) + 0.5f, float(y) + 0.5f);
        // The row through the board's middle: clear of the ground in front of its foot.
        const model::CutoutFrame f =
            model::cutout_frame(model::model_view(*doc), op.cutout, op.placement);
        const int row =
            int(doc->input().camera.project(f.anchor + f.up * (50.0 * f.units_per_pixel)).y);
        doc->apply(op);
        double width = 0;
        for (int i = 0; i < doc->input().width(); ++i) {
            const Rgba& b = before.at(i, row);
            const Rgba& a = doc->canvas().at(i, row);
            const double moved = std::hypot(a.r - b.r, a.g - b.g, a.b - b.b);
            const double full = std::hypot(magenta.r - b.r, magenta.g - b.g, magenta.b - b.b);
            width += std::clamp(moved / full, 0.0, 1.0);
        }
        const double depth = doc->depth().at(x, row);
        EXPECT_TRUE(doc->undo());
        return std::pair{width, depth};
    };
    const auto [near_w, near_z] = measure(near_y);
    const auto [far_w, far_z] = measure(far_y);
    ASSERT_GT(far_w, 40);
    EXPECT_GT(far_z / near_z, 1.5);
    EXPECT_NEAR((near_w / far_w) / (far_z / near_z), 1.0, 0.02)
        << near_w << " px at " << near_z << ", " << far_w << " px at " << far_z;
}

TEST(Cutout, BehindANearerBoxLeavesEveryBoxPixelUnchanged) {
    auto doc = sample_document("boxes", 480, 300);
    const EPix& in = doc->input();
    const std::uint32_t block = in.objects.find("Block");
    ASSERT_NE(block, 0u);
    const model::Cutout wide = solid_cutout("Hedge", 400, 100, 2.5); // 10 m wide, 2.5 m tall
    // A ground pixel whose cut-out would pass behind the block over many of its pixels.
    int best_x = -1, best_y = -1, best_hidden = 0;
    const model::ModelView view = model::model_view(*doc);
    for (int y = 2; y < in.height(); y += 4)
        for (int x = 2; x < in.width(); x += 4) {
            if (!is_ground(*doc, x, y))
                continue;
            const model::CutoutFrame f =
                model::cutout_frame(view, wide, {.x = float(x) + 0.5f, .y = float(y) + 0.5f});
            const model::WorldPlane card{f.normal, glm::dot(f.normal, f.anchor)};
            int hidden = 0;
            for (int j = f.bounds.y0; j < f.bounds.y1; ++j)
                for (int i = f.bounds.x0; i < f.bounds.x1; ++i) {
                    if (in.object->at(i, j) != block)
                        continue;
                    const double z = model::plane_depth(in.camera, card, i, j);
                    if (!(z > in.depth.at(i, j)))
                        continue;
                    const glm::dvec3 q = in.camera.pixel_centre_world(i, j, z) - f.anchor;
                    const double u = f.origin_u + glm::dot(q, f.right) / f.units_per_pixel;
                    const double v = f.origin_v - glm::dot(q, f.up) / f.units_per_pixel;
                    hidden += u > 1 && u < 399 && v > 1 && v < 99;
                }
            if (hidden > best_hidden) {
                best_hidden = hidden;
                best_x = x;
                best_y = y;
            }
        }
    ASSERT_GT(best_hidden, 200) << "no ground pixel behind the block";
    const Snapshot before = snapshot(*doc);
    doc->apply(place(wide, float(best_x) + 0.5f, float(best_y) + 0.5f));
    int box_pixels = 0;
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x)
            if (in.object->at(x, y) == block) {
                ++box_pixels;
                ASSERT_EQ(doc->canvas().at(x, y), before.canvas.at(x, y)) << x << "," << y;
                ASSERT_EQ(doc->depth().at(x, y), before.depth.at(x, y)) << x << "," << y;
                ASSERT_EQ(doc->material().at(x, y), before.material.at(x, y)) << x << "," << y;
            }
    EXPECT_GT(box_pixels, 0);
    EXPECT_GT(count_material(*doc, doc->materials().find("Hedge")), 500); // seen elsewhere
}

TEST(Cutout, ALaterCutoutIsHiddenByAnEarlierNearerOne) {
    auto doc = sample_document("boxes", 480, 300);
    const int x = 240;
    const int near_y = ground_row(*doc, x, doc->input().height() - 10);
    ASSERT_GT(near_y, 30);
    doc->apply(place(solid_cutout("Near", 100, 100, 3.0), float(x), float(near_y)));
    const std::uint32_t near_id = doc->materials().find("Near");
    const int near_pixels = count_material(*doc, near_id);
    ASSERT_GT(near_pixels, 1000);
    // Beside it and farther back, on ground the near one does not cover: wide enough to pass
    // behind it.
    const int far_x = x + 70;
    const int far_y = ground_row(*doc, far_x, near_y - 25);
    ASSERT_GT(far_y, 0);
    ASSERT_GT(doc->depth().at(far_x, far_y), doc->depth().at(x, near_y) + 1.0f);
    const model::Cutout far = solid_cutout("Far", 200, 100, 3.0, {0.1f, 0.3f, 0.9f, 1});
    const model::CutoutFrame frame =
        model::cutout_frame(model::model_view(*doc), far, {.x = float(far_x), .y = float(far_y)});
    int overlap = 0; // near pixels inside the far one's picture rectangle
    for (int j = frame.bounds.y0; j < frame.bounds.y1; ++j)
        for (int i = frame.bounds.x0; i < frame.bounds.x1; ++i)
            overlap += doc->material().at(i, j) == near_id;
    ASSERT_GT(overlap, 200);
    doc->apply(place(far, float(far_x), float(far_y)));
    const std::uint32_t far_id = doc->materials().find("Far");
    ASSERT_NE(far_id, near_id);
    EXPECT_EQ(count_material(*doc, near_id), near_pixels); // not one pixel of it painted over
    EXPECT_GT(count_material(*doc, far_id), 500);          // but the far one is placed
}

TEST(Cutout, AMaterialLockedStrokePaintsOnlyTheCutout) {
    auto doc = sample_document("courtyard", 480, 300);
    const int x = 240;
    const int y = ground_row(*doc, x, doc->input().height() - 30);
    ASSERT_GT(y, 0);
    doc->apply(place(solid_cutout("Statue", 60, 120, 2.5), float(x), float(y)));
    const std::uint32_t id = doc->materials().find("Statue");
    ASSERT_GT(count_material(*doc, id), 200);
    const Plane<Rgba> before = doc->canvas();
    Operation stroke;
    stroke.kind = OperationKind::Stroke;
    stroke.paint.locks.material = true;
    stroke.colour.flat = {0, 1, 0, 1};
    stroke.brush = {.radius = 60, .hardness = 1};
    stroke.samples = {{.x = float(x), .y = float(y) - 10}, {.x = float(x) + 1, .y = float(y) - 12}};
    doc->apply(stroke);
    int changed_on = 0;
    for (int j = 0; j < doc->input().height(); ++j)
        for (int i = 0; i < doc->input().width(); ++i) {
            const bool changed = !(doc->canvas().at(i, j) == before.at(i, j));
            if (doc->material().at(i, j) != id) {
                ASSERT_FALSE(changed) << i << "," << j;
            }
            changed_on += changed;
        }
    EXPECT_GT(changed_on, 100);
}

TEST(Cutout, UndoRestoresColourDepthMaterialAndNamesExactly) {
    auto doc = sample_document("city", 320, 200);
    const Snapshot before = snapshot(*doc);
    const Plane<std::uint32_t> planes_before = doc->geometry()->plane_id;
    const int y = ground_row(*doc, 160, 190);
    ASSERT_GT(y, 0);
    doc->apply(place(model::make_cutout_art("tree", 128), 160, float(y)));
    const Snapshot after = snapshot(*doc);
    EXPECT_FALSE(after == before);
    EXPECT_EQ(doc->materials().size(), before.materials.size() + 1);
    ASSERT_TRUE(doc->undo());
    EXPECT_TRUE(snapshot(*doc) == before);
    EXPECT_EQ(doc->geometry()->plane_id, planes_before);
    ASSERT_TRUE(doc->redo());
    EXPECT_TRUE(snapshot(*doc) == after);
    // Replay from the operations gives the same bytes: the cut-out's pixels travel with it.
    const Document again = doc->replayed();
    EXPECT_TRUE(snapshot(again) == after);
}

TEST(Cutout, TransparentPasteChangesOnlyTheMaterial) {
    auto doc = sample_document("boxes", 320, 200);
    const Snapshot before = snapshot(*doc);
    const int y = ground_row(*doc, 160, 190);
    Operation op = place(solid_cutout("Model", 50, 50, 2.0), 160, float(y));
    op.placement.colour = model::CutoutColour::Transparent;
    doc->apply(op);
    EXPECT_EQ(doc->canvas(), before.canvas);
    EXPECT_EQ(doc->depth(), before.depth);
    EXPECT_GT(count_material(*doc, doc->materials().find("Model")), 100);
}

TEST(Cutout, TintedCutoutTakesTheCurrentColourAndFlatOneLiesOnItsWall) {
    auto doc = sample_document("boxes", 320, 200);
    const EPix& in = doc->input();
    const std::uint32_t brick = in.materials.find("Brick");
    ASSERT_NE(brick, 0u);
    // A pixel in the middle of a brick wall: a poster lies on it.
    int px = -1, py = -1;
    for (int y = 0; y < in.height() && px < 0; ++y)
        for (int x = 0; x < in.width(); ++x)
            if (in.material.at(x, y) == brick && x > 2 && y > 2 &&
                in.material.at(x - 3, y - 3) == brick && in.material.at(x + 3, y + 3) == brick &&
                doc->geometry()->plane_id.at(x, y) != 0) {
                px = x;
                py = y + 3;
                break;
            }
    ASSERT_GE(px, 0);
    model::Cutout grey = solid_cutout("Poster", 10, 10, 0.5, {0.5f, 0.5f, 0.5f, 1});
    grey.origin = {0.5, 0.5}; // hung by its centre
    Operation op = place(grey, float(px) + 0.5f, float(py) + 0.5f, model::CutoutStance::Flat);
    op.placement.colour = model::CutoutColour::Tinted;
    op.colour.flat = {1, 0, 0, 1};
    const float wall_depth = in.depth.at(px, py);
    doc->apply(op);
    const Rgba c = doc->canvas().at(px, py);
    EXPECT_NEAR(c.r, 0.5f, 1e-3f);
    EXPECT_NEAR(c.g, 0.0f, 1e-3f);
    EXPECT_EQ(doc->material().at(px, py), doc->materials().find("Poster"));
    EXPECT_LT(doc->depth().at(px, py), wall_depth);
    // Lifted 0.1 % of its depth along the wall's normal: a little more along an oblique ray.
    EXPECT_NEAR(doc->depth().at(px, py), wall_depth, 4e-3 * wall_depth);
}

TEST(Cutout, BadInputIsAClearErrorAndLeavesTheDocumentUnchanged) {
    auto doc = sample_document("boxes", 320, 200);
    const Snapshot before = snapshot(*doc);
    EXPECT_THROW(model::load_cutout("/nonexistent/tree.png", "", 8), FileError);
    const auto broken = std::filesystem::temp_directory_path() / "capriccio-broken-cutout.png";
    {
        std::ofstream out(broken);
        out << "this is not a png";
    }
    EXPECT_THROW(model::load_cutout(broken, "", 8), FileError);
    std::filesystem::remove(broken);

    const model::Cutout ok = solid_cutout("Ok", 10, 20, 1.75);
    // Sky pixel: the top-left corner of the boxes scene.
    ASSERT_FALSE(doc->input().has_surface(0, 0));
    EXPECT_THROW(doc->apply(place(ok, 0.5f, 0.5f)), ParameterError);
    model::Cutout zero = ok;
    zero.height_m = 0;
    const int y = ground_row(*doc, 160, 190);
    EXPECT_THROW(doc->apply(place(zero, 160, float(y))), ParameterError);
    EXPECT_THROW(doc->apply(place(ok, -5, 10)), ParameterError);
    Operation empty = place(ok, 160, float(y));
    empty.cutout.image = Plane<Rgba>(4, 4, Rgba{0, 0, 0, 0});
    EXPECT_THROW(doc->apply(empty), ParameterError);
    EXPECT_TRUE(snapshot(*doc) == before);
    EXPECT_FALSE(doc->can_undo());
}

TEST(Cutout, PreviewShowsThePlacementAndChangesNothing) {
    auto doc = sample_document("boxes", 320, 200);
    const Snapshot before = snapshot(*doc);
    const int y = ground_row(*doc, 160, 190);
    const Operation op = place(model::make_cutout_art("person", 256), 160, float(y));
    Plane<Rgba> preview(320, 200, Rgba{0, 0, 0, 0});
    model::render_cutout_preview(model::model_view(*doc), op.cutout, op.placement, {1, 1, 1},
                                 preview, Rect::of_size(320, 200));
    EXPECT_TRUE(snapshot(*doc) == before);
    doc->apply(op);
    EXPECT_EQ(preview, doc->canvas()); // what the preview shows is what is committed
}

TEST(Cutout, KeyColourFromTheTopLeftPixelWithoutAlpha) {
    Plane<Rgba> picture(8, 8, Rgba{0, 1, 0, 1}); // green screen
    for (int y = 2; y < 8; ++y)
        for (int x = 3; x < 5; ++x)
            picture.at(x, y) = {0.5f, 0.2f, 0.1f, 1};
    const auto path = std::filesystem::temp_directory_path() / "capriccio-key-cutout.png";
    save_display_image(picture, path);
    const model::Cutout c = model::load_cutout(path, "Pole", 3.0);
    std::filesystem::remove(path);
    EXPECT_EQ(c.name, "Pole");
    EXPECT_EQ(c.image.at(0, 0).a, 0.0f);
    EXPECT_EQ(c.image.at(7, 1).a, 0.0f);
    EXPECT_EQ(c.image.at(3, 5).a, 1.0f);
}

TEST(CutoutArt, EachStandsOnItsOriginAndIsTransparentAround) {
    for (const std::string& name : model::cutout_art_names()) {
        const model::Cutout c = model::make_cutout_art(name, 256);
        EXPECT_EQ(c.image.height(), 256);
        EXPECT_GT(c.height_m, 1.0) << name;
        // Corners empty, something opaque at the foot (bottom row near the origin).
        EXPECT_EQ(c.image.at(0, 0).a, 0.0f) << name;
        EXPECT_EQ(c.image.at(c.image.width() - 1, 0).a, 0.0f) << name;
        const int ox = int(c.origin.x * c.image.width()), reach = c.image.width() / 5;
        float foot = 0; // a person stands on two feet either side of the origin
        for (int x = std::max(0, ox - reach); x < std::min(c.image.width(), ox + reach); ++x)
            foot = std::max(foot, c.image.at(x, c.image.height() - 2).a);
        EXPECT_GT(foot, 0.9f) << name;
        EXPECT_EQ(model::make_cutout_art(name, 256), c) << name << " is deterministic";
    }
    EXPECT_THROW(model::make_cutout_art("dragon"), ParameterError);
}
