// Blur and sharpen: the extended-box Gaussian has the requested sigma and keeps the mean, the
// depth-dependent blur leaves near pixels alone, and the identity settings change nothing.
#include "effect_test_support.h"
#include "effects/gaussian_blur.h"
#include "effects/gaussian_kernel_blur.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace capriccio;

namespace {

/// Standard deviation of a non-negative image along x (or y), around its centroid.
double spread(const Plane<Rgba>& p, bool along_y = false) {
    double sum = 0, mean = 0, second = 0;
    for (int y = 0; y < p.height(); ++y)
        for (int x = 0; x < p.width(); ++x) {
            const double v = p.at(x, y).r, u = along_y ? y : x;
            sum += v;
            mean += v * u;
            second += v * u * u;
        }
    mean /= sum;
    return std::sqrt(second / sum - mean * mean);
}

Plane<Rgba> impulse(int size) {
    Plane<Rgba> p(size, size, Rgba{0, 0, 0, 1});
    p.at(size / 2, size / 2) = {1, 1, 1, 1};
    return p;
}

Plane<Rgba> random_image(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Plane<Rgba> p(w, h);
    for (Rgba& c : p.pixels())
        c = {u(rng), u(rng), u(rng), 1.0f};
    return p;
}

double mean_red(const Plane<Rgba>& p) {
    double s = 0;
    for (const Rgba& c : p.pixels())
        s += c.r;
    return s / double(p.size());
}

/// A document whose canvas is `image`, with depth increasing down the rows (1 at the top).
std::unique_ptr<Document> flat_document(const Plane<Rgba>& image) {
    EPix e(Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 40, image.width(), image.height()));
    e.colour = image;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            e.depth.at(x, y) = 1.0f + float(y);
            e.material.at(x, y) = 0;
        }
    return std::make_unique<Document>(std::move(e));
}

} // namespace

TEST(BlurEffect, ImpulseResponseHasTheRequestedSigma) {
    for (double sigma : {0.4, 1.0, 2.0, 3.7, 8.0, 15.0}) {
        Plane<Rgba> p = impulse(161);
        effects::gaussian_blur(p, sigma, 2);
        EXPECT_NEAR(spread(p), sigma, 0.05 * sigma) << sigma;
        EXPECT_NEAR(spread(p, true), sigma, 0.05 * sigma) << sigma;
        double total = 0;
        for (const Rgba& c : p.pixels())
            total += c.r;
        EXPECT_NEAR(total, 1.0, 1e-4) << sigma;
    }
}

TEST(BlurEffect, KeepsTheMeanOfAConstantAndOfAnyImage) {
    Plane<Rgba> constant(97, 61, Rgba{0.3f, 0.5f, 0.7f, 1.0f});
    effects::gaussian_blur(constant, 6.0, 1);
    for (const Rgba& c : constant.pixels()) {
        ASSERT_NEAR(c.r, 0.3f, 1e-6f);
        ASSERT_NEAR(c.b, 0.7f, 1e-6f);
    }
    for (double sigma : {1.5, 9.0, 70.0}) { // 70: wider than the image, mirrored many times
        const Plane<Rgba> image = random_image(120, 80, 7);
        Plane<Rgba> blurred = image;
        effects::gaussian_blur(blurred, sigma, 2);
        EXPECT_NEAR(mean_red(blurred), mean_red(image), 1e-3) << sigma;
    }
}

TEST(BlurEffect, ResultDoesNotDependOnTheThreads) {
    const Plane<Rgba> image = random_image(203, 77, 3);
    for (double sigma : {2.0, 4.5}) { // the sampled kernel and the three boxes
        Plane<Rgba> one = image, four = image;
        effects::gaussian_blur(one, sigma, 1);
        effects::gaussian_blur(four, sigma, 4);
        EXPECT_TRUE(one == four) << sigma;
    }
}

TEST(BlurEffect, SmallSigmasHaveExactlyTheirVariance) {
    // The sampled kernel's width is solved for the variance: even under a pixel, where the
    // samples of a Gaussian of that sigma would spread less.
    for (double sigma : {0.3, 0.7, 1.5, 2.0, 3.0}) {
        Plane<Rgba> p = impulse(41);
        effects::gaussian_blur(p, sigma, 1);
        EXPECT_NEAR(spread(p), sigma, 1e-3 * sigma) << sigma;
        EXPECT_NEAR(spread(p, true), sigma, 1e-3 * sigma) << sigma;
    }
}

TEST(BlurEffect, TheSampledKernelRefusesSigmasBeyondItsLargest) {
    // gaussian_blur takes the boxes there; the kernel has no copy for a wider radius.
    Plane<Rgba> p = impulse(41);
    EXPECT_THROW(effects::kernel_blur(p, 3.2, 1), std::invalid_argument);
    EXPECT_THROW(effects::kernel_blur(p, std::numeric_limits<double>::infinity(), 1),
                 std::invalid_argument);
    EXPECT_NO_THROW(effects::kernel_blur(p, effects::kKernelBlurLargestSigma, 1));
}

TEST(BlurEffect, SmallSigmasConvolveWithTheirImpulseResponseAndMirrorAtTheBorders) {
    // Rows and columns go in one pass, in bands per thread that keep copies of the rows their
    // neighbours overwrite: every pixel must still be the convolution of the original image
    // with the blur's own impulse response, borders mirrored (…1 0 | 0 1…).
    for (double sigma : {2.0, 3.0}) {
        Plane<Rgba> response = impulse(41);
        effects::gaussian_blur(response, sigma, 1);
        const int r = int(std::ceil(3 * sigma));
        auto mirror = [](int i, int n) {
            while (i < 0 || i >= n)
                i = i < 0 ? -1 - i : 2 * n - 1 - i;
            return i;
        };
        for (auto [w, h] : {std::pair{60, 45}, std::pair{5, 3}}) { // 5 × 3: mirrored many times
            const Plane<Rgba> image = random_image(w, h, 17);
            for (int threads : {1, 4}) {
                Plane<Rgba> blurred = image;
                effects::gaussian_blur(blurred, sigma, threads);
                double worst = 0;
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        double expected = 0;
                        for (int j = -r; j <= r; ++j)
                            for (int i = -r; i <= r; ++i)
                                expected += double(response.at(20 + i, 20 + j).r) *
                                            image.at(mirror(x + i, w), mirror(y + j, h)).r;
                        worst = std::max(worst, std::abs(expected - blurred.at(x, y).r));
                    }
                EXPECT_LT(worst, 1e-5) << sigma << " " << w << "x" << h << " " << threads;
            }
        }
    }
}

TEST(BlurEffect, SigmaZeroChangesNothing) {
    auto doc = test::sample_document("city", 120, 80);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("blur", {{"sigma", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
    doc->apply(test::effect_fill("sharpen", {{"amount", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(BlurEffect, UniformBlurOfTheCanvasKeepsItsMean) {
    auto doc = flat_document(random_image(90, 60, 11));
    const double before = mean_red(doc->canvas());
    doc->apply(test::effect_fill("blur", {{"sigma", 5.0}}));
    EXPECT_NEAR(mean_red(doc->canvas()), before, 1e-3);
    // And it did blur: the pixel-to-pixel variation is mostly gone.
    double step = 0;
    for (int x = 1; x < 90; ++x)
        step += std::abs(doc->canvas().at(x, 30).r - doc->canvas().at(x - 1, 30).r);
    EXPECT_LT(step / 89, 0.03);
}

TEST(BlurEffect, DistanceBlurLeavesNearPixelsUnchangedAndBlursFarOnes) {
    auto doc = flat_document(random_image(80, 60, 5));
    const Plane<Rgba> before = doc->canvas();
    // Depth is 1 + y: rows nearer than 20 stay sharp.
    doc->apply(test::effect_fill(
        "blur", {{"kind", std::string("distance")}, {"start", 20.0}, {"length", 20.0}}));
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 80; ++x)
            if (1.0f + float(y) <= 20.0f) {
                ASSERT_EQ(doc->canvas().at(x, y), before.at(x, y)) << x << "," << y;
            }
    double near_step = 0, far_step = 0;
    for (int x = 1; x < 80; ++x) {
        near_step += std::abs(doc->canvas().at(x, 10).r - doc->canvas().at(x - 1, 10).r);
        far_step += std::abs(doc->canvas().at(x, 55).r - doc->canvas().at(x - 1, 55).r);
    }
    EXPECT_LT(far_step, 0.25 * near_step);
}

TEST(BlurEffect, VariableBlurFollowsItsPerPixelSigma) {
    // A constant per-pixel sigma gives an impulse response of about that sigma, at a pyramid
    // level and between two.
    for (float sigma : {1.0f, 3.0f, 4.0f, 8.0f, 12.0f}) {
        const Plane<float> s(161, 161, sigma);
        const Plane<Rgba> p = effects::variable_blur(impulse(161), s, 2);
        EXPECT_NEAR(spread(p), sigma, 0.12 * sigma) << sigma;
    }
}

TEST(BlurEffect, FocusBlursAwayFromTheFocalDistance) {
    auto doc = flat_document(random_image(80, 60, 9));
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("blur", {{"kind", std::string("focus")}, {"focus", 30.0}}));
    // Row 29 has depth 30: in focus, unchanged; rows far from it are blurred.
    for (int x = 0; x < 80; ++x)
        EXPECT_EQ(doc->canvas().at(x, 29), before.at(x, 29));
    EXPECT_FALSE(doc->canvas().at(40, 2) == before.at(40, 2));
}

TEST(BlurEffect, SharpenIncreasesLocalContrast) {
    auto doc = test::sample_document("city", 120, 80);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("sharpen", {{"amount", 2.0}}));
    double a = 0, b = 0;
    for (int y = 0; y < 80; ++y)
        for (int x = 1; x < 120; ++x) {
            a += std::abs(before.at(x, y).g - before.at(x - 1, y).g);
            b += std::abs(doc->canvas().at(x, y).g - doc->canvas().at(x - 1, y).g);
        }
    EXPECT_GT(b, 1.3 * a);
}

TEST(BlurEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill(
        "blur", {{"kind", std::string("focus")}, {"focus", 30.0}, {"sigma", 3.0}}));
    test::expect_matches_golden(doc->canvas(), "effects/blur");
}
