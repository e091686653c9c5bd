// The app's autosave: the journal events that take one history to another, and a journal kept
// level with a document through the painter's ways of changing it recovers that very document.
#include "autosave.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/samples/sample_scenes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

namespace capriccio::app {
namespace {

using Kind = JournalEvent::Kind;

Operation stroke(float x, float r = 4) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.colour.flat = {x / 100, 0.5f, 0.2f, 1};
    op.brush = {.radius = r, .hardness = 0.5f};
    op.samples = {{.x = x, .y = 10, .pressure = 1}, {.x = x + 20, .y = 30, .pressure = 1}};
    return op;
}

/// What a journal replaying `events` on `from` ends at, checking each event can be replayed.
HistoryLine replay(HistoryLine from, const HistoryLine& to,
                   const std::vector<JournalEvent>& events) {
    HistoryLine h = from;
    for (const JournalEvent& e : events) {
        if (e.kind == Kind::Undo) {
            EXPECT_GT(h.applied, 0u);
        } else if (e.kind == Kind::Redo) {
            EXPECT_LT(h.applied, h.steps.size());
        }
        h = after_events(h, to, {e});
    }
    EXPECT_EQ(h, after_events(from, to, events));
    return h;
}

TEST(AutosaveEvents, NothingChangedWritesNothing) {
    const HistoryLine h{.steps = {1, 2}, .applied = 1};
    EXPECT_TRUE(journal_events(h, h).empty());
}

TEST(AutosaveEvents, UndoRedoAndANewStrokeAreTheirOwnEvents) {
    const HistoryLine two{.steps = {1, 2}, .applied = 2};
    HistoryLine undone = two;
    undone.applied = 1;
    EXPECT_EQ(journal_events(two, undone), (std::vector<JournalEvent>{{.kind = Kind::Undo}}));
    EXPECT_EQ(journal_events(undone, two), (std::vector<JournalEvent>{{.kind = Kind::Redo}}));
    // A new stroke after an undo drops the redo step: one apply.
    const HistoryLine branched{.steps = {1, 3}, .applied = 2};
    EXPECT_EQ(journal_events(undone, branched),
              (std::vector<JournalEvent>{{.kind = Kind::Apply, .operation = 1}}));
    // A fill applied then taken back (cancelled) in between: nothing to write, no fill to
    // replay on recovery.
    HistoryLine cancelled = undone;
    cancelled.steps[1] = 9;
    EXPECT_TRUE(journal_events(undone, cancelled).empty());
}

TEST(AutosaveEvents, StepsAreNumberedOnceInTheProcess) {
    Document a(render_sample_scene("boxes", {.width = 32, .height = 24}));
    Document b(render_sample_scene("boxes", {.width = 32, .height = 24}));
    a.apply(stroke(5));
    b.apply(stroke(5));
    EXPECT_NE(a.step_serials(), b.step_serials()) << "the same stroke in another document";
    const std::vector<std::uint64_t> one = a.step_serials();
    ASSERT_EQ(one.size(), 1u);
    a.undo();
    EXPECT_EQ(history_line(a), (HistoryLine{.steps = one, .applied = 0}));
    a.redo();
    EXPECT_EQ(history_line(a), (HistoryLine{.steps = one, .applied = 1}));
    EXPECT_EQ(a.step_operation(0), stroke(5));
    // The same stroke made again is another step: the journal must write it.
    a.undo();
    a.apply(stroke(5));
    EXPECT_NE(a.step_serials(), one);
    EXPECT_EQ(journal_events({.steps = one, .applied = 1}, history_line(a)).size(), 2u);
}

TEST(AutosaveEvents, AnyTwoHistoriesMeetAfterTheEvents) {
    // Random histories sharing prefixes: the events always take the journal to the same
    // applied steps (the canvas), whatever came before.
    std::mt19937 random(7);
    HistoryLine known; // what the journal knows, trial after trial
    for (int trial = 0; trial < 500; ++trial) {
        auto line = [&] {
            HistoryLine h;
            const int n = int(random() % 6);
            for (int i = 0; i < n; ++i)
                h.steps.push_back(random() % 3);
            h.applied = h.steps.empty() ? 0 : random() % (h.steps.size() + 1);
            return h;
        };
        const HistoryLine from = line(), to = line();
        const HistoryLine reached = replay(from, to, journal_events(from, to));
        EXPECT_TRUE(reached.same_applied(to)) << "trial " << trial;
        known = replay(known, to, journal_events(known, to));
        EXPECT_TRUE(known.same_applied(to)) << "trial " << trial << ", chained";
    }
}

TEST(Autosave, AJournalKeptLevelRecoversTheDocument) {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio-autosave-test";
    std::filesystem::create_directories(dir);
    const auto input = dir / "boxes.epix.exr";
    Document doc(render_sample_scene("boxes", {.width = 96, .height = 64}));
    // The journal's base is the input picture, as the app's is for a picture never saved.
    save_epix(doc.input(), input);
    const auto journal = journal_path(input);
    Autosave autosave;
    autosave.start(journal, {.input = input, .geometry = false}, history_line(doc));
    // The painter's ways: a stroke, several, undo of two at once (a history click), a new
    // stroke over the redo steps, a redo.
    doc.apply(stroke(5));
    autosave.sync(history_line(doc), doc);
    doc.apply(stroke(30, 6));
    doc.apply(stroke(50));
    autosave.sync(history_line(doc), doc);
    doc.undo();
    doc.undo();
    autosave.sync(history_line(doc), doc);
    doc.apply(stroke(60, 8));
    doc.undo();
    autosave.sync(history_line(doc), doc);
    doc.redo();
    autosave.sync(history_line(doc), doc);
    autosave.close(); // as a kill leaves it
    ASSERT_TRUE(std::filesystem::exists(journal));
    const RecoveredDocument r = recover_journal(journal);
    EXPECT_EQ(r.document->canvas(), doc.canvas());
    EXPECT_EQ(r.document->operations(), doc.operations());
    EXPECT_FALSE(r.damaged_tail);
    // Discard removes it.
    Autosave again;
    again.start(journal, {.input = input, .geometry = false}, history_line(doc));
    again.discard();
    EXPECT_FALSE(std::filesystem::exists(journal));
}

} // namespace
} // namespace capriccio::app
