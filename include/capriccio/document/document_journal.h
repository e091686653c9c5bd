#pragma once
/// Autosave: every change to a document is appended to a journal beside its file as it is made
/// (one line, written straight to the file), so that after a crash or a kill the next start
/// recovers exactly what was on screen. Format: docs/document-format.md.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "capriccio/document/document.h"
#include "capriccio/document/document_file.h"

namespace capriccio {

/// What a journal's events apply to: a saved document file (at the generation it had when the
/// journal began), or else an input picture opened afresh.
struct JournalBase {
    std::filesystem::path document;
    std::string generation;
    std::filesystem::path input;
    bool geometry = true; ///< input: attach its geometry (as the CLI and the app do)
};

/// The journal beside `document`: "NAME.capriccio.journal".
std::filesystem::path journal_path(const std::filesystem::path& document);

class DocumentJournal {
public:
    /// Starts a fresh journal at `path` (replacing any) about `base`. With `sync`, each append
    /// is also forced to the disk (fdatasync), which survives a power cut and not only a crash.
    /// Throws FileError.
    DocumentJournal(std::filesystem::path path, JournalBase base, bool sync = false);
    ~DocumentJournal();
    DocumentJournal(const DocumentJournal&) = delete;
    DocumentJournal& operator=(const DocumentJournal&) = delete;

    /// Appends an event, written before it returns. Throws FileError.
    void append_apply(const Operation& op);
    void append_undo();
    void append_redo();

    const std::filesystem::path& path() const noexcept { return m_path; }
    /// This journal's id and the events written since its base: what a save records.
    JournalMark mark() const { return {m_id, m_events}; }
    /// After a save of the snapshot taken at `mark` finished as `document` with `generation`:
    /// the journal begins again from that file, keeping the events made since the snapshot. The
    /// new journal replaces the old one atomically.
    void rebase(const std::filesystem::path& document, const std::string& generation,
                const JournalMark& mark);
    /// Removes the journal (the document was saved and closed cleanly).
    void discard();

private:
    void open_fresh(const std::vector<std::string>& events);
    void append_line(const std::string& json);

    std::filesystem::path m_path;
    JournalBase m_base;
    bool m_sync = false;
    int m_fd = -1;
    std::string m_id;
    std::uint64_t m_events = 0;
    std::vector<std::string> m_lines; ///< the events since the base, as written
};

struct RecoveredDocument {
    std::unique_ptr<Document> document;
    std::uint64_t events = 0;  ///< events replayed from the journal
    bool damaged_tail = false; ///< the last line was cut short (the crash came mid-write)
};

/// Rebuilds the document a journal describes: its base, then its events. Throws FileError or
/// FormatError (one line) when the base is missing or is not the one the journal began from.
RecoveredDocument recover_journal(const std::filesystem::path& journal,
                                  const DocumentSettings& settings = {});

} // namespace capriccio
