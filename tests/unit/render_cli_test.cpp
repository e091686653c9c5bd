// `capriccio render` as a user runs it: a model in, an EPix out with its camera and material
// names; progress on the way; one clear line and a non-zero exit for bad models.
#include "capriccio/io/epix_file.h"
#include "capriccio/io/load.h"
#include "cli_test_support.h"
#include "render_test_support.h"
#include "test_support.h"

#include <cmath>

using namespace capriccio;
using namespace capriccio::test;

TEST(RenderCli, RendersTheInteriorSample) {
    CAPRICCIO_REQUIRE_GL();
    const auto dir = scratch_dir("render-cli");
    const auto out = dir / "interior.epix.exr";
    const auto model = std::filesystem::path(CAPRICCIO_SOURCE_DIR) / "samples/models/interior.obj";
    const CliResult r =
        run_cli("render " + quoted(model.string()) + " -o " + quoted(out.string()) +
                " --size 160x100 --eye 1,0.6,1.6 --target 4,6,1 --fov 70 --sun 100,30 --shadows");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("loading"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("shadow map"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("wrote"), std::string::npos) << r.out;
    const EPix e = load_epix(out);
    EXPECT_EQ(e.width(), 160);
    EXPECT_EQ(e.height(), 100);
    EXPECT_NE(e.materials.find("Oak floor"), 0u);
    EXPECT_NE(e.materials.find("Plaster"), 0u);
    EXPECT_EQ(e.units.up_axis, 'Z');
    // The eye is where it was asked for; inside the room every surface is within its 6 × 8 m
    // (planar depth < 11 m), and only the open window shows the sky.
    const glm::dvec3 eye = e.camera.eye();
    EXPECT_NEAR(eye.x, 1.0, 1e-9);
    EXPECT_NEAR(eye.z, 1.6, 1e-9);
    int surface = 0;
    for (float d : e.depth.pixels()) {
        if (std::isfinite(d)) {
            ASSERT_GT(d, 0.0f);
            ASSERT_LT(d, 11.0f);
            ++surface;
        }
    }
    EXPECT_GT(surface, 160 * 100 * 8 / 10);
}

TEST(RenderCli, MissingModelIsOneLineAndFails) {
    const CliResult r = run_cli("render /nonexistent/house.obj -o /tmp/never.epix.exr");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("capriccio: /nonexistent/house.obj: no such file"), std::string::npos)
        << r.out;
}

TEST(RenderCli, EmptyModelIsOneLineAndFails) {
    const auto dir = scratch_dir("render-cli-empty");
    write_text(dir / "empty.obj", "# nothing here\n");
    const CliResult r = run_cli("render " + quoted((dir / "empty.obj").string()) + " -o " +
                                quoted((dir / "out.epix.exr").string()));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("capriccio: "), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.epix.exr"));
}

TEST(RenderCli, BadSizeIsAParameterError) {
    const CliResult r = run_cli("render x.obj -o y.epix.exr --size 100");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
}
