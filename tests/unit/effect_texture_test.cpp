// The texture effect and texture images: perspective periods follow the camera, mip-mapping
// averages far planes, paper space keeps its scale, user files load and broken ones are refused.
#include "capriccio/core/error.h"
#include "capriccio/effects/texture.h"
#include "texture_test_support.h"

#include <fstream>

using namespace capriccio;

namespace {

/// The effect's `a` along pixels [x0, x1) of row y.
std::vector<float> amounts(const paint::ColourSource& source, int y, int x0, int x1) {
    std::vector<Rgba> row(std::size_t(x1 - x0));
    source.colour_row(y, x0, x1, row.data());
    std::vector<float> a;
    for (const Rgba& p : row)
        a.push_back(p.a);
    return a;
}

} // namespace

// On the avenue, the screen period of stripes laid in perspective is inversely proportional to
// the depth: the ratio of the periods of two rows equals the ratio of their depths.
TEST(TextureEffect, PerspectivePeriodFollowsTheCamera) {
    auto doc = test::sample_document("city", 640, 400);
    const Geometry& g = *doc->geometry();
    const std::string stripes = test::write_stripes("stripes4", 64, 4);
    auto source = test::make_source(
        *doc, "texture", {{"texture", stripes}, {"size", 4.0}, {"tint", std::string("opacity")}});
    const std::uint32_t ground = g.plane_id.at(320, 399);
    ASSERT_NE(ground, 0u);
    auto period_at = [&](int y, double& depth) {
        const auto [x0, x1] = test::longest_run(g, y, ground);
        depth = doc->depth().at((x0 + x1) / 2, y);
        return x1 - x0 < 100 ? 0.0
                             : test::measured_period(amounts(*source, y, x0 + 2, x1 - 2), 0.5f);
    };
    double near_depth = 0, far_depth = 0;
    const double near_period = period_at(395, near_depth);
    ASSERT_GT(near_period, 8.0);
    int far_row = 395;
    while (far_row > 0 && doc->depth().at(320, far_row) < 2.5 * near_depth)
        --far_row;
    const double far_period = period_at(far_row, far_depth);
    ASSERT_GT(far_period, 3.0) << "row " << far_row;
    EXPECT_NEAR((near_period / far_period) / (far_depth / near_depth), 1.0, 0.02)
        << "periods " << near_period << " and " << far_period << " at depths " << near_depth
        << " and " << far_depth;
    // The world period is size / cycles = 1 unit: the near row's screen period is f / depth.
    const double f = g.camera.intrinsics().fx;
    EXPECT_NEAR(near_period, f / near_depth, 0.02 * f / near_depth);
}

// Far away the footprint covers many texels: the mip-map averages them, so the far ground has
// the texture's mean and much less than its variance (no aliasing, no shimmer).
TEST(TextureEffect, MipFilteringAveragesFarPlanes) {
    auto doc = test::sample_document("city", 640, 400);
    const Geometry& g = *doc->geometry();
    auto texture = effects::find_texture("noise");
    auto source = test::make_source(
        *doc, "texture",
        {{"texture", std::string("noise")}, {"size", 2.0}, {"tint", std::string("opacity")}});
    const std::uint32_t ground = g.plane_id.at(320, 399);
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    std::vector<Rgba> row(640);
    for (int y = 0; y < 400; ++y) {
        source->colour_row(y, 0, 640, row.data());
        for (int x = 0; x < 640; ++x) {
            if (g.plane_id.at(x, y) != ground || doc->depth().at(x, y) < 150)
                continue;
            const double v = 1.0 - row[std::size_t(x)].a;
            sum += v, sum2 += v * v, ++n;
        }
    }
    ASSERT_GT(n, 500u);
    const double mean = sum / double(n), variance = sum2 / double(n) - mean * mean;
    double t_sum = 0, t_sum2 = 0;
    for (float v : texture->grey_level(0).pixels())
        t_sum += v, t_sum2 += double(v) * v;
    const double t_n = double(texture->grey_level(0).size());
    const double t_mean = t_sum / t_n, t_variance = t_sum2 / t_n - t_mean * t_mean;
    EXPECT_NEAR(mean, t_mean, 0.05);
    EXPECT_NEAR(texture->mean(), t_mean, 1e-3);
    EXPECT_LT(variance, 0.25 * t_variance);
}

TEST(TextureEffect, PaperPeriodEqualsTheScale) {
    auto doc = test::sample_document("boxes", 320, 200);
    const std::string stripes = test::write_stripes("stripes1", 64, 1);
    auto source = test::make_source(*doc, "texture",
                                    {{"texture", stripes},
                                     {"mapping", std::string("paper")},
                                     {"scale", 40.0},
                                     {"tint", std::string("opacity")}});
    EXPECT_NEAR(test::measured_period(amounts(*source, 100, 0, 320), 0.5f), 40.0, 0.4);
    // Turned a quarter turn, the stripes run across the rows: constant along a row, and the
    // same period down a column.
    auto turned = test::make_source(*doc, "texture",
                                    {{"texture", stripes},
                                     {"mapping", std::string("paper")},
                                     {"scale", 40.0},
                                     {"rotation", 90.0},
                                     {"tint", std::string("opacity")}});
    const auto along = amounts(*turned, 100, 0, 320);
    EXPECT_NEAR(*std::max_element(along.begin(), along.end()),
                *std::min_element(along.begin(), along.end()), 1e-3);
    std::vector<float> column;
    for (int y = 0; y < 200; ++y)
        column.push_back(amounts(*turned, y, 50, 51)[0]);
    EXPECT_NEAR(test::measured_period(column, 0.5f), 40.0, 0.4);
}

TEST(TextureEffect, StrengthZeroChangesNothing) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("texture", {{"strength", 0.0}}, {0.7f, 0.3f, 0.2f}));
    EXPECT_TRUE(doc->canvas() == before);
}

// A grey texture shades the current colour; "own" gives its greys; "opacity" paints the colour
// where the texture is dark.
TEST(TextureEffect, TintsFollowTheTexture) {
    auto doc = test::sample_document("boxes", 128, 80);
    const Rgb colour{0.8f, 0.4f, 0.2f};
    auto texture = effects::find_texture("bricks");
    const effects::EffectParams paper{{"mapping", std::string("paper")}, {"scale", 512.0}};
    auto with = [&](const std::string& tint) {
        effects::EffectParams p = paper;
        p.set("tint", tint);
        std::vector<Rgba> row(128);
        test::make_source(*doc, "texture", p, colour)->colour_row(20, 0, 128, row.data());
        return row;
    };
    const auto multiply = with("multiply"), own = with("own"), opacity = with("opacity");
    for (int x = 0; x < 128; ++x) {
        // One texel per pixel: the grey is the level-0 texel.
        const float g = texture->grey_level(0).at(x, 20);
        EXPECT_NEAR(multiply[x].r, colour.r * g, 1e-5f);
        EXPECT_NEAR(multiply[x].b, colour.b * g, 1e-5f);
        EXPECT_NEAR(own[x].g, g, 1e-5f);
        EXPECT_NEAR(opacity[x].a, 1.0f - g, 1e-5f);
        EXPECT_EQ(opacity[x].r, colour.r);
    }
}

TEST(Texture, BuiltinsAreCachedTilingAndNotFlat) {
    ASSERT_GE(effects::builtin_texture_names().size(), 9u);
    for (const std::string& name : effects::builtin_texture_names()) {
        auto a = effects::find_texture(name);
        EXPECT_EQ(a, effects::find_texture(name)) << name; // generated once
        EXPECT_FALSE(effects::builtin_texture_description(name).empty());
        const Plane<float>& p = a->grey_level(0);
        float lo = 1, hi = 0;
        for (float v : p.pixels())
            lo = std::min(lo, v), hi = std::max(hi, v);
        EXPECT_GE(lo, 0.0f) << name;
        EXPECT_LE(hi, 1.0f) << name;
        EXPECT_GT(hi - lo, 0.3f) << name;
        // The last level is one texel: the mean.
        EXPECT_EQ(a->grey_level(a->levels() - 1).width(), 1);
        // Sampling wraps: one tile further is the same value.
        EXPECT_NEAR(a->sample_grey(10.3f, 20.7f, 1),
                    a->sample_grey(10.3f + float(a->width()), 20.7f - float(a->height()), 1), 1e-5f)
            << name;
    }
}

TEST(Texture, LoadsUserPngsGreyOrColour) {
    const std::string grey = test::write_stripes("grey", 48, 2);
    auto g = effects::find_texture(grey);
    EXPECT_TRUE(g->is_grey());
    EXPECT_EQ(g->width(), 64); // resampled to a power of two
    // Display levels come back as written (8-bit): a cosine from 0 to 1 about 0.5.
    EXPECT_NEAR(g->mean(), 0.5f, 0.01f);
    const auto [lo, hi] =
        std::minmax_element(g->grey_level(0).pixels().begin(), g->grey_level(0).pixels().end());
    EXPECT_LT(*lo, 0.05f);
    EXPECT_GT(*hi, 0.95f);
    const auto dir = std::filesystem::temp_directory_path() / "capriccio_texture_tests";
    Plane<Rgba> colour(32, 32, Rgba{0.6f, 0.2f, 0.1f, 1});
    const auto path = (dir / "red.png").string();
    save_display_image(colour, path);
    auto c = effects::find_texture(path);
    EXPECT_FALSE(c->is_grey());
    const Rgba s = c->sample_colour(5, 5, 1);
    EXPECT_NEAR(s.r, 0.6f, 0.01f);
    EXPECT_NEAR(s.b, 0.1f, 0.01f);
    // Through the effect, a colour texture gives its own colours.
    auto doc = test::sample_document("boxes", 64, 40);
    std::vector<Rgba> row(64);
    test::make_source(*doc, "texture", {{"texture", path}, {"mapping", std::string("paper")}})
        ->colour_row(10, 0, 64, row.data());
    EXPECT_NEAR(row[3].r, 0.6f, 0.01f);
    EXPECT_NEAR(row[3].a, 1.0f, 1e-6f);
}

TEST(Texture, BrokenAndMissingFilesAreClearErrors) {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio_texture_tests";
    std::filesystem::create_directories(dir);
    const auto broken = (dir / "broken.png").string();
    std::ofstream(broken) << "this is not a PNG";
    auto message = [](const std::string& name) {
        try {
            effects::find_texture(name);
        } catch (const ParameterError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string b = message(broken);
    EXPECT_NE(b.find("broken.png"), std::string::npos) << b;
    EXPECT_NE(b.find("cannot be read"), std::string::npos) << b;
    const std::string m = message("no-such-texture");
    EXPECT_NE(m.find("no built-in texture named 'no-such-texture'"), std::string::npos) << m;
    EXPECT_NE(m.find("bricks"), std::string::npos) << m;
    auto doc = test::sample_document("boxes", 64, 40);
    EXPECT_THROW(doc->apply(test::effect_fill("texture", {{"texture", broken}})), ParameterError);
}

TEST(TextureEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 320, 200);
    doc->apply(test::effect_fill("texture", {{"texture", std::string("bricks")}, {"size", 2.5}},
                                 {0.75f, 0.36f, 0.24f}));
    doc->apply(test::effect_fill("texture",
                                 {{"texture", std::string("windows")},
                                  {"size", 12.0},
                                  {"tint", std::string("opacity")},
                                  {"strength", 0.8}},
                                 {0.05f, 0.06f, 0.1f}));
    test::expect_matches_golden(doc->canvas(), "effects/texture", 0.5, 0.002);
}

// Projected along the up axis, floors get the same world-aligned texture as in perspective;
// walls, seen edge-on from above, get something else.
TEST(TextureEffect, ProjectedAlongUpMatchesPerspectiveOnFloors) {
    auto doc = test::sample_document("city", 320, 200);
    const Geometry& g = *doc->geometry();
    const effects::EffectParams base{{"texture", std::string("stones")}, {"size", 6.0}};
    effects::EffectParams projected = base;
    projected.set("mapping", std::string("projected"));
    auto a = test::make_source(*doc, "texture", base);
    auto b = test::make_source(*doc, "texture", projected);
    std::vector<Rgba> ra(320), rb(320);
    std::size_t floors = 0, walls_differing = 0;
    for (int y = 0; y < 200; ++y) {
        a->colour_row(y, 0, 320, ra.data());
        b->colour_row(y, 0, 320, rb.data());
        for (int x = 0; x < 320; ++x) {
            const glm::vec3 n = g.normal.at(x, y);
            if (g.plane_id.at(x, y) == 0)
                continue;
            if (n.z > 0.99f) {
                ++floors;
                ASSERT_NEAR(ra[std::size_t(x)].r, rb[std::size_t(x)].r, 1e-4f) << x << "," << y;
            } else if (std::fabs(n.z) < 0.01f) {
                walls_differing += std::fabs(ra[std::size_t(x)].r - rb[std::size_t(x)].r) > 0.01f;
            }
        }
    }
    EXPECT_GT(floors, 5000u);
    EXPECT_GT(walls_differing, 1000u);
}
