// Recipes with the modelling steps: cut-outs (referred to by their picture's file, relative to
// the recipe, the shipped ones by name) and z-buffer strokes replay to the very bytes the live
// document has, land on the same surfaces from another camera, and refuse broken references.
#include "capriccio/core/error.h"
#include "capriccio/document/recipe.h"
#include "capriccio/io/image_export.h"
#include "capriccio/model/cutout_art.h"
#include "cli_test_support.h"
#include "model_test_support.h"
#include "test_support.h"

#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

/// Ground pixels of the 320 × 200 courtyard (depth_brush_test.cpp finds them the same).
constexpr glm::dvec2 kGround[] = {{60.5, 195.5}, {260.5, 185.5}, {160.5, 150.5}};

Operation place(const model::Cutout& cutout, glm::dvec2 at) {
    Operation op;
    op.kind = OperationKind::PlaceCutout;
    op.cutout = cutout;
    op.placement = {.x = float(at.x), .y = float(at.y)};
    return op;
}

Operation depth_stroke(model::DepthBrushMode mode, std::vector<paint::StrokeSample> samples) {
    Operation op;
    op.kind = OperationKind::DepthStroke;
    op.depth_stroke = {.mode = mode, .radius = 5};
    op.samples = std::move(samples);
    op.seed = 3;
    return op;
}

/// A picture file of the project's tree, and the cut-out read back from it.
model::Cutout tree_from_file(const std::filesystem::path& file) {
    std::filesystem::create_directories(file.parent_path());
    save_display_image(model::make_cutout_art("tree", 96).image, file, true);
    return model::load_cutout(file, "Tree", 6.0);
}

/// Every kind of modelling step (the z-buffer strokes first, on the bare ground), and a stroke
/// locked to a material one of them made.
void model_history(Document& d, const model::Cutout& tree) {
    Operation plane = depth_stroke(model::DepthBrushMode::NewPlane,
                                   {{.x = 60.5f, .y = 175.5f}, {.x = 90.5f, .y = 170.5f}});
    plane.depth_stroke.plane_points = {kGround[0], kGround[1]};
    plane.depth_stroke.material = "Screen";
    d.apply(plane);
    Operation ruin = depth_stroke(model::DepthBrushMode::Background,
                                  {{.x = 230.5f, .y = 60.5f}, {.x = 250.5f, .y = 70.5f}});
    ruin.depth_stroke.exposed = model::ExposedColour::Background;
    d.apply(ruin);
    Operation a = place(tree, kGround[2]);
    a.placement.shadow_light = glm::dvec3(0.3, -0.5, 0.8);
    d.apply(a);
    Operation b = place(model::make_cutout_art("person", 64), kGround[1]);
    b.placement.colour = model::CutoutColour::Tinted;
    b.placement.scale = 1.25;
    b.colour.flat = {0.2f, 0.4f, 0.9f, 1};
    d.apply(b);
    Operation paint;
    paint.kind = OperationKind::Stroke;
    paint.paint.locks = {.material = true};
    paint.colour.flat = {1, 0.8f, 0, 1};
    paint.brush = {.radius = 6, .hardness = 1};
    paint.samples = {{.x = 75.5f, .y = 172.5f}, {.x = 85.5f, .y = 172.5f}};
    d.apply(paint);
}

void expect_same_model(const Document& a, const Document& b) {
    EXPECT_TRUE(a.canvas() == b.canvas());
    EXPECT_TRUE(a.depth() == b.depth());
    EXPECT_TRUE(a.material() == b.material());
    EXPECT_TRUE(a.materials() == b.materials());
    ASSERT_EQ(a.normal().has_value(), b.normal().has_value());
    if (a.normal()) {
        EXPECT_TRUE(*a.normal() == *b.normal());
    }
}

std::string read_all(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST(RecipeModel, CutoutsAndDepthStrokesReplayToTheSameBytes) {
    const auto dir = test::scratch_dir("recipe-model");
    auto live = test::sample_document("courtyard", 320, 200);
    const model::Cutout tree = tree_from_file(dir / "pictures" / "tree.png");
    model_history(*live, tree);
    ASSERT_EQ(live->operations().size(), 5u);

    const auto file = dir / "recipes" / "street.json";
    std::filesystem::create_directories(file.parent_path());
    save_recipe(record_recipe(*live), file);
    const std::string text = read_all(file);
    EXPECT_NE(text.find("\"file\": \"../pictures/tree.png\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"art\": \"person\""), std::string::npos);
    EXPECT_NE(text.find("\"op\": \"depth_stroke\""), std::string::npos);

    const Recipe back = read_recipe(file);
    ASSERT_EQ(back.steps.size(), 5u);
    const std::vector<Operation> ops = live->operations();
    for (std::size_t i = 0; i < ops.size(); ++i) {
        Operation replayed = back.steps[i].op;
        replayed.cutout.source = ops[i].cutout.source; // the path as found from the recipe
        EXPECT_TRUE(replayed == ops[i]) << "step " << i;
    }
    auto fresh = test::sample_document("courtyard", 320, 200);
    apply_recipe(back, *fresh, RecipeAnchor::Image);
    expect_same_model(*fresh, *live);
    // Undo on the replayed document takes the modelling away again, to the input's bytes.
    while (fresh->undo()) {
    }
    EXPECT_TRUE(fresh->depth() == fresh->input().depth);
    EXPECT_TRUE(fresh->canvas() == fresh->input().colour);
}

TEST(RecipeModel, ShippedCutoutsAreReferredToByName) {
    const auto lamp_file = shipped_cutouts_folder() / "lamp.png";
    ASSERT_TRUE(std::filesystem::exists(lamp_file)) << lamp_file;
    auto live = test::sample_document("courtyard", 320, 200);
    const Operation op = place(model::load_cutout(lamp_file, "Street lamp", 4.8), kGround[2]);
    Recipe recipe;
    record_step(recipe, *live, op);
    live->apply(op);
    const std::string text = recipe_json(recipe, test::scratch_dir("recipe-shipped"));
    EXPECT_NE(text.find("\"sample\": \"lamp\""), std::string::npos) << text;
    EXPECT_EQ(text.find("lamp.png"), std::string::npos);
    auto fresh = test::sample_document("courtyard", 320, 200);
    apply_recipe(parse_recipe(text, "r.json"), *fresh, RecipeAnchor::Image);
    expect_same_model(*fresh, *live);
}

// Recorded on the perspective courtyard, replayed on its orthographic render: the cut-out
// stands on the same world point and the z-buffer stroke's samples move with their surfaces.
TEST(RecipeModel, WorldAnchoredModellingLandsOnTheSamePointsFromAnotherCamera) {
    auto persp = test::sample_document("courtyard", 320, 200);
    auto ortho = std::make_unique<Document>(
        render_sample_scene("courtyard", {.width = 320, .height = 200, .orthographic = true}));
    attach_geometry(*ortho);
    Recipe recipe;
    const Operation cut = place(model::make_cutout_art("person", 64), kGround[2]);
    record_step(recipe, *persp, cut);
    persp->apply(cut);
    const std::vector<Operation> placed = place_recipe(recipe, *ortho, RecipeAnchor::World);
    ASSERT_EQ(placed.size(), 1u);
    const int x = int(placed[0].placement.x), y = int(placed[0].placement.y);
    EXPECT_FALSE(x == int(kGround[2].x) && y == int(kGround[2].y)) << "the camera moved";
    const glm::dvec3 recorded = *recipe.steps[0].fill_world;
    const glm::dvec3 there = ortho->input().camera.world_point(
        {placed[0].placement.x, placed[0].placement.y}, ortho->depth().at(x, y));
    const double pixel =
        glm::length(ortho->input().camera.world_point({x + 1.5, y + 0.5}, ortho->depth().at(x, y)) -
                    ortho->input().camera.world_point({x + 0.5, y + 0.5}, ortho->depth().at(x, y)));
    EXPECT_LT(glm::length(there - recorded), 2 * pixel);
    ortho->apply(placed[0]);
    EXPECT_NE(ortho->materials().find("Person"), 0u);
}

TEST(RecipeModel, BrokenCutoutReferencesGiveOneLineThatSaysWhere) {
    const auto dir = test::scratch_dir("recipe-model-broken");
    auto live = test::sample_document("courtyard", 320, 200);
    const model::Cutout tree = tree_from_file(dir / "tree.png");
    Recipe recipe;
    const Operation op = place(tree, kGround[2]);
    record_step(recipe, *live, op);
    Operation ruin = depth_stroke(model::DepthBrushMode::Background, {{.x = 20, .y = 20}});
    record_step(recipe, *live, ruin);
    const std::string good = recipe_json(recipe, dir);
    auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? t : t.replace(at, from.size(), to);
    };
    const std::pair<std::string, std::string> cases[] = {
        {with("\"file\": \"tree.png\"", "\"file\": \"absent.png\""),
         "steps[0].cutout: " + (dir / "absent.png").string() + ": no such cut-out file"},
        {with("\"file\": \"tree.png\"", "\"file\": \"../../etc\""), "steps[0].cutout"},
        {with("\"file\": \"tree.png\"", "\"sample\": \"../x\""), "steps[0].cutout.sample"},
        {with("\"file\": \"tree.png\"", "\"painting\": 1"), "expected the cut-out's \"file\""},
        {with("\"stance\": \"upright\"", "\"stance\": \"hovering\""),
         "steps[0].stance: unknown value \"hovering\""},
        {with("\"scale\": 1.0", "\"scale\": -1"), "steps[0].scale"},
        {with("\"mode\": \"background\"", "\"mode\": \"sideways\""), "steps[1].mode"},
        {with("\"radius\": 5.0", "\"radius\": \"big\""), "steps[1].radius"},
        {with("\"plane_points\": []", "\"plane_points\": [[1, 2], [3], [4, 5]]"),
         "steps[1].plane_points[1]"},
    };
    for (const auto& [text, expected] : cases) {
        std::string m;
        try {
            parse_recipe(text, "r.json", nullptr, dir);
        } catch (const FormatError& e) {
            m = e.what();
        }
        EXPECT_NE(m.find(expected), std::string::npos) << "got: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    // The picture changed since: refused, not replayed with another tree.
    save_display_image(model::make_cutout_art("lamp", 96).image, dir / "tree.png", true);
    try {
        parse_recipe(good, "r.json", nullptr, dir);
        ADD_FAILURE() << "a changed picture was accepted";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("not the one recorded"), std::string::npos)
            << e.what();
    }
    // A cut-out that came from no file cannot be referred to.
    Recipe unfiled;
    record_step(unfiled, *live, place(test::solid_cutout("Board", 8, 8, 1.0), kGround[2]));
    EXPECT_THROW(recipe_json(unfiled, dir), ParameterError);
}

// `paste` and `zbrush` record their steps, and `apply` replays them to the same picture.
TEST(RecipeModel, TheCommandLineRecordsPastesAndDepthStrokes) {
    using test::quoted;
    using test::run_cli;
    const auto dir = test::scratch_dir("recipe-model-cli");
    const auto in = dir / "court.epix.exr";
    ASSERT_EQ(run_cli("sample courtyard --size 320,200 -o " + quoted(in.string())).exit_code, 0);
    // Each verb records into its own recipe; applied to the input, it makes the same picture.
    const std::pair<std::string, std::string> verbs[] = {
        {"paste", "--cutout art:tree --at 160,150"},
        {"zbrush", "--mode background --stroke 230,60,250,70 --radius 5 --exposed background"},
    };
    for (const auto& [verb, flags] : verbs) {
        const auto recipe = dir / (verb + ".json");
        const auto live = dir / (verb + "-live.png"), replayed = dir / (verb + "-replayed.png");
        auto r = run_cli(verb + " " + quoted(in.string()) + " -o " + quoted(live.string()) + " " +
                         flags + " --record " + quoted(recipe.string()));
        ASSERT_EQ(r.exit_code, 0) << r.out;
        r = run_cli("apply " + quoted(in.string()) + " " + quoted(recipe.string()) + " -o " +
                    quoted(replayed.string()));
        ASSERT_EQ(r.exit_code, 0) << r.out;
        EXPECT_EQ(read_all(live), read_all(replayed)) << verb;
        EXPECT_EQ(read_recipe(recipe).steps.size(), 1u);
    }
}
