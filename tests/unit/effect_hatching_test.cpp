// Image-space hatching: its lines follow the tone by weight, spacing or direction, and with no
// response keep the declared angle and spacing.
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "capriccio/core/error.h"
#include "effect_test_support.h"

using namespace capriccio;
using namespace capriccio::effects;

namespace {

/// An opaque EPix (no geometry needed) whose displayed lightness at each pixel is `tone(x, y)`.
EPix tone_image(int w, int h, const std::function<float(int, int)>& tone) {
    EPix e(Camera::look_at({0, -10, 0}, {0, 0, 0}, {0, 0, 1}, 40, w, h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = srgb_to_linear(std::clamp(tone(x, y), 0.0f, 1.0f));
            e.colour.at(x, y) = {v, v, v, 1.0f};
            e.depth.at(x, y) = 10.0f;
        }
    return e;
}

/// Darkness rising from 0 at the left edge to 1 at the right.
EPix horizontal_ramp(int w, int h) {
    return tone_image(w, h, [w](int x, int) { return 1.0f - float(x) / float(w - 1); });
}

/// The effect's `a` over the whole of `e`.
Plane<float> hatch_coverage(const EPix& e, const EffectParams& params, std::uint64_t seed = 0,
                            int threads = 1) {
    const EffectContext context{.input = e,
                                .canvas = e.colour,
                                .depth = e.depth,
                                .material = e.material,
                                .colour = {0, 0, 0},
                                .seed = seed,
                                .threads = threads};
    auto source = make_effect("hatching", context, params);
    Plane<float> a(e.width(), e.height());
    std::vector<Rgba> row(std::size_t(e.width()));
    for (int y = 0; y < e.height(); ++y) {
        source->colour_row(y, 0, e.width(), row.data());
        for (int x = 0; x < e.width(); ++x)
            a.at(x, y) = row[std::size_t(x)].a;
    }
    return a;
}

double mean_over(const Plane<float>& a, int x0, int x1, int y0, int y1) {
    double s = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            s += a.at(x, y);
    return s / double((x1 - x0) * (y1 - y0));
}

/// Lines met going down column x: the runs of coverage of at least ½.
int lines_down_column(const Plane<float>& a, int x) {
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        n += a.at(x, y) >= 0.5f && (y == 0 || a.at(x, y - 1) < 0.5f);
    return n;
}

/// The mean distance between the starts of successive lines down column x (pixels).
double period_down_column(const Plane<float>& a, int x) {
    int first = -1, last = -1, n = 0;
    for (int y = 1; y < a.height(); ++y)
        if (a.at(x, y) >= 0.5f && a.at(x, y - 1) < 0.5f) {
            first = first < 0 ? y : first;
            last = y;
            ++n;
        }
    return n > 1 ? double(last - first) / double(n - 1) : 0.0;
}
double period_along_row(const Plane<float>& a, int y) {
    int first = -1, last = -1, n = 0;
    for (int x = 1; x < a.width(); ++x)
        if (a.at(x, y) >= 0.5f && a.at(x - 1, y) < 0.5f) {
            first = first < 0 ? x : first;
            last = x;
            ++n;
        }
    return n > 1 ? double(last - first) / double(n - 1) : 0.0;
}

/// Coverage at a real position, bilinear, clamped at the edges.
float sample(const Plane<float>& a, float x, float y) {
    x = std::clamp(x, 0.0f, float(a.width() - 1));
    y = std::clamp(y, 0.0f, float(a.height() - 1));
    const int x0 = std::min(int(x), a.width() - 2), y0 = std::min(int(y), a.height() - 2);
    const float fx = x - float(x0), fy = y - float(y0);
    const float top = a.at(x0, y0) + fx * (a.at(x0 + 1, y0) - a.at(x0, y0));
    const float bottom = a.at(x0, y0 + 1) + fx * (a.at(x0 + 1, y0 + 1) - a.at(x0, y0 + 1));
    return top + fy * (bottom - top);
}

/// The lines' direction in a window, degrees counter-clockwise from horizontal in [0, 180):
/// the direction along which the coverage is most like itself 2.5 px further on (less than a
/// spacing, so no other direction can match by skipping a whole line).
double line_angle(const Plane<float>& a, int x0, int x1, int y0, int y1) {
    double best = 0, best_difference = 1e300;
    for (int step = 0; step < 720; ++step) {
        const double deg = step * 0.25, r = deg * std::numbers::pi / 180;
        const float dx = float(2.5 * std::cos(r)), dy = float(-2.5 * std::sin(r));
        double difference = 0;
        for (int y = y0; y < y1; y += 2)
            for (int x = x0; x < x1; x += 2) {
                const float e = a.at(x, y) - sample(a, float(x) + dx, float(y) + dy);
                difference += double(e * e);
            }
        if (difference < best_difference) {
            best_difference = difference;
            best = deg;
        }
    }
    return best;
}

/// Difference of two line angles, modulo 180, in [0, 90].
double angle_difference(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 180.0);
    return std::min(d, 180.0 - d);
}

} // namespace

TEST(HatchingEffect, MeanCoverageRisesWithDarknessForEveryResponse) {
    const EPix ramp = horizontal_ramp(480, 160);
    for (const char* response : {"weight", "spacing", "direction"}) {
        const Plane<float> a =
            hatch_coverage(ramp, {{"response", std::string(response)}, {"angle", 30.0}});
        double previous = -1;
        for (int strip = 0; strip < 8; ++strip) {
            const double m = mean_over(a, strip * 60, strip * 60 + 60, 20, 140);
            EXPECT_GT(m, previous) << response << " strip " << strip;
            previous = m;
        }
        EXPECT_LT(mean_over(a, 0, 30, 20, 140), 0.05) << response << ": white stays paper";
        EXPECT_GT(previous, 0.25) << response << ": the dark end is hatched";
    }
    // No response: the same coverage everywhere, line width over spacing.
    const Plane<float> flat = hatch_coverage(ramp, {{"response", std::string("none")}});
    for (int strip = 0; strip < 8; ++strip)
        EXPECT_NEAR(mean_over(flat, strip * 60, strip * 60 + 60, 0, 160), 1.5 / 6.0, 0.01);
}

TEST(HatchingEffect, WeightResponseWidensTheLinesWhereDarker) {
    // Horizontal lines: a column crosses them square on, and its mean coverage is width/spacing.
    const EPix ramp = horizontal_ramp(401, 241);
    const double thickness = 1.5, spacing = 8;
    const Plane<float> a = hatch_coverage(ramp, {{"angle", 0.0},
                                                 {"thickness", thickness},
                                                 {"spacing", spacing},
                                                 {"response", std::string("weight")}});
    for (int x : {100, 200, 300, 380}) {
        const double darkness = double(x) / 400.0;
        // Rows 4 to 236 hold 29 whole lines, 8 px apart.
        const double width = mean_over(a, x, x + 1, 4, 236) * spacing;
        EXPECT_NEAR(width, 2 * thickness * darkness, 0.05) << "column " << x;
        EXPECT_EQ(lines_down_column(a, x), 31) << "column " << x; // the spacing stays
    }
}

TEST(HatchingEffect, SpacingResponseBringsTheLinesCloserWhereDarker) {
    const EPix ramp = horizontal_ramp(401, 256);
    const Plane<float> a = hatch_coverage(ramp, {{"angle", 0.0},
                                                 {"thickness", 1.5},
                                                 {"spacing", 8.0},
                                                 {"response", std::string("spacing")}});
    // Darkness ¼: lines twice the spacing apart; ½: the spacing; 1: half of it.
    const double light = 256.0 / lines_down_column(a, 100);
    const double mid = 256.0 / lines_down_column(a, 200);
    const double dark = 256.0 / lines_down_column(a, 399);
    EXPECT_NEAR(light, 16.0, 0.6);
    EXPECT_NEAR(mid, 8.0, 0.3);
    EXPECT_NEAR(dark, 4.0, 0.3);
    // Widths stay: only the count changes.
    EXPECT_NEAR(mean_over(a, 200, 201, 0, 256) * 8.0, 1.5, 0.05);
}

TEST(HatchingEffect, NoResponseKeepsTheDeclaredAngleAndSpacing) {
    const EPix ramp = horizontal_ramp(400, 400);
    for (double angle : {0.0, 30.0, 75.0, -40.0}) {
        const double spacing = 9;
        const Plane<float> a = hatch_coverage(ramp, {{"angle", angle},
                                                     {"spacing", spacing},
                                                     {"thickness", 2.0},
                                                     {"response", std::string("none")}});
        const double expected = angle < 0 ? angle + 180 : angle;
        EXPECT_LT(angle_difference(line_angle(a, 50, 350, 50, 350), expected), 0.5) << angle;
        // The period across the lines: a column meets them every spacing / |cos angle|, a row
        // every spacing / |sin angle|.
        const double c = std::abs(std::cos(angle * std::numbers::pi / 180));
        const double s = std::abs(std::sin(angle * std::numbers::pi / 180));
        EXPECT_NEAR(c * period_down_column(a, 200), spacing, 0.1) << angle;
        if (angle != 0.0) {
            EXPECT_NEAR(s * period_along_row(a, 200), spacing, 0.1) << angle;
        }
    }
}

TEST(HatchingEffect, DirectionResponseRunsAtFortyFiveDegreesToTheGradient) {
    for (double gradient_deg : {0.0, 120.0, 70.0}) {
        const double g = gradient_deg * std::numbers::pi / 180;
        const float gx = float(std::cos(g)), gy = float(-std::sin(g)); // on screen, y down
        const EPix e = tone_image(360, 360, [&](int x, int y) {
            return 0.5f - (gx * (float(x) - 180.0f) + gy * (float(y) - 180.0f)) / 400.0f;
        });
        const Plane<float> a = hatch_coverage(
            e, {{"response", std::string("direction")}, {"spacing", 6.0}, {"angle", 0.0}});
        const double angle = line_angle(a, 60, 300, 60, 300);
        EXPECT_LT(angle_difference(angle, gradient_deg + 45.0), 3.0)
            << "gradient at " << gradient_deg << "°, lines at " << angle << "°";
        // The tone falls along the gradient's direction: the lines are heavier there.
        EXPECT_GT(mean_over(a, int(180 + 100 * gx) - 20, int(180 + 100 * gx) + 20,
                            int(180 + 100 * gy) - 20, int(180 + 100 * gy) + 20),
                  mean_over(a, int(180 - 100 * gx) - 20, int(180 - 100 * gx) + 20,
                            int(180 - 100 * gy) - 20, int(180 - 100 * gy) + 20));
    }
    // On a flat tone there is no gradient: the lines keep `angle`, as the app trains it.
    const EPix flat = tone_image(200, 200, [](int, int) { return 0.4f; });
    const Plane<float> a =
        hatch_coverage(flat, {{"response", std::string("direction")}, {"angle", 110.0}});
    EXPECT_LT(angle_difference(line_angle(a, 30, 170, 30, 170), 110.0), 1.0);
}

TEST(HatchingEffect, DirectionResponseFollowsACurvedShading) {
    // A lit sphere-like disc: the gradient is radial, so the lines curve around it; in each
    // quadrant they run at 45° to the radius.
    const EPix e = tone_image(320, 320, [](int x, int y) {
        const float r = std::hypot(float(x) - 160.0f, float(y) - 160.0f);
        return 0.9f - 0.6f * std::min(r / 150.0f, 1.0f);
    });
    const Plane<float> a = hatch_coverage(e, {{"response", std::string("direction")}});
    for (double around : {0.0, 90.0, 180.0, 270.0, 45.0}) {
        const double t = around * std::numbers::pi / 180;
        const int cx = int(160 + 90 * std::cos(t)), cy = int(160 - 90 * std::sin(t));
        const double angle = line_angle(a, cx - 20, cx + 20, cy - 20, cy + 20);
        EXPECT_LT(angle_difference(angle, around + 45.0), 6.0) << "at " << around << "°";
    }
}

TEST(HatchingEffect, IsDeterministicAndIndependentOfThreadsAndSpans) {
    const EPix e = tone_image(200, 120, [](int x, int y) {
        return 0.5f + 0.4f * std::sin(float(x) * 0.05f) * std::cos(float(y) * 0.07f);
    });
    for (const char* response : {"weight", "spacing", "direction"}) {
        const EffectParams p{{"response", std::string(response)}};
        const Plane<float> one = hatch_coverage(e, p, 7, 1);
        EXPECT_TRUE(one == hatch_coverage(e, p, 7, 4)) << response;
        const EffectContext context{
            .input = e, .canvas = e.colour, .depth = e.depth, .material = e.material, .seed = 7};
        auto source = make_effect("hatching", context, p);
        std::vector<Rgba> piece(200);
        for (int y = 0; y < 120; y += 13)
            for (int x0 = 0; x0 < 200; x0 += 37) {
                const int x1 = std::min(200, x0 + 37);
                source->colour_row(y, x0, x1, piece.data());
                for (int x = x0; x < x1; ++x)
                    ASSERT_EQ(piece[std::size_t(x - x0)].a, one.at(x, y)) << response;
            }
    }
}

TEST(HatchingEffect, ZeroStrengthChangesNothingAndBadValuesAreRefused) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("hatching", {{"strength", 0.0}}, {0, 0, 0}));
    EXPECT_TRUE(doc->canvas() == before);
    EXPECT_THROW(doc->apply(test::effect_fill("hatching", {{"spacing", 0.0}})), ParameterError);
    EXPECT_THROW(doc->apply(test::effect_fill("hatching", {{"response", std::string("hue")}})),
                 ParameterError);
}

TEST(HatchingEffect, ToneFromTheCanvasFollowsWhatWasPainted) {
    auto doc = test::sample_document("boxes", 120, 80);
    doc->apply(test::effect_fill("colour", {}, {0, 0, 0})); // the canvas is black
    auto source = test::make_source(*doc, "hatching",
                                    {{"tone_from", std::string("canvas")},
                                     {"response", std::string("weight")},
                                     {"spacing", 4.0},
                                     {"thickness", 1.0}});
    std::vector<Rgba> row(120);
    double sum = 0;
    for (int y = 0; y < 80; ++y) {
        source->colour_row(y, 0, 120, row.data());
        for (const Rgba& p : row)
            sum += p.a;
    }
    EXPECT_NEAR(sum / (120.0 * 80.0), 0.5, 0.01); // black: twice the thickness over the spacing
}

TEST(HatchingEffect, MatchesGoldens) {
    for (const char* response : {"none", "weight", "spacing", "direction"}) {
        auto doc = test::sample_document("city", 160, 100);
        doc->apply(test::effect_fill(
            "hatching", {{"response", std::string(response)}, {"spacing", 4.0}, {"thickness", 1.0}},
            {0.02f, 0.02f, 0.05f}));
        test::expect_matches_golden(doc->canvas(), std::string("effects/hatching_") + response);
    }
}
