// Re-rendering: a painted result written as an EPix keeps the depth and materials with the
// canvas as its colour, so a second pass (the paper's pen and ink over a painted picture) reads
// the painting, not the original rendering.
#include "capriccio/io/load.h"
#include "cli_test_support.h"
#include "test_support.h"

#include <set>

using namespace capriccio;

TEST(CliSecondPass, APaintedEpixIsTheInputOfTheNextPass) {
    using test::quoted;
    using test::run_cli;
    const auto dir = test::scratch_dir("second-pass");
    const auto city = (dir / "city.epix.exr").string(),
               painted = (dir / "painted.epix.exr").string(),
               inked = (dir / "inked.epix.exr").string();
    ASSERT_EQ(run_cli("sample city --size 160,100 -o " + quoted(city)).exit_code, 0);
    // First pass: the street painted black.
    auto r = run_cli("fill " + quoted(city) + " -o " + quoted(painted) +
                     " --colour 0,0,0 --lock material --at 80,95");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const EPix before = load_epix(city), after = load_epix(painted);
    EXPECT_TRUE(after.depth == before.depth);
    EXPECT_TRUE(after.material == before.material);
    EXPECT_EQ(after.materials, before.materials);
    EXPECT_FALSE(after.colour == before.colour);
    // Second pass: pen and ink of the painted picture. Its black street takes ink everywhere,
    // though the original street was a mid grey that the screen would half ink.
    r = run_cli("fill " + quoted(painted) + " -o " + quoted(inked) +
                " --effect threshold --colour 0,0,0");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const EPix ink = load_epix(inked);
    const std::uint32_t street = before.material.at(80, 95);
    std::size_t street_pixels = 0;
    std::set<float> values;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            values.insert(ink.colour.at(x, y).g);
            if (before.material.at(x, y) == street && after.colour.at(x, y).a == 1.0f) {
                ++street_pixels;
                ASSERT_EQ(ink.colour.at(x, y).g, 0.0f) << x << "," << y;
            }
        }
    EXPECT_GT(street_pixels, 500u);
    EXPECT_EQ(values.size(), 2u) << "pen and ink has two tones";
}
