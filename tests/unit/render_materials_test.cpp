// Materials and objects of a rendered model: one id per material with the model's names, one
// per placed object; colours from the model; bad models refused with a clear error.
#include "capriccio/core/error.h"
#include "capriccio/render/model.h"
#include "capriccio/render/render_model.h"
#include "render_test_support.h"
#include "test_support.h"

#include <set>

using namespace capriccio;
using namespace capriccio::render;

namespace {

/// A box of OBJ vertices from (x0, y0, z0) to (x1, y1, z1) in OBJ axes (Y up), as face lines
/// after 8 vertices starting at index `base` + 1.
std::string obj_box(double x0, double y0, double z0, double x1, double y1, double z1, int base) {
    std::string s;
    for (int i = 0; i < 8; ++i)
        s += "v " + std::to_string(i & 1 ? x1 : x0) + " " + std::to_string(i & 2 ? y1 : y0) + " " +
             std::to_string(i & 4 ? z1 : z0) + "\n";
    const int f[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                         {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& q : f)
        s += "f " + std::to_string(base + q[0] + 1) + " " + std::to_string(base + q[1] + 1) + " " +
             std::to_string(base + q[2] + 1) + " " + std::to_string(base + q[3] + 1) + "\n";
    return s;
}

/// Four boxes in a row 10 m north of the origin (world x −4..4), three materials (one used
/// twice) and one material in the library that no face uses.
std::filesystem::path write_row(const std::string& name) {
    const auto dir = test::scratch_dir("render-mat-" + name);
    test::write_text(dir / "row.mtl", "newmtl Red brick\nKd 0.8 0.1 0.1\n"
                                      "newmtl Green paint\nKd 0.1 0.8 0.1\n"
                                      "newmtl Unused\nKd 1 1 1\n"
                                      "newmtl Blue glass\nKd 0.1 0.1 0.8\n");
    std::string obj = "mtllib row.mtl\n";
    const char* mats[4] = {"Red brick", "Green paint", "Blue glass", "Red brick"};
    for (int i = 0; i < 4; ++i) {
        obj += "o block_" + std::to_string(i + 1) + "\nusemtl " + mats[i] + "\n";
        obj += obj_box(-4 + 2 * i + 0.1, -1, -11, -4 + 2 * i + 1.9, 1, -10, 8 * i);
    }
    test::write_text(dir / "row.obj", obj);
    return dir / "row.obj";
}

} // namespace

TEST(RenderMaterials, OneIdPerMaterialWithItsName) {
    const Model model = load_model(write_row("load"));
    ASSERT_EQ(model.materials.size(), 3u); // "Unused" is left out
    std::set<std::string> names;
    for (const auto& m : model.materials)
        names.insert(m.name);
    EXPECT_EQ(names, (std::set<std::string>{"Red brick", "Green paint", "Blue glass"}));
    EXPECT_EQ(model.objects.size(), 4u);
    EXPECT_EQ(model.triangles, 4u * 12u);
}

TEST(RenderMaterials, PixelsCarryTheirMaterialAndObject) {
    CAPRICCIO_REQUIRE_GL();
    const Model model = load_model(write_row("render"));
    RenderSettings s;
    s.camera = Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 60, 240, 80);
    const EPix e = render_model(model, s);
    ASSERT_EQ(e.materials.size(), 3u);
    ASSERT_EQ(e.objects.size(), 4u);
    const char* want[4] = {"Red brick", "Green paint", "Blue glass", "Red brick"};
    std::set<std::uint32_t> ids;
    for (int i = 0; i < 4; ++i) {
        // The centre of box i, projected.
        const glm::dvec3 p = e.camera.project({-3 + 2 * i, 10, 0});
        const int x = int(p.x), y = int(p.y);
        const std::uint32_t m = e.material.at(x, y);
        EXPECT_EQ(e.materials.name_or_placeholder(m), want[i]) << "box " << i;
        EXPECT_EQ(e.objects.name_or_placeholder(e.object->at(x, y)),
                  "block_" + std::to_string(i + 1));
        ids.insert(m);
        const Rgba c = e.colour.at(x, y);
        const float channel[3] = {c.r, c.g, c.b};
        const int dominant = i == 3 ? 0 : i; // red, green, blue, red
        for (int k = 0; k < 3; ++k) {
            if (k != dominant) {
                EXPECT_GT(channel[dominant], 2 * channel[k]) << "box " << i;
            }
        }
        EXPECT_EQ(c.a, 1.0f);
    }
    EXPECT_EQ(ids.size(), 3u); // the two red boxes share one id
    // Above the boxes is background: no material, infinite depth.
    const glm::dvec3 gap = e.camera.project({-2, 10, 3});
    EXPECT_EQ(e.material.at(int(gap.x), int(gap.y)), 0u);
    EXPECT_TRUE(std::isinf(e.depth.at(int(gap.x), int(gap.y))));
}

TEST(RenderMaterials, MissingFileIsAFileError) {
    EXPECT_THROW(load_model("/nonexistent/model.obj"), FileError);
}

TEST(RenderMaterials, GarbageIsAFormatError) {
    const auto dir = test::scratch_dir("render-garbage");
    test::write_text(dir / "junk.3ds", "this is not a 3ds file at all");
    try {
        load_model(dir / "junk.3ds");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("junk.3ds"), std::string::npos) << e.what();
    }
}

TEST(RenderMaterials, ModelWithoutTrianglesIsAFormatError) {
    const auto dir = test::scratch_dir("render-empty");
    test::write_text(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2 3\n");
    try {
        load_model(dir / "lines.obj");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
    }
}

TEST(RenderMaterials, TexturesAreFoundIgnoringCaseAndExtension) {
    const auto dir = test::scratch_dir("render-textures");
    std::filesystem::create_directories(dir / "maps");
    test::write_text(dir / "kamen.jpg", "x");
    test::write_text(dir / "maps" / "Brick.png", "x");
    test::write_text(dir / "Facade1.jpg", "x");
    EXPECT_EQ(find_texture(dir, "KAMEN.JPG"), dir / "kamen.jpg");
    EXPECT_EQ(find_texture(dir, "MAPS\\brick.PNG"), dir / "maps" / "Brick.png");
    // An exporter's absolute path of a .png later saved beside the model as .jpg.
    EXPECT_EQ(find_texture(dir, "..\\..\\Textures\\Sources\\Facade1.png"), dir / "Facade1.jpg");
    EXPECT_TRUE(find_texture(dir, "missing.png").empty());
}
