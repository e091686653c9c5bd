// Strokes become dabs at the right spacing and size, deterministically; a perspective dab covers
// the area the camera predicts for a disc lying on the surface.
#include "capriccio/paint/brush.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/paint/dab_footprint.h"
#include "capriccio/paint/stroke.h"
#include "capriccio/samples/sample_scenes.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>
#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

/// A surface that only records dabs; 10 pixels per unit everywhere.
class RecordingSurface final : public Surface {
public:
    void begin_stroke(float, float) override {}
    void draw_dab(const Dab& dab) override { dabs.push_back(dab); }
    Rgba sample_colour(int, int) const override { return {}; }
    float pixels_per_unit(float, float) const override { return 10; }
    void end_stroke() override {}
    std::vector<Dab> dabs;
};

double footprint_area(const DabFootprint& f) {
    std::vector<float> row(std::size_t(f.bounds.width()));
    double sum = 0;
    for (int y = f.bounds.y0; y < f.bounds.y1; ++y) {
        dab_coverage_row(f, y, f.bounds.x0, f.bounds.x1, row.data());
        for (float c : row)
            sum += c;
    }
    return sum;
}

} // namespace

TEST(PaintCurve, PiecewiseLinearAndClampedAtTheEnds) {
    const Curve c{{{0.2f, 0.1f}, {0.6f, 0.9f}, {1.0f, 1.0f}}};
    EXPECT_FLOAT_EQ(c(0.0f), 0.1f);
    EXPECT_FLOAT_EQ(c(0.4f), 0.5f);
    EXPECT_FLOAT_EQ(c(0.8f), 0.95f);
    EXPECT_FLOAT_EQ(c(2.0f), 1.0f);
    EXPECT_FLOAT_EQ(Curve{}(0.3f), 0.3f);
}

TEST(PaintStroke, DabsAreSpacedAtAFractionOfTheDiameter) {
    RecordingSurface s;
    const Brush brush{.radius = 10, .spacing = 0.1f};
    paint_stroke(s, brush, {{.x = 0, .y = 0}, {.x = 60, .y = 0}, {.x = 60, .y = 40}}, 1);
    ASSERT_EQ(s.dabs.size(), 51u); // 100 px of path at 2 px, plus the first dab
    for (std::size_t i = 1; i < s.dabs.size(); ++i) {
        const float step = std::hypot(s.dabs[i].x - s.dabs[i - 1].x, s.dabs[i].y - s.dabs[i - 1].y);
        // Around the corner the chord is shorter than the 2 px walked along the path.
        EXPECT_LE(step, 2.0f + 1e-4f);
        EXPECT_GE(step, 1.41f);
        EXPECT_EQ(s.dabs[i].index, int(i));
    }
}

TEST(PaintStroke, PressureCurvesScaleSizeAndOpacity) {
    RecordingSurface s;
    const Brush brush{.radius = 8,
                      .opacity = 0.5f,
                      .pressure_to_size = Curve::identity(),
                      .pressure_to_opacity = Curve{{{0, 0.5f}, {1, 1}}}};
    paint_stroke(s, brush, {{.x = 0, .y = 0, .pressure = 0.25f}, {.x = 100, .pressure = 0.75f}}, 1);
    ASSERT_GT(s.dabs.size(), 2u);
    EXPECT_FLOAT_EQ(s.dabs.front().radius, 2.0f);
    EXPECT_FLOAT_EQ(s.dabs.front().opacity, 0.5f * 0.625f);
    // Interpolated pressure: radius grows along the stroke, and the spacing with it.
    EXPECT_GT(s.dabs.back().radius, 5.0f);
    EXPECT_LE(s.dabs.back().radius, 6.0f);
    EXPECT_GT(s.dabs[s.dabs.size() - 1].x - s.dabs[s.dabs.size() - 2].x, s.dabs[1].x - s.dabs[0].x);
}

TEST(PaintStroke, PerspectiveSpacingFollowsThePixelsPerUnit) {
    RecordingSurface s;
    const Brush brush{.space = BrushSpace::Perspective, .radius = 0.5f, .spacing = 0.25f};
    paint_stroke(s, brush, {{.x = 0, .y = 0}, {.x = 100, .y = 0}}, 1);
    // 0.5 units × 10 px/unit = 5 px radius: a dab every 2.5 px.
    EXPECT_EQ(s.dabs.size(), 41u);
    EXPECT_FLOAT_EQ(s.dabs.front().radius, 0.5f);
}

TEST(PaintStroke, JitterIsSeededAndBounded) {
    const Brush brush{.radius = 10, .jitter = 0.5f};
    const std::vector<StrokeSample> samples{{.x = 0, .y = 50}, {.x = 200, .y = 50}};
    RecordingSurface a, b, c;
    paint_stroke(a, brush, samples, 7);
    paint_stroke(b, brush, samples, 7);
    paint_stroke(c, brush, samples, 8);
    EXPECT_EQ(a.dabs, b.dabs);
    EXPECT_NE(a.dabs, c.dabs);
    for (const Dab& d : a.dabs)
        EXPECT_LE(std::abs(d.y - 50), 5.0f + 1e-4f);
}

TEST(PaintFootprint, PaperDabCoverageSumsToTheDiscArea) {
    Plane<float> depth(200, 200, 1.0f);
    for (float r : {4.0f, 12.5f, 32.0f}) {
        const DabFootprint f = dab_footprint({.x = 100.3f, .y = 99.6f, .radius = r, .hardness = 1},
                                             Camera{}, depth, nullptr);
        const double area = footprint_area(f);
        EXPECT_NEAR(area, M_PI * r * r, 0.01 * M_PI * r * r) << "radius " << r;
    }
}

// A disc of radius r lying on a plane with unit normal n, centred at X (planar depth d, distance
// ρ = d / cos α from the eye, α the angle between the view ray and the optical axis), subtends
// the solid angle Ω ≈ π r² |cos θ| / ρ², θ between n and the view ray. A pinhole maps a solid
// angle dΩ at off-axis angle α to an image area du dv = fx fy dΩ / cos³ α, so the image is
// A ≈ π r² fx fy |cos θ| / (d² cos α) pixels² (first order in r / d).
TEST(PaintFootprint, PerspectiveDabOnARecedingPlaneHasThePredictedArea) {
    const EPix epix = render_sample_scene("courtyard", {.width = 960, .height = 600});
    const Camera& cam = epix.camera;
    const std::uint32_t ground = epix.objects.find("Ground");
    ASSERT_NE(ground, 0u);
    int tested = 0;
    for (const auto& [px, py] : {std::pair{480, 560}, {300, 520}, {700, 540}, {600, 470}}) {
        ASSERT_EQ(epix.object->at(px, py), ground) << px << "," << py;
        const double d = epix.depth.at(px, py);
        const double r = 0.05 * d; // ~ 30 px radius whatever the distance
        const Dab dab{.x = float(px) + 0.5f,
                      .y = float(py) + 0.5f,
                      .radius = float(r),
                      .hardness = 1,
                      .space = BrushSpace::Perspective};
        const DabFootprint f = dab_footprint(dab, cam, epix.depth, &*epix.normal);
        ASSERT_TRUE(f.valid);
        const double measured = footprint_area(f);

        const glm::dvec2 pixel(px + 0.5, py + 0.5);
        const glm::dvec3 ray = cam.ray_direction(pixel);
        const glm::dvec3 n(epix.normal->at(px, py));
        const double cos_theta = std::abs(glm::dot(ray, n));
        const glm::dvec3 axis = glm::normalize(glm::dvec3(cam.camera_to_world()[2]));
        const double cos_alpha = glm::dot(ray, axis);
        const Intrinsics& k = cam.intrinsics();
        const double predicted = M_PI * r * r * k.fx * k.fy * cos_theta / (d * d * cos_alpha);
        EXPECT_NEAR(measured / predicted, 1.0, 0.03) << "at " << px << "," << py;
        // The image shrinks with distance and foreshortens on the receding plane.
        EXPECT_LT(predicted, M_PI * f.radius_px * f.radius_px);

        // Exact prediction: the area of the projected rim polygon.
        const glm::dvec3 centre = cam.world_point(pixel, d);
        const glm::dvec3 e1 = glm::normalize(glm::cross(n, glm::dvec3(1, 0, 0)));
        const glm::dvec3 e2 = glm::cross(n, e1);
        double shoelace = 0;
        constexpr int kRim = 720;
        glm::dvec3 prev = cam.project(centre + r * e1);
        for (int i = 1; i <= kRim; ++i) {
            const double a = 2 * M_PI * i / kRim;
            const glm::dvec3 p = cam.project(centre + r * (std::cos(a) * e1 + std::sin(a) * e2));
            shoelace += prev.x * p.y - p.x * prev.y;
            prev = p;
        }
        EXPECT_NEAR(measured / (0.5 * std::abs(shoelace)), 1.0, 0.015) << "at " << px << "," << py;
        ++tested;
    }
    EXPECT_EQ(tested, 4);
}

TEST(PaintFootprint, PerspectiveDabShrinksWithDistance) {
    const EPix epix = render_sample_scene("courtyard", {.width = 480, .height = 300});
    const Dab near{.x = 240.5f, .y = 290.5f, .radius = 0.5f, .space = BrushSpace::Perspective};
    Dab far = near;
    far.y = 200.5f;
    const DabFootprint a = dab_footprint(near, epix.camera, epix.depth, &*epix.normal);
    const DabFootprint b = dab_footprint(far, epix.camera, epix.depth, &*epix.normal);
    ASSERT_TRUE(a.valid && b.valid);
    EXPECT_GT(footprint_area(a), 1.5 * footprint_area(b));
    // Over the sky a perspective dab has nothing to lie on.
    const Dab sky{.x = 240.5f, .y = 2.5f, .radius = 0.5f, .space = BrushSpace::Perspective};
    EXPECT_FALSE(dab_footprint(sky, epix.camera, epix.depth, &*epix.normal).valid);
}

namespace {

/// The flat colour again, but not declaring itself uniform: the surface asks it for every row.
class RowByRowColour final : public ColourSource {
public:
    explicit RowByRowColour(Rgba colour) : m_flat(colour) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_flat.colour_row(y, x0, x1, out);
    }

private:
    FlatColour m_flat;
};

} // namespace

TEST(PaintSurface, AUniformColourKeptForEveryRowPaintsTheSameBytes) {
    // Dabs and fills keep one span of a uniform colour for all their rows; the canvas must be
    // the same as when the colour is asked for row by row, for dabs over the image's edges, of
    // every size and in every mode.
    const EPix e = render_sample_scene("city", {.width = 160, .height = 100});
    const Rgba paint{0.8f, 0.3f, 0.2f, 0.9f};
    const FlatColour flat(paint);
    const RowByRowColour row_by_row(paint);
    for (PaintMode mode : {PaintMode::Gouache, PaintMode::Ink, PaintMode::Multiply}) {
        Plane<Rgba> a = e.colour, b = e.colour;
        Plane<float> alpha_a(e.width(), e.height(), 0.0f), alpha_b = alpha_a;
        const LockSources sources = LockSources::from(e);
        CanvasSurface with_flat(e, sources, a, alpha_a, flat, {.mode = mode}, nullptr);
        CanvasSurface with_rows(e, sources, b, alpha_b, row_by_row, {.mode = mode}, nullptr);
        for (CanvasSurface* s : {&with_flat, &with_rows}) {
            s->begin_stroke(80, 50);
            for (int i = 0; i < 12; ++i)
                s->draw_dab({.x = 13.7f * float(i) - 3.0f,
                             .y = 9.1f * float(i) - 4.0f,
                             .radius = 1.5f + 3.0f * float(i),
                             .opacity = 0.7f,
                             .flow = 0.4f,
                             .hardness = 0.3f});
        }
        ASSERT_TRUE(a == b) << paint_mode_name(mode);
        with_flat.fill(20, 20, 0.5f, 2);
        with_rows.fill(20, 20, 0.5f, 2);
        ASSERT_TRUE(a == b) << paint_mode_name(mode) << " fill";
        ASSERT_FALSE(a == e.colour) << paint_mode_name(mode); // it did paint
    }
}

namespace {

/// Records the tiles a fill announces; with `canvas` and `before`, also counts announcements
/// of rectangles whose pixels had already changed.
struct TileLog final : WriteObserver {
    std::vector<Rect> rects;
    std::mutex mutex;
    const Plane<Rgba>* canvas = nullptr;
    const Plane<Rgba>* before = nullptr;
    int late = 0;
    void before_write(const Rect& r) override {
        const std::lock_guard lock(mutex);
        rects.push_back(r);
        if (canvas)
            for (int y = r.y0; y < r.y1; ++y)
                for (int x = r.x0; x < r.x1; ++x)
                    late += canvas->at(x, y) == before->at(x, y) ? 0 : 1;
    }
    std::vector<Rect> sorted() {
        std::sort(rects.begin(), rects.end(), [](const Rect& a, const Rect& b) {
            return std::tie(a.y0, a.x0) < std::tie(b.y0, b.x0);
        });
        return rects;
    }
};

} // namespace

TEST(PaintSurface, AFillThatDiscardsTheStrokeAlphaPaintsWhatOneRaisingItFromZeroDoes) {
    // Without the accumulation lock the document's fills leave the (zero) stroke alpha alone;
    // the canvas and the tiles recorded must be those of a fill that raises it, in every mode,
    // with a lock that keeps part of the image, at tile edges that do not fall on the image's;
    // and no pixel of a tile may change before the tile is announced.
    const EPix e = render_sample_scene("city", {.width = 203, .height = 141});
    const FlatColour flat({0.8f, 0.3f, 0.2f, 0.9f});
    const LockSources sources = LockSources::from(e);
    for (PaintMode mode : {PaintMode::Gouache, PaintMode::Ink, PaintMode::Screen}) {
        for (const LockSpec& locks : {LockSpec{}, LockSpec{.material = true}}) {
            Plane<Rgba> a = e.colour, b = e.colour;
            Plane<float> raised(e.width(), e.height(), 0.0f), kept = raised;
            TileLog log_a, log_b;
            log_b.canvas = &b;
            log_b.before = &e.colour;
            CanvasSurface raising(e, sources, a, raised, flat, {.mode = mode, .locks = locks},
                                  &log_a);
            CanvasSurface discarding(e, sources, b, kept, flat, {.mode = mode, .locks = locks},
                                     &log_b);
            raising.fill(100, 120, 0.6f, 2, FillAlpha::Accumulate);
            discarding.fill(100, 120, 0.6f, 2, FillAlpha::Discard);
            ASSERT_TRUE(a == b) << paint_mode_name(mode);
            ASSERT_FALSE(a == e.colour) << paint_mode_name(mode); // it did paint
            EXPECT_TRUE(log_a.sorted() == log_b.sorted());
            EXPECT_EQ(log_b.late, 0) << "pixels changed before their tile was announced";
            const std::vector<Rect> told = log_b.sorted();
            EXPECT_TRUE(std::adjacent_find(told.begin(), told.end()) == told.end())
                << "a tile announced twice";
            int outside = 0;
            for (int y = 0; y < e.height(); ++y)
                for (int x = 0; x < e.width(); ++x)
                    if (!(b.at(x, y) == e.colour.at(x, y)) &&
                        std::none_of(told.begin(), told.end(),
                                     [&](const Rect& r) { return r.contains(x, y); }))
                        ++outside;
            EXPECT_EQ(outside, 0) << "changed pixels no tile announced";
            EXPECT_FALSE(log_b.rects.empty());
            EXPECT_TRUE(kept == Plane<float>(e.width(), e.height(), 0.0f)) << "left alone";
            EXPECT_FALSE(raised == kept) << "the other fill raised it";
        }
    }
}

// Dabs spread their rows over threads (CanvasSurface::set_threads), a batch of them at once
// (draw_dabs) in bands of rows that each thread paints dab after dab: a stroke gives the same
// canvas and stroke alpha on one thread as on several, batched or dab by dab, with a uniform
// colour and with the input's own (erase), on paper and in perspective; and every pixel it
// changes lies in a rectangle the observer was told of.
TEST(CanvasSurface, DabsGiveTheSameBytesOnOneThreadAsOnSeveralBatchedOrNot) {
    const EPix e = render_sample_scene("city", {.width = 400, .height = 300});
    const LockSources sources = LockSources::from(e);
    const FlatColour colour({0.8f, 0.3f, 0.2f, 1});
    for (PaintMode mode : {PaintMode::Ink, PaintMode::Erase})
        for (BrushSpace space : {BrushSpace::Paper, BrushSpace::Perspective}) {
            const Brush brush{.space = space,
                              .radius = space == BrushSpace::Paper ? 70.0f : 2.0f,
                              .hardness = 0.4f,
                              .opacity = 0.7f,
                              .flow = 0.5f,
                              .spacing = 0.2f};
            std::vector<StrokeSample> samples;
            for (int i = 0; i <= 20; ++i)
                samples.push_back({.x = 60.0f + 14.0f * float(i), .y = 120.0f + 4.0f * float(i)});
            struct Painted {
                Plane<Rgba> canvas;
                Plane<float> alpha;
                std::vector<Rect> told;
                int told_late = 0; ///< announcements after a pixel was written
            };
            // Told of every dab of a batch before any pixel is written.
            struct Early final : WriteObserver {
                const Plane<Rgba>* canvas;
                const Plane<Rgba>* input;
                TileLog log;
                int late = 0;
                void before_write(const Rect& r) override {
                    late += *canvas == *input ? 0 : 1;
                    log.before_write(r);
                }
            };
            auto paint = [&](int threads, bool batched) {
                Painted p{e.colour, Plane<float>(e.width(), e.height(), 0.0f), {}};
                Early early;
                early.canvas = &p.canvas;
                early.input = &e.colour;
                CanvasSurface surface(e, sources, p.canvas, p.alpha, colour,
                                      {.mode = mode, .locks = {.material = true}}, &early);
                surface.set_threads(threads);
                surface.begin_stroke(samples.front().x, samples.front().y);
                const std::vector<Dab> dabs = stroke_to_dabs(brush, samples, 0, surface);
                if (batched)
                    surface.draw_dabs(dabs);
                else
                    for (const Dab& d : dabs)
                        surface.draw_dab(d);
                p.told = early.log.rects;
                p.told_late = early.late;
                return p;
            };
            const Painted one = paint(1, false);
            for (auto [threads, batched] : {std::pair{3, false}, {3, true}, {2, true}, {1, true}}) {
                const Painted other = paint(threads, batched);
                EXPECT_TRUE(one.canvas == other.canvas)
                    << paint_mode_name(mode) << " " << threads << " threads, batched " << batched;
                EXPECT_TRUE(one.alpha == other.alpha) << paint_mode_name(mode);
                int outside = 0;
                for (int y = 0; y < e.height(); ++y)
                    for (int x = 0; x < e.width(); ++x)
                        if (!(other.canvas.at(x, y) == e.colour.at(x, y)) &&
                            std::none_of(other.told.begin(), other.told.end(),
                                         [&](const Rect& r) { return r.contains(x, y); }))
                            ++outside;
                EXPECT_EQ(outside, 0) << "changed pixels no rectangle announced";
                if (batched) {
                    EXPECT_EQ(other.told_late, 0) << "announced after painting began";
                }
            }
            EXPECT_FALSE(one.canvas == e.colour); // the stroke painted
        }
}
