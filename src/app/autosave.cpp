#include "autosave.h"

#include <algorithm>
#include <system_error>
#include <utility>

namespace capriccio::app {

bool HistoryLine::same_applied(const HistoryLine& other) const {
    return applied == other.applied &&
           std::equal(operations.begin(), operations.begin() + std::ptrdiff_t(applied),
                      other.operations.begin());
}

HistoryLine history_line(const Document& document) {
    HistoryLine line{.operations = document.operations()};
    line.applied = line.operations.size();
    std::vector<Operation> undone = document.undone_operations();
    line.operations.insert(line.operations.end(), std::make_move_iterator(undone.begin()),
                           std::make_move_iterator(undone.end()));
    return line;
}

std::vector<JournalEvent> journal_events(const HistoryLine& from, const HistoryLine& to) {
    using Kind = JournalEvent::Kind;
    std::vector<JournalEvent> events;
    const auto mismatch = std::mismatch(from.operations.begin(), from.operations.end(),
                                        to.operations.begin(), to.operations.end())
                              .first;
    const std::size_t common = std::size_t(mismatch - from.operations.begin());
    std::size_t cursor = from.applied;
    // Steps within the common part are undone and redone; past it, `to` has operations of its
    // own, which are applied from the end of the common part (dropping `from`'s redo steps).
    const std::size_t meet = to.operations.size() > common ? common : to.applied;
    for (; cursor > meet; --cursor)
        events.push_back({.kind = Kind::Undo});
    for (; cursor < meet; ++cursor)
        events.push_back({.kind = Kind::Redo});
    if (to.operations.size() > common) {
        for (std::size_t i = common; i < to.operations.size(); ++i)
            events.push_back({.kind = Kind::Apply, .operation = i});
        for (std::size_t i = to.applied; i < to.operations.size(); ++i)
            events.push_back({.kind = Kind::Undo});
    }
    return events;
}

void Autosave::start(const std::filesystem::path& path, JournalBase base, HistoryLine state) {
    auto journal = std::make_unique<DocumentJournal>(path, std::move(base));
    if (m_journal && m_journal->path() != path)
        m_journal->discard();
    m_journal = std::move(journal);
    m_known = std::move(state);
}

void Autosave::sync(const HistoryLine& now) {
    if (!m_journal)
        return;
    if (now == m_known)
        return;
    try {
        for (const JournalEvent& e : journal_events(m_known, now)) {
            switch (e.kind) {
            case JournalEvent::Kind::Apply:
                m_journal->append_apply(now.operations[e.operation]);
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
    // When `now` is a prefix of what the journal knows (redo steps dropped), the journal keeps
    // its longer line: the canvas is the same and the next comparison starts from it.
    if (now.operations.size() >= m_known.operations.size() ||
        !std::equal(now.operations.begin(), now.operations.end(), m_known.operations.begin()))
        m_known = now;
    else
        m_known.applied = now.applied;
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
