#include "autosave.h"

#include <algorithm>
#include <system_error>
#include <utility>

namespace capriccio::app {

bool HistoryLine::same_applied(const HistoryLine& other) const {
    return applied == other.applied &&
           std::equal(steps.begin(), steps.begin() + std::ptrdiff_t(applied), other.steps.begin());
}

HistoryLine history_line(const Document& document) {
    return {.steps = document.step_serials(), .applied = document.applied_steps()};
}

std::vector<JournalEvent> journal_events(const HistoryLine& from, const HistoryLine& to) {
    using Kind = JournalEvent::Kind;
    std::vector<JournalEvent> events;
    const auto mismatch =
        std::mismatch(from.steps.begin(), from.steps.end(), to.steps.begin(), to.steps.end()).first;
    const std::size_t common = std::size_t(mismatch - from.steps.begin());
    // Within the common part, steps are undone and redone; past it, `to`'s own applied
    // operations are applied. Its undone ones are not written: the canvas does not need them
    // (a cancelled fill is not replayed on recovery), and a later redo is an apply then.
    const std::size_t meet = std::min(common, to.applied);
    std::size_t cursor = from.applied;
    for (; cursor > meet; --cursor)
        events.push_back({.kind = Kind::Undo});
    for (; cursor < meet; ++cursor)
        events.push_back({.kind = Kind::Redo});
    for (; cursor < to.applied; ++cursor)
        events.push_back({.kind = Kind::Apply, .operation = cursor});
    return events;
}

HistoryLine after_events(HistoryLine from, const HistoryLine& to,
                         const std::vector<JournalEvent>& events) {
    for (const JournalEvent& e : events) {
        switch (e.kind) {
        case JournalEvent::Kind::Undo:
            --from.applied;
            break;
        case JournalEvent::Kind::Redo:
            ++from.applied;
            break;
        case JournalEvent::Kind::Apply:
            from.steps.resize(from.applied);
            from.steps.push_back(to.steps[e.operation]);
            ++from.applied;
            break;
        }
    }
    return from;
}

void Autosave::start(const std::filesystem::path& path, JournalBase base, HistoryLine state) {
    auto journal = std::make_unique<DocumentJournal>(path, std::move(base));
    if (m_journal && m_journal->path() != path)
        m_journal->discard();
    m_journal = std::move(journal);
    m_known = std::move(state);
}

void Autosave::sync(const HistoryLine& now, const Document& document) {
    if (!m_journal)
        return;
    if (now == m_known)
        return;
    const std::vector<JournalEvent> events = journal_events(m_known, now);
    try {
        for (const JournalEvent& e : events) {
            switch (e.kind) {
            case JournalEvent::Kind::Apply:
                m_journal->append_apply(document.step_operation(e.operation));
                break;
            case JournalEvent::Kind::Undo:
                m_journal->append_undo();
                break;
            case JournalEvent::Kind::Redo:
                m_journal->append_redo();
                break;
            }
        }
    } catch (...) {
        // A journal that missed an event would recover something else: it stops here, and the
        // file is left for what it holds.
        close();
        throw;
    }
    m_known = after_events(std::move(m_known), now, events);
}

void Autosave::saved(const std::filesystem::path& document, const std::string& generation,
                     const JournalMark& mark, HistoryLine state) {
    if (m_journal && m_journal->path() == journal_path(document) &&
        mark.id == m_journal->mark().id) {
        m_journal->rebase(document, generation, mark);
        return;
    }
    // Saved somewhere else (or the journal began after the snapshot): a journal beside the new
    // file, from the saved history; the next sync appends what was done since.
    start(journal_path(document),
          {.document = document, .generation = generation, .geometry = false}, std::move(state));
}

void Autosave::discard() {
    if (m_journal)
        m_journal->discard();
    m_journal.reset();
}

void Autosave::close() noexcept {
    m_journal.reset();
}

} // namespace capriccio::app
