// History: undo restores every byte, redo equals the original, replay equals the live document,
// one thread equals many; tiles are snapshotted over any plane; the budget drops the oldest.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/document/tile_snapshot.h"
#include "capriccio/samples/sample_scenes.h"

#include "test_support.h"

#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

struct State {
    Plane<Rgba> canvas;
    Plane<float> depth;
    Plane<std::uint32_t> material;
    Plane<float> accumulation;
};

State state_of(const Document& d) {
    return {d.canvas(), d.depth(), d.material(), d.accumulation()};
}

void expect_state(const Document& d, const State& s, const char* what) {
    EXPECT_TRUE(test::same_bytes(d.canvas(), s.canvas)) << what << ": canvas";
    EXPECT_TRUE(test::same_bytes(d.depth(), s.depth)) << what << ": depth";
    EXPECT_TRUE(test::same_bytes(d.material(), s.material)) << what << ": material";
    EXPECT_TRUE(test::same_bytes(d.accumulation(), s.accumulation)) << what << ": accumulation";
}

/// Plane ids from the sample's objects: enough for the plane lock to have distinct regions.
Plane<std::uint32_t> object_ids(const EPix& e) {
    return *e.object;
}

/// A random operation of every kind, mode, colour source and lock (the `seed` fixes it).
Operation random_op(std::mt19937& rng, int w, int h, int index) {
    auto uni = [&](double lo, double hi) {
        return float(std::uniform_real_distribution<double>(lo, hi)(rng));
    };
    auto pick = [&](int n) { return int(rng() % unsigned(n)); };
    Operation op;
    const int kind = pick(20);
    if (kind == 0) {
        op.kind = OperationKind::Checkpoint;
        op.name = "c" + std::to_string(pick(3));
        return op;
    }
    if (kind == 1) {
        op.kind = OperationKind::ReleaseAccumulation;
        return op;
    }
    op.kind = kind < 5 ? OperationKind::Fill : OperationKind::Stroke;
    op.paint.mode = PaintMode(pick(8));
    op.paint.locks = {.material = pick(4) == 0,
                      .plane = pick(5) == 0,
                      .orientation = pick(6) == 0,
                      .colour = pick(8) == 0,
                      .depth_range = pick(6) == 0,
                      .background = pick(10) == 0,
                      .automatic = pick(5) == 0,
                      .accumulation = pick(3) == 0,
                      .colour_tolerance = uni(0.01, 0.2)};
    const int colour = pick(6);
    op.colour = {.kind = colour == 0   ? ColourKind::PickUp
                         : colour == 1 ? ColourKind::Checkpoint
                                       : ColourKind::Flat,
                 .flat = {uni(0, 1), uni(0, 1), uni(0, 1), uni(0.3, 1)},
                 .checkpoint = "c0"};
    op.seed = std::uint64_t(index) * 7919u;
    op.fill_x = uni(0, w);
    op.fill_y = uni(0, h);
    op.fill_opacity = uni(0.1, 1);
    const bool perspective = pick(2) == 0;
    op.brush = {.space = perspective ? BrushSpace::Perspective : BrushSpace::Paper,
                .radius = perspective ? uni(0.1, 1.5) : uni(1, 20),
                .hardness = uni(0, 1),
                .opacity = uni(0.1, 1),
                .flow = uni(0.1, 1),
                .spacing = uni(0.05, 0.5),
                .jitter = pick(3) == 0 ? uni(0, 1) : 0.0f,
                .pressure_to_size = Curve::identity()};
    const int n = 1 + pick(5);
    for (int i = 0; i < n; ++i)
        op.samples.push_back({.x = uni(-10, w + 10),
                              .y = uni(-10, h + 10),
                              .pressure = uni(0.2, 1),
                              .time = 0.01 * i});
    return op;
}

/// Applies `count` random operations; those whose checkpoint does not exist yet are skipped.
void apply_random(Document& doc, std::uint32_t seed, int count) {
    std::mt19937 rng(seed);
    for (int i = 0, applied = 0; applied < count; ++i) {
        const Operation op = random_op(rng, doc.input().width(), doc.input().height(), i);
        if (op.colour.kind == ColourKind::Checkpoint && op.kind != OperationKind::Checkpoint &&
            op.kind != OperationKind::ReleaseAccumulation && !doc.checkpoint("c0"))
            continue;
        doc.apply(op);
        ++applied;
    }
}

} // namespace

TEST(DocumentHistory, UndoOfTwoHundredRandomOperationsRestoresEveryByte) {
    const EPix e = render_sample_scene("boxes", {.width = 160, .height = 100});
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        Document doc(e);
        doc.set_plane_ids(object_ids(e));
        const State before = state_of(doc);
        apply_random(doc, seed, 200);
        const State after = state_of(doc);
        EXPECT_FALSE(test::same_bytes(after.canvas, before.canvas));
        int undone = 0;
        while (doc.undo())
            ++undone;
        EXPECT_EQ(undone, 200);
        expect_state(doc, before, "after undo");
        EXPECT_EQ(doc.checkpoint("c0"), nullptr);
        while (doc.redo()) {
        }
        expect_state(doc, after, "after redo");
        // Replay from the input gives the same document bit for bit.
        const Document replay = doc.replayed();
        expect_state(replay, after, "replay");
        EXPECT_EQ(replay.operations(), doc.operations());
    }
}

TEST(DocumentHistory, InterleavedUndoRedoAndNewOperations) {
    const EPix e = render_sample_scene("courtyard", {.width = 120, .height = 80});
    Document doc(e);
    doc.set_plane_ids(object_ids(e));
    std::vector<State> states{state_of(doc)};
    std::mt19937 rng(11);
    std::size_t depth = 0;
    for (int step = 0; step < 120; ++step) {
        const int action = int(rng() % 4u);
        if (action == 0 && depth > 0) {
            ASSERT_TRUE(doc.undo());
            --depth;
            expect_state(doc, states[depth], "undo");
        } else if (action == 1 && depth + 1 < states.size()) {
            ASSERT_TRUE(doc.redo());
            ++depth;
            expect_state(doc, states[depth], "redo");
        } else {
            Operation op = random_op(rng, e.width(), e.height(), step);
            if (op.colour.kind == ColourKind::Checkpoint && !doc.checkpoint("c0"))
                op.colour.kind = ColourKind::Flat;
            doc.apply(op);
            states.resize(++depth);
            states.push_back(state_of(doc));
            EXPECT_FALSE(doc.can_redo());
        }
    }
    expect_state(doc.replayed(), state_of(doc), "replay");
}

TEST(DocumentHistory, OneThreadEqualsMany) {
    const EPix e = render_sample_scene("city", {.width = 300, .height = 190});
    Document one(e, {.threads = 1}), many(e, {.threads = 4});
    for (Document* d : {&one, &many}) {
        d->set_plane_ids(object_ids(e));
        apply_random(*d, 5, 60);
    }
    expect_state(many, state_of(one), "4 threads");
}

TEST(DocumentHistory, RestoreFromACheckpointAndErase) {
    const EPix e = render_sample_scene("boxes", {.width = 160, .height = 100});
    Document doc(e);
    Operation fill;
    fill.kind = OperationKind::Fill;
    fill.colour = {.flat = {0.2f, 0.4f, 0.6f, 1}, .checkpoint = {}};
    doc.apply(fill);
    Operation save;
    save.kind = OperationKind::Checkpoint;
    save.name = "blue";
    doc.apply(save);
    const Plane<Rgba> blue = doc.canvas();
    fill.colour.flat = {1, 0, 0, 1};
    doc.apply(fill);
    Operation restore = fill;
    restore.paint.mode = PaintMode::Restore;
    restore.colour = {.kind = ColourKind::Checkpoint, .flat = {}, .checkpoint = "blue"};
    doc.apply(restore);
    EXPECT_TRUE(test::same_bytes(doc.canvas(), blue));
    Operation erase = fill;
    erase.paint.mode = PaintMode::Erase;
    doc.apply(erase);
    EXPECT_TRUE(test::same_bytes(doc.canvas(), e.colour));
    restore.colour.checkpoint = "missing";
    const State s = state_of(doc);
    EXPECT_THROW(doc.apply(restore), Error);
    expect_state(doc, s, "failed operation");
}

TEST(DocumentHistory, TheBudgetDropsTheOldestSteps) {
    const EPix e = render_sample_scene("boxes", {.width = 256, .height = 128});
    Document doc(e, {.memory_budget = 600 * 1024});
    Operation fill; // each whole-image fill keeps 8 tiles × 64 KiB of canvas
    fill.kind = OperationKind::Fill;
    for (int i = 0; i < 5; ++i) {
        fill.colour.flat = {0.1f * float(i), 0.5f, 0.5f, 1};
        doc.apply(fill);
        EXPECT_LE(doc.history_bytes(), doc.settings().memory_budget);
    }
    int undone = 0;
    while (doc.undo())
        ++undone;
    EXPECT_EQ(undone, 1);
    EXPECT_EQ(doc.operations().size(), 4u) << "dropped steps stay in the record for replay";
    EXPECT_TRUE(doc.redo());
    expect_state(doc.replayed(), state_of(doc), "replay after dropping");
}

TEST(DocumentTileSnapshot, CoversAnyPlaneDepthAndMaterialIncluded) {
    Plane<float> depth(150, 70, 3.0f);
    Plane<std::uint32_t> material(150, 70, 2u);
    Plane<Rgba> canvas(150, 70, Rgba{0.5f, 0.5f, 0.5f, 1});
    const auto d0 = depth;
    const auto m0 = material;
    const auto c0 = canvas;
    std::vector<PlaneBytes> planes{plane_bytes(depth), plane_bytes(material), plane_bytes(canvas)};
    TileRecorder recorder(planes, {1, 2, 0});
    std::mt19937 rng(3);
    for (int i = 0; i < 20; ++i) {
        const int x0 = int(rng() % 150u), y0 = int(rng() % 70u);
        const Rect r = Rect{x0, y0, x0 + 30, y0 + 9}.intersected({0, 0, 150, 70});
        recorder.before_write(r);
        for (int y = r.y0; y < r.y1; ++y)
            for (int x = r.x0; x < r.x1; ++x) {
                depth.at(x, y) = float(rng() % 100u);
                material.at(x, y) = std::uint32_t(rng());
                canvas.at(x, y).g = float(i);
            }
    }
    const auto d1 = depth;
    const auto m1 = material;
    const auto c1 = canvas;
    TileSnapshot snapshot = recorder.take();
    EXPECT_LT(snapshot.tiles.size(), 6u) << "only touched tiles are kept";
    snapshot.swap_with(planes);
    EXPECT_TRUE(test::same_bytes(depth, d0) && test::same_bytes(material, m0) &&
                test::same_bytes(canvas, c0));
    snapshot.swap_with(planes);
    EXPECT_TRUE(test::same_bytes(depth, d1) && test::same_bytes(material, m1) &&
                test::same_bytes(canvas, c1));
}
