// Autosave and recovery: every change is in the journal beside the document as it is made; a
// crash (kill -9) at any moment of a painting session or of a background save recovers exactly
// the canvas that was on screen, and the saved document file is never left broken.
#include "capriccio/core/error.h"
#include "capriccio/core/picture_digest.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/model/cutout_art.h"
#include "model_test_support.h"
#include "test_support.h"

#include <chrono>
#include <csignal>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

using namespace capriccio;

namespace {

Operation stroke(float y, Rgb c) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.colour.flat = {c.r, c.g, c.b, 1};
    op.brush = {.radius = 4, .hardness = 0.7f};
    op.samples = {{.x = 10, .y = y}, {.x = 80, .y = y + 5, .pressure = 0.5f}};
    return op;
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The base of a session: a small document saved.
std::filesystem::path base_document(const std::filesystem::path& dir) {
    auto d = test::sample_document("courtyard", 96, 64);
    d->apply(stroke(20, {1, 0, 0}));
    const auto file = dir / "base.capriccio";
    save_document(*d, file);
    return file;
}

} // namespace

TEST(DocumentJournal, RecoveryReplaysAppliesUndosAndRedosOnTheSavedDocument) {
    const auto dir = test::scratch_dir("journal");
    const auto file = base_document(dir);
    DocumentFileInfo info;
    auto live = open_document(file, {}, &info);
    {
        DocumentJournal journal(journal_path(file),
                                {.document = file, .generation = info.generation});
        auto apply = [&](const Operation& op) {
            live->apply(op);
            journal.append_apply(op);
        };
        apply(stroke(30, {0, 1, 0}));
        apply(test::place(model::make_cutout_art("person", 32), 48.5f, 50.5f));
        apply(stroke(40, {0, 0, 1}));
        live->undo();
        journal.append_undo();
        live->redo();
        journal.append_redo();
        live->undo();
        journal.append_undo();
        EXPECT_EQ(journal.mark().events, 6u);
    } // closed as a crash leaves it: the journal stays
    RecoveredDocument r = recover_journal(journal_path(file));
    EXPECT_EQ(r.events, 6u);
    EXPECT_FALSE(r.damaged_tail);
    EXPECT_TRUE(r.document->canvas() == live->canvas());
    EXPECT_TRUE(r.document->depth() == live->depth());
    EXPECT_EQ(r.document->operations(), live->operations());
    EXPECT_EQ(r.document->undone_operations(), live->undone_operations());

    // A line cut short by the crash is dropped; what came before it is recovered.
    std::string text = read_bytes(journal_path(file));
    std::ofstream(journal_path(file), std::ios::binary) << text.substr(0, text.size() - 7);
    r = recover_journal(journal_path(file));
    EXPECT_EQ(r.events, 5u);
    EXPECT_TRUE(r.damaged_tail);
    live->redo();
    EXPECT_TRUE(r.document->canvas() == live->canvas());
}

TEST(DocumentJournal, AfterASaveTheJournalGoesOnFromTheNewFile) {
    const auto dir = test::scratch_dir("journal-rebase");
    const auto file = base_document(dir);
    DocumentFileInfo info;
    auto live = open_document(file, {}, &info);
    DocumentJournal journal(journal_path(file), {.document = file, .generation = info.generation});
    live->apply(stroke(30, {0, 1, 0}));
    journal.append_apply(live->operations().back());
    const JournalMark mark = journal.mark();
    const DocumentSnapshot snapshot = snapshot_document(*live, mark);
    live->apply(stroke(40, {0, 0, 1})); // painting goes on while the save runs
    journal.append_apply(live->operations().back());
    const std::string generation = save_document(snapshot, file);
    // Killed here, between the save and the journal's rebase: the file took in one event.
    EXPECT_TRUE(recover_journal(journal_path(file)).document->canvas() == live->canvas());
    journal.rebase(file, generation, mark);
    RecoveredDocument r = recover_journal(journal_path(file));
    EXPECT_EQ(r.events, 1u) << "only the event made after the snapshot";
    EXPECT_TRUE(r.document->canvas() == live->canvas());
    // A journal that belongs to another version of the file is refused, not misapplied.
    save_document(*live, file);
    try {
        recover_journal(journal_path(file));
        ADD_FAILURE() << "a stale journal was applied";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("does not belong"), std::string::npos) << e.what();
    }
    journal.discard();
    EXPECT_FALSE(std::filesystem::exists(journal_path(file)));
}

// The CLI's hidden `document session` paints, journals and saves in the background; it is
// killed at 50 random moments (some of them in the middle of a save).
TEST(DocumentJournal, KillNineAtFiftyRandomMomentsLosesNothing) {
    const auto dir = test::scratch_dir("journal-kill");
    const auto base = base_document(dir);
    std::mt19937 random(20261214);
    int during_save = 0;
    for (int trial = 0; trial < 50; ++trial) {
        const auto file = dir / fmt::format("trial{}.capriccio", trial);
        std::filesystem::copy_file(base, file);
        const std::string before = read_bytes(file);
        int out[2];
        ASSERT_EQ(::pipe(out), 0);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], 1);
        posix_spawn_file_actions_addclose(&actions, out[0]);
        const std::string seed = std::to_string(trial + 1);
        const std::string path = file.string();
        std::vector<std::string> args = {CAPRICCIO_CLI, "document", "session",      path,
                                         "--steps",     "40",       "--save-every", "7",
                                         "--seed",      seed};
        std::vector<char*> argv;
        for (std::string& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t child = 0;
        ASSERT_EQ(posix_spawn(&child, CAPRICCIO_CLI, &actions, nullptr, argv.data(), environ), 0);
        posix_spawn_file_actions_destroy(&actions);
        ::close(out[1]);
        // Kill after a random number of reported lines and a random few hundred microseconds.
        const int kill_after = std::uniform_int_distribution<int>(0, 100)(random);
        const int delay_us = std::uniform_int_distribution<int>(0, 400)(random);
        std::string seen, pending;
        std::string last_done_digest, next_digest;
        bool saving = false;
        int lines = 0;
        std::string text;
        char buf[4096];
        while (lines < kill_after) {
            const ssize_t n = ::read(out[0], buf, sizeof buf);
            if (n <= 0)
                break;
            text.append(buf, std::size_t(n));
            for (std::size_t nl; (nl = text.find('\n')) != std::string::npos;
                 text.erase(0, nl + 1)) {
                const std::string line = text.substr(0, nl);
                ++lines;
                if (line.rfind("next ", 0) == 0)
                    next_digest = line.substr(5);
                else if (line == "done")
                    last_done_digest = next_digest;
                else if (line == "saving")
                    saving = true;
                else if (line == "saved")
                    saving = false;
            }
        }
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        // Lines written before the kill but not read yet still count as seen on screen.
        for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) > 0;)
            text.append(buf, std::size_t(n));
        ::close(out[0]);
        for (std::size_t nl; (nl = text.find('\n')) != std::string::npos; text.erase(0, nl + 1)) {
            const std::string line = text.substr(0, nl);
            if (line.rfind("next ", 0) == 0)
                next_digest = line.substr(5);
            else if (line == "done")
                last_done_digest = next_digest;
            else if (line == "saving")
                saving = true;
            else if (line == "saved")
                saving = false;
        }
        during_save += saving;
        // The document file is whole: the one copied in, or a complete later save.
        auto saved = open_document(file, {.verify = true});
        ASSERT_TRUE(saved) << "trial " << trial;
        if (!std::filesystem::exists(journal_path(file))) { // killed before the journal began
            EXPECT_EQ(read_bytes(file), before);
            continue;
        }
        const RecoveredDocument r = recover_journal(journal_path(file));
        const std::string got = fmt::format("{:016x}", picture_digest(r.document->canvas()));
        if (last_done_digest.empty()) // nothing journalled yet: the file as it was on screen
            last_done_digest = fmt::format("{:016x}", picture_digest(saved->canvas()));
        EXPECT_TRUE(got == last_done_digest || got == next_digest)
            << "trial " << trial << ": recovered " << got << ", on screen " << last_done_digest
            << " (or " << next_digest << " if journalled)";
    }
    RecordProperty("kills_during_a_save", during_save);
    EXPECT_GE(during_save, 3) << "too few kills landed in a save to test it";
}
