// Recipes: the history as a file that replays to the same canvas, lands on the same surfaces of a
// render from another camera, and refuses broken files with one line that says where.
#include "capriccio/core/error.h"
#include "capriccio/document/recipe.h"
#include "cli_test_support.h"
#include "effect_test_support.h"
#include "test_support.h"

#include <fmt/format.h>
#include <fstream>
#include <set>

using namespace capriccio;

namespace {

Operation stroke(std::vector<paint::StrokeSample> samples, Rgb colour, paint::LockSpec locks) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.paint.locks = locks;
    op.colour.flat = {colour.r, colour.g, colour.b, 1};
    op.brush = {.radius = 4, .hardness = 1};
    op.samples = std::move(samples);
    op.seed = 7;
    return op;
}

/// A short history with every kind of step.
void paint_history(Document& d) {
    d.apply(stroke({{.x = 20, .y = 60}, {.x = 120, .y = 70, .pressure = 0.5f}}, {1, 0, 0},
                   {.material = true}));
    Operation cp;
    cp.kind = OperationKind::Checkpoint;
    cp.name = "red";
    d.apply(cp);
    d.apply(test::effect_fill("colour", {{"pick_up", 0.5}}, {0, 0, 1}, paint::PaintMode::Multiply,
                              {.material = true}, 80.5f, 95.5f));
    Operation release;
    release.kind = OperationKind::ReleaseAccumulation;
    d.apply(release);
}

} // namespace

TEST(Recipe, JsonRoundTripAndReplayEqualsTheLiveDocument) {
    auto live = test::sample_document("courtyard", 160, 100);
    paint_history(*live);
    const Recipe recipe = record_recipe(*live);
    ASSERT_EQ(recipe.steps.size(), 4u);
    EXPECT_TRUE(recipe.steps[0].sample_world[0].has_value());
    EXPECT_FALSE(recipe.steps[2].fill_material.empty());
    const Recipe back = parse_recipe(recipe_json(recipe), "r.json");
    EXPECT_EQ(back, recipe);

    auto fresh = test::sample_document("courtyard", 160, 100);
    apply_recipe(back, *fresh, RecipeAnchor::Image);
    EXPECT_TRUE(fresh->canvas() == live->canvas());
    EXPECT_EQ(fresh->operations(), live->operations());
}

// Recorded on the perspective courtyard, replayed on its orthographic render: the strokes and
// fills land on the surfaces (materials) they touched, though every pixel position differs.
TEST(Recipe, WorldAnchoredStepsLandOnTheSameSurfacesFromAnotherCamera) {
    auto persp = test::sample_document("courtyard", 240, 150);
    auto ortho = std::make_unique<Document>(
        render_sample_scene("courtyard", {.width = 240, .height = 150, .orthographic = true}));
    attach_geometry(*ortho);
    // A material-locked stroke along a row of the perspective view, on its first material.
    const int y = 110;
    std::vector<paint::StrokeSample> samples;
    for (int x = 60; x <= 180; x += 10)
        samples.push_back({.x = float(x) + 0.5f, .y = float(y) + 0.5f});
    const std::uint32_t id = persp->material().at(60, y);
    ASSERT_NE(id, 0u);
    const std::string name = persp->input().materials.entry(id).name;
    Recipe recipe;
    const Operation op = stroke(samples, {0, 1, 0}, {.material = true});
    record_step(recipe, *persp, op);
    persp->apply(op);

    const std::vector<Operation> placed = place_recipe(recipe, *ortho, RecipeAnchor::World);
    ASSERT_EQ(placed.size(), 1u);
    std::size_t moved = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
        moved += placed[0].samples[i].x != samples[i].x || placed[0].samples[i].y != samples[i].y;
    EXPECT_GT(moved, samples.size() / 2) << "the other camera sees the points elsewhere";
    apply_recipe(recipe, *ortho, RecipeAnchor::World);
    std::set<std::string> painted;
    std::size_t count = 0;
    for (int py = 0; py < 150; ++py)
        for (int px = 0; px < 240; ++px)
            if (!(ortho->canvas().at(px, py) == ortho->input().colour.at(px, py))) {
                ++count;
                painted.insert(
                    ortho->input().materials.name_or_placeholder(ortho->material().at(px, py)));
            }
    EXPECT_GT(count, 100u);
    EXPECT_EQ(painted, std::set<std::string>{name});
}

TEST(Recipe, AFillFindsItsMaterialByNameWhenThePixelHasAnother) {
    auto d = test::sample_document("boxes", 96, 64);
    Recipe recipe;
    const Operation fill = test::effect_fill("colour", {}, {0, 1, 0}, paint::PaintMode::Gouache,
                                             {.material = true}, 48.5f, 62.5f);
    record_step(recipe, *d, fill);
    const std::string ground = recipe.steps[0].fill_material;
    // Replayed as if the model had moved: the recorded pixel is now elsewhere (the sky).
    recipe.steps[0].op.fill_x = 48.5f;
    recipe.steps[0].op.fill_y = 0.5f;
    const std::vector<Operation> placed = place_recipe(recipe, *d, RecipeAnchor::Image);
    const int x = int(placed[0].fill_x), y = int(placed[0].fill_y);
    EXPECT_EQ(d->input().materials.name_or_placeholder(d->material().at(x, y)), ground);
}

TEST(Recipe, BrokenRecipesGiveOneLineThatSaysWhere) {
    auto d = test::sample_document("boxes", 96, 64);
    paint_history(*d);
    const std::string good = recipe_json(record_recipe(*d));
    auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? t : t.replace(at, from.size(), to);
    };
    const std::pair<std::string, std::string> cases[] = {
        {good.substr(0, good.size() / 3), "not valid JSON"},
        {"{\"steps\": []}", "not a Capriccio recipe"},
        {"{\"capriccio_recipe\": 2, \"steps\": []}", "newer than this Capriccio"},
        {with("\"op\": \"stroke\"", "\"op\": \"smudge\""), "steps[0].op: expected stroke"},
        {with("\"radius\": 4.0", "\"radius\": -4"), "steps[0].brush.radius"},
        {with("\"effect\": \"colour\"", "\"effect\": \"nonesuch\""), "no effect named"},
        {with("\"pick_up\": 0.5", "\"pick_up\": 9"), "'pick_up' must be in [0, 1]"},
        {with("\"name\": \"red\"", "\"name\": \"\""), "steps[1].name: a checkpoint needs a name"},
        {with("\"at\": [", "\"at\": [\"x\", "), "steps[2].at"},
    };
    for (const auto& [text, expected] : cases) {
        std::string m;
        try {
            parse_recipe(text, "r.json");
        } catch (const FormatError& e) {
            m = e.what();
        }
        EXPECT_NE(m.find(expected), std::string::npos) << "got: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
}

TEST(Recipe, TheCommandLineRecordsFillsAndAppliesThemToFramesOfASequence) {
    using test::quoted;
    using test::run_cli;
    const auto dir = test::scratch_dir("recipe-cli");
    for (int f = 1; f <= 2; ++f) {
        const auto frame = dir / fmt::format("frame.{:04d}.epix.exr", f);
        ASSERT_EQ(run_cli("sample boxes --size 96,64 --seed " + std::to_string(f) + " -o " +
                          quoted(frame.string()))
                      .exit_code,
                  0);
    }
    const auto recipe = dir / "r.json";
    const auto first = dir / "frame.0001.epix.exr";
    auto r =
        run_cli("fill " + quoted(first.string()) + " -o " + quoted((dir / "a.png").string()) +
                " --colour 0,1,0 --lock material --at 48,62 --record " + quoted(recipe.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_cli("apply " + quoted((dir / "frame.%04d.epix.exr").string()) + " " +
                quoted(recipe.string()) + " -o " + quoted((dir / "out.%04d.png").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "out.0001.png"));
    EXPECT_TRUE(std::filesystem::exists(dir / "out.0002.png"));
    r = run_cli("apply " + quoted(first.string()) + " " + quoted((dir / "absent.json").string()) +
                " -o " + quoted((dir / "x.png").string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("absent.json"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}
