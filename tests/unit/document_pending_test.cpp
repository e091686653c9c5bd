// Pending operations: a stroke painted as its samples arrive ends byte for byte as the same
// stroke applied at once, with one undo step; each extension paints and reports only the tiles
// of its new dabs; a cancelled operation leaves no trace in the canvas or the history.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/paint/stroke.h"
#include "capriccio/samples/sample_scenes.h"

#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

void expect_same(const Document& a, const Document& b, const std::string& what) {
    EXPECT_TRUE(test::same_bytes(a.canvas(), b.canvas())) << what << ": canvas";
    EXPECT_TRUE(test::same_bytes(a.accumulation(), b.accumulation())) << what << ": accumulation";
    EXPECT_EQ(a.operations(), b.operations()) << what << ": history";
    EXPECT_EQ(a.undone_operations(), b.undone_operations()) << what << ": redo list";
    EXPECT_EQ(a.history_bytes(), b.history_bytes()) << what << ": undo tiles";
}

/// A long wandering stroke of `n` samples, with varying pressure.
std::vector<StrokeSample> wander(std::mt19937& rng, int n, int w, int h) {
    std::uniform_real_distribution<float> step(-9.0f, 9.0f), pressure(0.2f, 1.0f);
    std::vector<StrokeSample> samples;
    float x = float(w) / 2, y = float(h) / 2;
    for (int i = 0; i < n; ++i) {
        x = std::clamp(x + step(rng), -5.0f, float(w) + 5);
        y = std::clamp(y + step(rng), -5.0f, float(h) + 5);
        samples.push_back({.x = x, .y = y, .pressure = pressure(rng), .time = 0.01 * i});
    }
    return samples;
}

Operation stroke(std::vector<StrokeSample> samples, const Brush& brush, const LockSpec& locks,
                 PaintMode mode = PaintMode::Ink) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.brush = brush;
    op.samples = std::move(samples);
    op.paint = {.mode = mode, .locks = locks};
    op.colour.flat = {0.9f, 0.3f, 0.1f, 1};
    op.seed = 17;
    return op;
}

Operation fill(float x, float y, const LockSpec& locks, float opacity = 0.5f) {
    Operation op;
    op.kind = OperationKind::Fill;
    op.fill_x = x;
    op.fill_y = y;
    op.fill_opacity = opacity;
    op.paint = {.mode = PaintMode::Gouache, .locks = locks};
    op.colour.flat = {0.1f, 0.5f, 0.9f, 1};
    return op;
}

/// Paints `op` live: begun with its first `first` samples, then extended in chunks of random
/// sizes (some empty), then committed.
void paint_live(Document& doc, const Operation& op, std::size_t first, std::mt19937& rng) {
    Operation start = op;
    start.samples.resize(std::min(first, op.samples.size()));
    doc.begin(start);
    std::size_t at = start.samples.size();
    while (at < op.samples.size()) {
        const std::size_t n = std::min<std::size_t>(rng() % 6, op.samples.size() - at);
        doc.extend_stroke(std::span(op.samples).subspan(at, n));
        at += n;
    }
    doc.commit();
}

} // namespace

TEST(DocumentPending, SpacingRunsOnAcrossSamplesFedOneAtATime) {
    // Radius 10 at spacing 0.25: a dab every 5 px along the path, wherever the samples fall.
    const EPix e = render_sample_scene("boxes", {.width = 64, .height = 48});
    const Brush brush{.radius = 10, .spacing = 0.25f};
    const std::vector<StrokeSample> samples{{.x = 0, .y = 0},
                                            {.x = 3, .y = 0},
                                            {.x = 7, .y = 0},
                                            {.x = 12.5f, .y = 0},
                                            {.x = 31, .y = 0}};
    Plane<Rgba> canvas = e.colour;
    Plane<float> alpha(e.width(), e.height(), 0.0f);
    const FlatColour colour({1, 1, 1, 1});
    const CanvasSurface surface(e, LockSources::from(e), canvas, alpha, colour, {}, nullptr);
    StrokeDabber dabber(brush, 1);
    std::vector<Dab> dabs;
    for (const StrokeSample& s : samples)
        dabber.add(s, surface, dabs);
    ASSERT_EQ(dabs.size(), 7u);
    for (std::size_t i = 0; i < dabs.size(); ++i) {
        EXPECT_NEAR(dabs[i].x, 5.0f * float(i), 1e-4f) << i;
        EXPECT_EQ(dabs[i].index, int(i));
    }
    EXPECT_EQ(dabs, stroke_to_dabs(brush, samples, 1, surface));
}

TEST(DocumentPending, LiveStrokeEqualsTheWholeStrokeByteForByte) {
    const EPix e = render_sample_scene("boxes", {.width = 200, .height = 130});
    std::mt19937 rng(5);
    const std::vector<std::pair<Brush, LockSpec>> cases{
        {{.radius = 6, .hardness = 0.3f, .opacity = 0.7f, .flow = 0.4f, .spacing = 0.15f}, {}},
        {{.radius = 9, .opacity = 0.5f, .spacing = 0.3f, .jitter = 0.8f},
         {.material = true, .accumulation = true}},
        {{.space = BrushSpace::Perspective,
          .radius = 0.6f,
          .hardness = 0.5f,
          .spacing = 0.1f,
          .pressure_to_size = Curve::identity()},
         {.depth_range = true}},
    };
    for (std::size_t c = 0; c < cases.size(); ++c) {
        const auto& [brush, locks] = cases[c];
        const Operation op = stroke(wander(rng, 80, e.width(), e.height()), brush, locks);
        for (std::size_t first : {std::size_t(1), std::size_t(2), std::size_t(7)}) {
            const std::string what =
                "case " + std::to_string(c) + ", first " + std::to_string(first);
            Document whole(e), live(e);
            // Some history before, with an undone step on the redo list that both drop.
            const Operation earlier = stroke(wander(rng, 5, e.width(), e.height()), brush, locks);
            for (Document* d : {&whole, &live}) {
                d->apply(fill(40, 40, {.accumulation = true}, 0.3f));
                d->apply(earlier);
                d->undo();
            }
            whole.apply(op);
            paint_live(live, op, first, rng);
            EXPECT_EQ(live.pending(), nullptr);
            expect_same(whole, live, what);
            ASSERT_EQ(live.operations().size(), 2u) << what << ": one step for the stroke";
            whole.undo();
            live.undo();
            expect_same(whole, live, what + ", undone");
            whole.redo();
            live.redo();
            expect_same(whole, live, what + ", redone");
            expect_same(live.replayed(), live, what + ", replayed");
        }
    }
}

TEST(DocumentPending, AnExtensionPaintsAndReportsOnlyTheTilesOfItsNewDabs) {
    const EPix e = render_sample_scene("boxes", {.width = 640, .height = 400});
    Document doc(e);
    const Brush brush{.radius = 8, .hardness = 0.5f, .spacing = 0.1f};
    // Left to right along y = 100, then a jump to the far corner in the next "frame".
    std::vector<StrokeSample> samples;
    for (int i = 0; i <= 40; ++i)
        samples.push_back({.x = 20.0f + 12.0f * float(i), .y = 100});
    const std::vector<Rect> first =
        doc.begin(stroke({samples.begin(), samples.begin() + 20}, brush, {}));
    EXPECT_FALSE(first.empty());
    const Plane<Rgba> before = doc.canvas();
    const std::vector<Rect> written = doc.extend_stroke(std::span(samples).subspan(20, 3));
    ASSERT_FALSE(written.empty());
    // The new dabs lie between the last old sample and the newest: within this reach.
    const Rect reach = Rect{.x0 = int(samples[19].x) - 12,
                            .y0 = 100 - 12,
                            .x1 = int(samples[22].x) + 13,
                            .y1 = 100 + 13};
    for (const Rect& r : written) {
        EXPECT_EQ(r.x0 % kTileSize, 0);
        EXPECT_EQ(r.y0 % kTileSize, 0);
        EXPECT_FALSE(r.intersected(reach).empty()) << "a reported tile the new dabs miss";
    }
    int changed = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            if (std::memcmp(&before.at(x, y), &doc.canvas().at(x, y), sizeof(Rgba)) == 0)
                continue;
            ++changed;
            EXPECT_TRUE(reach.contains(x, y)) << x << "," << y << " changed outside the new dabs";
            EXPECT_TRUE(std::any_of(written.begin(), written.end(),
                                    [&](const Rect& r) { return r.contains(x, y); }))
                << x << "," << y << " changed outside the reported tiles";
        }
    EXPECT_GT(changed, 100);
    EXPECT_TRUE(doc.extend_stroke({}).empty());
    doc.commit();
    EXPECT_EQ(doc.operations().size(), 1u);
    EXPECT_EQ(doc.operations().front().samples.size(), 23u);
}

TEST(DocumentPending, ACancelledFillOrStrokeLeavesNoTrace) {
    const EPix e = render_sample_scene("boxes", {.width = 160, .height = 100});
    std::mt19937 rng(9);
    Document doc(e);
    doc.apply(fill(80, 50, {.material = true, .accumulation = true}));
    doc.apply(stroke(wander(rng, 12, e.width(), e.height()), {.radius = 5}, {}));
    doc.apply(stroke(wander(rng, 12, e.width(), e.height()), {.radius = 7}, {}));
    doc.undo(); // a redo step that a cancelled operation must keep
    const Plane<Rgba> canvas = doc.canvas();
    const Plane<float> accumulation = doc.accumulation();
    const std::vector<Operation> applied = doc.operations(), undone = doc.undone_operations();
    const std::size_t bytes = doc.history_bytes();
    auto expect_untouched = [&](const char* what) {
        EXPECT_EQ(doc.pending(), nullptr) << what;
        EXPECT_TRUE(test::same_bytes(doc.canvas(), canvas)) << what << ": canvas";
        EXPECT_TRUE(test::same_bytes(doc.accumulation(), accumulation)) << what << ": accumulation";
        EXPECT_EQ(doc.operations(), applied) << what;
        EXPECT_EQ(doc.undone_operations(), undone) << what;
        EXPECT_EQ(doc.history_bytes(), bytes) << what;
        EXPECT_TRUE(doc.can_redo()) << what;
    };

    const std::vector<Rect> filled = doc.begin(fill(10, 10, {.accumulation = true}));
    EXPECT_FALSE(filled.empty());
    ASSERT_NE(doc.pending(), nullptr);
    EXPECT_EQ(doc.pending()->kind, OperationKind::Fill);
    EXPECT_FALSE(test::same_bytes(doc.canvas(), canvas));
    EXPECT_EQ(doc.cancel(), filled) << "cancel reports the tiles it restored";
    expect_untouched("cancelled fill");

    doc.begin(stroke(wander(rng, 3, e.width(), e.height()), {.radius = 6}, {.accumulation = true}));
    doc.extend_stroke(wander(rng, 30, e.width(), e.height()));
    doc.cancel();
    expect_untouched("cancelled stroke");

    // The redo step still redoes, and the next stroke is painted on a clean scratch alpha.
    EXPECT_TRUE(doc.redo());
    Document fresh(e);
    for (const Operation& op : doc.operations())
        fresh.apply(op);
    EXPECT_TRUE(test::same_bytes(fresh.canvas(), doc.canvas()));
}

TEST(DocumentPending, CommittingRecordsOneStepAndDropsTheRedoSteps) {
    const EPix e = render_sample_scene("boxes", {.width = 120, .height = 80});
    Document doc(e);
    doc.apply(fill(60, 40, {}));
    doc.undo();
    doc.begin(fill(60, 40, {.material = true}));
    EXPECT_FALSE(doc.can_redo()) << "a pending operation will drop the redo steps";
    EXPECT_TRUE(doc.can_undo());
    doc.commit();
    EXPECT_EQ(doc.operations().size(), 1u);
    EXPECT_TRUE(doc.undone_operations().empty());
    // apply and undo commit a pending operation first.
    doc.begin(fill(5, 5, {}));
    doc.apply(fill(6, 6, {}));
    EXPECT_EQ(doc.operations().size(), 3u);
    doc.begin(fill(7, 7, {}));
    EXPECT_TRUE(doc.undo());
    EXPECT_EQ(doc.operations().size(), 3u);
    EXPECT_EQ(doc.undone_operations().size(), 1u);
}

TEST(DocumentPending, RefusalsLeaveNothingPending) {
    const EPix e = render_sample_scene("boxes", {.width = 120, .height = 80});
    Document doc(e);
    const Plane<Rgba> canvas = doc.canvas();
    EXPECT_THROW(doc.extend_stroke(std::vector<StrokeSample>{{.x = 1, .y = 1}}), ParameterError);
    // A plane lock without plane ids.
    EXPECT_THROW(doc.begin(stroke({{.x = 10, .y = 10}}, {.radius = 4}, {.plane = true})),
                 ParameterError);
    EXPECT_EQ(doc.pending(), nullptr);
    EXPECT_TRUE(test::same_bytes(doc.canvas(), canvas));
    doc.begin(fill(3, 3, {}));
    EXPECT_THROW(doc.extend_stroke(std::vector<StrokeSample>{{.x = 1, .y = 1}}), ParameterError)
        << "a fill does not grow";
    EXPECT_TRUE(doc.cancel().size() > 0);
    EXPECT_TRUE(test::same_bytes(doc.canvas(), canvas));
}
