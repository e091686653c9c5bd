#pragma once
/// The app's side of autosave: keeps the journal beside the document (document_journal.h) level
/// with the document's history. The painter changes the history in its own ways (a history
/// click undoes several steps at once, a cancelled fill leaves no step), so the journal is not
/// told of each call: between frames, once nothing is in progress, the history's step numbers
/// are compared with those the journal describes and the difference is appended.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "capriccio/document/document.h"
#include "capriccio/document/document_journal.h"

namespace capriccio::app {

/// A history as a line of steps with a cursor: the applied ones, then the undone ones in redo
/// order. Steps are the document's numbers (Document::step_serials), so that keeping the journal
/// level costs a comparison of numbers, not of every operation, however long the history.
struct HistoryLine {
    std::vector<std::uint64_t> steps;
    std::size_t applied = 0;
    bool operator==(const HistoryLine&) const = default;
    /// Both have the same operations applied (the canvas is the same; redo steps may differ).
    bool same_applied(const HistoryLine& other) const;
};

HistoryLine history_line(const Document& document);

/// A journal event: `apply` (an operation), `undo` or `redo`.
struct JournalEvent {
    enum class Kind { Apply, Undo, Redo } kind = Kind::Apply;
    std::size_t operation = 0; ///< Apply: the index in `to.steps`
    bool operator==(const JournalEvent&) const = default;
};
/// The events that take a document at `from` to the same applied operations as `to` (the same
/// canvas). `to`'s undone operations are not written unless they are `from`'s too.
std::vector<JournalEvent> journal_events(const HistoryLine& from, const HistoryLine& to);
/// The history a document at `from` has after `events` (of journal_events(from, to)).
HistoryLine after_events(HistoryLine from, const HistoryLine& to,
                         const std::vector<JournalEvent>& events);

class Autosave {
public:
    /// Starts a journal at `path` about `base`, for a document whose history is `state` (the
    /// base's). A journal this one had is removed once the new one is written. Throws FileError.
    void start(const std::filesystem::path& path, JournalBase base, HistoryLine state);
    /// Appends what changed since the last call for the history of `document` to be `now`
    /// (its history_line). Throws FileError (autosave then stops; the document is untouched).
    void sync(const HistoryLine& now, const Document& document);
    /// After a save of the snapshot taken at `mark` (whose history was `state`) finished as
    /// `document` with `generation`: the journal goes on from that file, beside it.
    void saved(const std::filesystem::path& document, const std::string& generation,
               const JournalMark& mark, HistoryLine state);
    /// Removes the journal (its work is saved or thrown away).
    void discard();
    /// Closes the journal and leaves it on disk (for the next start to recover).
    void close() noexcept;

    bool active() const noexcept { return m_journal != nullptr; }
    JournalMark mark() const { return m_journal ? m_journal->mark() : JournalMark{}; }
    /// The journal's file, or empty.
    std::filesystem::path path() const {
        return m_journal ? m_journal->path() : std::filesystem::path{};
    }

private:
    std::unique_ptr<DocumentJournal> m_journal;
    HistoryLine m_known; ///< the history the journal's events lead to
};

} // namespace capriccio::app
