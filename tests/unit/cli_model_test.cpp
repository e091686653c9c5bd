// The modelling verbs end to end: `cutouts` writes the project's entourage, `paste` places one
// into a sample scene's model, `zbrush` demolishes part of it, and bad input is one clear line.
#include "capriccio/io/load.h"
#include "cli_test_support.h"
#include "model_test_support.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

using namespace capriccio;
using test::quoted;
using test::run_cli;

TEST(CliModel, CutoutsPasteAndZbrushWorkEndToEnd) {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio-cli-model";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string scene = (dir / "boxes.epix.exr").string();
    ASSERT_EQ(run_cli("sample boxes --size 160,100 -o " + quoted(scene)).exit_code, 0);
    const auto art = run_cli("cutouts --height 128 -o " + quoted((dir / "art").string()));
    ASSERT_EQ(art.exit_code, 0) << art.out;
    ASSERT_TRUE(std::filesystem::exists(dir / "art" / "person.png"));
    ASSERT_TRUE(std::filesystem::exists(dir / "art" / "cutouts.json"));

    const EPix input = load_epix(scene);
    int gx = 80, gy = input.height() - 1;
    while (gy > 0 && input.materials.name_or_placeholder(input.material.at(gx, gy)) != "Paving")
        --gy;
    ASSERT_GT(gy, 0);
    const std::string pasted = (dir / "pasted.epix.exr").string();
    // No --height: the index beside the picture gives it.
    const auto paste = run_cli("paste " + quoted(scene) + " -o " + quoted(pasted) + " --cutout " +
                               quoted((dir / "art" / "person.png").string()) + " --at " +
                               std::to_string(gx) + "," + std::to_string(gy));
    ASSERT_EQ(paste.exit_code, 0) << paste.out;
    const EPix placed = load_epix(pasted);
    const std::uint32_t person = placed.materials.find("Person");
    ASSERT_NE(person, 0u);
    int pixels = 0;
    for (int y = 0; y < placed.height(); ++y)
        for (int x = 0; x < placed.width(); ++x)
            if (placed.material.at(x, y) == person) {
                ++pixels;
                EXPECT_LE(placed.depth.at(x, y), input.depth.at(x, y));
            }
    EXPECT_GT(pixels, 10);

    const std::string ruin = (dir / "ruin.epix.exr").string();
    const auto z = run_cli("zbrush " + quoted(pasted) + " -o " + quoted(ruin) +
                           " --mode background --radius 3 --stroke " + std::to_string(gx) + "," +
                           std::to_string(gy - 4));
    ASSERT_EQ(z.exit_code, 0) << z.out;
    const EPix demolished = load_epix(ruin);
    EXPECT_FALSE(demolished.has_surface(gx, gy - 4));
    EXPECT_EQ(demolished.material.at(gx, gy - 4), 0u);

    const auto missing = run_cli("paste " + quoted(scene) + " -o " + quoted(pasted) +
                                 " --cutout /nonexistent/tree.png --height 8 --at 80,90");
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.out.find("/nonexistent/tree.png"), std::string::npos) << missing.out;
    const auto sky =
        run_cli("paste " + quoted(scene) + " -o " + quoted(pasted) + " --cutout art:tree --at 0,0");
    EXPECT_NE(sky.exit_code, 0);
    EXPECT_NE(sky.out.find("nothing to stand on"), std::string::npos) << sky.out;
    const auto zero = run_cli("paste " + quoted(scene) + " -o " + quoted(pasted) +
                              " --cutout art:tree --height 0 --at 80,90");
    EXPECT_NE(zero.exit_code, 0);
    EXPECT_NE(zero.out.find("height"), std::string::npos) << zero.out;
    std::filesystem::remove_all(dir);
}
