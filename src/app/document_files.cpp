// Save, Save As, Export, autosave and recovery in the app. Saving copies a snapshot of the
// document on the UI thread (a memory copy) and writes it on a worker, through a temporary file
// renamed into place, while the artist goes on painting; the journal beside the document takes
// each finished change as it is made, and a save rebases it. A failure changes nothing but the
// message shown: the document keeps its changes and its file stays as it was.
#include "app.h"
#include "capriccio/core/error.h"
#include "capriccio/document/document_export.h"
#include "capriccio/document/document_file.h"

#include <GLFW/glfw3.h>

#include <cmath>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <imgui.h>

namespace capriccio::app {
namespace {

std::filesystem::path absolute_path(const std::filesystem::path& p) {
    std::error_code ec;
    const std::filesystem::path a = std::filesystem::absolute(p, ec);
    return ec ? p : a.lexically_normal();
}

} // namespace

bool App::file_event(const InputEvent& e, const UiCapture& capture) {
    if (e.kind != InputEventKind::Key)
        return false;
    // A question or dialog is up: its keys are its own (N must not pick a tool meanwhile).
    const bool press = e.action == KeyAction::Press;
    const bool enter = e.key == GLFW_KEY_ENTER || e.key == GLFW_KEY_KP_ENTER;
    if (!m_ui.unsaved_question.empty()) {
        if (press && (enter || e.key == GLFW_KEY_N || e.key == GLFW_KEY_ESCAPE))
            execute({.kind = CommandKind::AnswerUnsaved,
                     .argument = enter                 ? "save"
                                 : e.key == GLFW_KEY_N ? "discard"
                                                       : "cancel"});
        return true;
    }
    if (!m_ui.recovery_question.empty()) {
        if (press && enter)
            execute({.kind = CommandKind::AnswerRecovery, .argument = "recover"});
        return true;
    }
    if (m_ui.file_popup_open)
        return true;
    if (m_import.running() && press && e.key == GLFW_KEY_ESCAPE) {
        execute({.kind = CommandKind::CancelImport});
        return true;
    }
    if (capture.keyboard || e.action != KeyAction::Press || !(e.mods & kModCtrl))
        return false;
    const bool shift = (e.mods & kModShift) != 0;
    if (e.key == GLFW_KEY_I && !shift) {
        execute({.kind = CommandKind::ShowImportDialog});
        return true;
    }
    if (e.key == GLFW_KEY_S) {
        execute({.kind = shift ? CommandKind::ShowSaveAsDialog : CommandKind::Save});
        return true;
    }
    if (e.key == GLFW_KEY_E && shift) {
        execute({.kind = CommandKind::ShowExportDialog});
        return true;
    }
    return false;
}

bool App::hold_for_unsaved(const Command& command) {
    const bool quit = command.kind == CommandKind::Quit;
    if (!quit && command.kind != CommandKind::Open && command.kind != CommandKind::OpenSample)
        return false;
    sync_journal(); // a change of this very frame counts
    const bool answered = std::exchange(m_unsaved_answered, false);
    if (!m_document || !m_dirty || answered) {
        if (quit)
            m_close_confirmed = true;
        return false;
    }
    if (!m_ui.unsaved_question.empty() || m_after_unsaved)
        return true; // already asking
    m_after_unsaved = command;
    m_ui.unsaved_question =
        fmt::format("{} has changes that are not saved.\nSave them before {}?", m_source.label(),
                    quit ? "quitting" : "opening another picture");
    return true;
}

bool App::may_close() {
    if (m_close_confirmed || !m_dirty)
        return true;
    m_window.cancel_close();
    hold_for_unsaved({.kind = CommandKind::Quit});
    return false;
}

void App::execute_file_command(const Command& command) {
    // Mid-stroke, mid-fill or mid-save, a save or export waits for the end (file_frame).
    const bool busy_document = m_painter.stroking() || m_fill_job.running() || m_save_job.running();
    switch (command.kind) {
    case CommandKind::Save:
        if (busy_document)
            m_deferred = command;
        else if (m_save_path.empty())
            execute({.kind = CommandKind::ShowSaveAsDialog});
        else
            start_save(m_save_path);
        break;
    case CommandKind::ShowSaveAsDialog: {
        if (!m_document)
            break;
        const std::filesystem::path suggested = !m_save_path.empty() ? m_save_path
                                                : m_source.path.empty()
                                                    ? absolute_path(m_source.sample)
                                                    : absolute_path(m_source.path);
        m_ui.save_path = without_picture_extensions(suggested).string() + ".capriccio";
        m_ui.show_save_dialog = true;
        break;
    }
    case CommandKind::SaveAs: {
        std::filesystem::path path = command.argument;
        if (!path.has_extension())
            path += ".capriccio";
        if (path.extension() != ".capriccio") {
            // Never a document written over a picture: the input, say, that the journal needs.
            show_file_error("Could not save",
                            "a document is saved as NAME.capriccio, not " +
                                path.filename().string() + "; File > Export writes pictures",
                            "Nothing was written; the document keeps its changes.");
            m_after_unsaved.reset();
        } else if (busy_document) {
            m_deferred = Command{.kind = CommandKind::SaveAs, .argument = path.string()};
        } else {
            start_save(path);
        }
        break;
    }
    case CommandKind::ShowExportDialog: {
        if (!m_document)
            break;
        const std::filesystem::path base = !m_save_path.empty()    ? m_save_path
                                           : m_source.path.empty() ? absolute_path(m_source.sample)
                                                                   : absolute_path(m_source.path);
        if (m_ui.export_path.empty())
            m_ui.export_path = without_picture_extensions(base).string() + ".png";
        m_ui.show_export_dialog = true;
        break;
    }
    case CommandKind::Export:
        if (m_painter.stroking() || m_fill_job.running() || m_export_job.running())
            m_deferred = command;
        else
            export_to(command.argument);
        break;
    case CommandKind::AnswerUnsaved:
        answer_unsaved(command.argument);
        break;
    case CommandKind::AnswerRecovery:
        answer_recovery(command.argument == "recover");
        break;
    default:
        break;
    }
}

void App::file_frame() {
    // The window manager's close button (or Alt+F4) with unsaved changes: asked first.
    // A quit that was let go lasts only while the window closes (a test may take it back).
    if (m_window.should_close())
        may_close();
    else
        m_close_confirmed = false;
    poll_save();
    poll_export();
    if (m_deferred && !m_painter.stroking() && !m_fill_job.running() && !m_save_job.running() &&
        !m_export_job.running())
        execute(*std::exchange(m_deferred, std::nullopt));
    sync_journal();
    const std::string title =
        "Capriccio - " + document_title() +
        (m_geometry_job.running() || m_geometry_wanted ? " - deriving geometry" : "");
    if (title != m_title) {
        m_window.set_title(title);
        m_title = title;
    }
    draw_save_progress();
    std::vector<Command> commands;
    draw_file_popups(m_ui, panel_context(), commands);
    for (const Command& c : commands)
        execute(c);
}

std::string App::document_title() const {
    if (!m_document)
        return m_source.label();
    return m_source.label() + (m_dirty ? " *" : "");
}

void App::start_autosave(OpenedDocument& opened) {
    // The document before this one was saved, or its changes were let go: its journal goes.
    m_autosave.discard();
    m_recovered.reset();
    m_ui.recovery_question.clear();
    m_ui.export_path.clear(); // suggested afresh from this document's name
    m_save_path = opened.document_file ? absolute_path(m_source.path) : std::filesystem::path{};
    m_saved = history_line(*m_document);
    m_saved_generation = opened.generation;
    m_dirty = false;
    m_synced_revision = m_painter.revision();
    if (m_source.path.empty())
        return; // a built-in sample has no file beside which to journal: from its first save
    const std::filesystem::path journal = journal_path(m_source.path);
    if (!opened.recovery_error.empty()) {
        // Kept aside, not overwritten: what it holds may still be worth something to someone.
        const std::filesystem::path aside = journal.string() + ".unreadable";
        std::error_code ec;
        std::filesystem::rename(journal, aside, ec);
        set_status(fmt::format("The autosave journal could not be read ({}); it is kept as {}",
                               opened.recovery_error, aside.filename().string()),
                   true);
    }
    if (opened.recovered) {
        // The journal stays as it is until the artist chooses.
        m_recovered = std::move(opened.recovered);
        m_ui.recovery_question = fmt::format(
            "{} has {} change(s) that were never saved: the last session did not close\n"
            "cleanly. Recover them from the autosave journal, or discard them?{}",
            m_source.label(), opened.recovered_events,
            opened.recovered_damaged ? "\n(The very last change was cut short and is lost.)" : "");
        return;
    }
    begin_journal();
}

void App::begin_journal() {
    if (m_source.path.empty())
        return;
    const std::filesystem::path file = absolute_path(m_source.path);
    // Events apply to the document file at the generation it was opened at, or to the input
    // picture opened afresh.
    JournalBase base = m_save_path.empty()
                           ? JournalBase{.input = file, .geometry = true}
                           : JournalBase{.document = file, .generation = m_saved_generation};
    try {
        m_autosave.start(journal_path(file), std::move(base), m_saved);
    } catch (const Error& e) {
        set_status(std::string("Autosave is off: ") + e.what(), true);
    }
}

void App::sync_journal() {
    if (!m_document || m_painter.stroking() || m_fill_job.running() ||
        m_painter.revision() == m_synced_revision || m_recovered)
        return;
    m_synced_revision = m_painter.revision();
    HistoryLine now = history_line(*m_document);
    m_dirty = !now.same_applied(m_saved);
    if (!m_autosave.active())
        return;
    try {
        m_autosave.sync(now, *m_document);
    } catch (const Error& e) {
        set_status(std::string("Autosave stopped: ") + e.what(), true);
    }
}

void App::start_save(const std::filesystem::path& path) {
    if (!m_document)
        return;
    if (m_save_job.running()) { // execute_file_command waits; this is for safety
        m_deferred = Command{.kind = CommandKind::SaveAs, .argument = path.string()};
        return;
    }
    // The journal first, so that the snapshot's mark covers every change it holds.
    m_synced_revision = ~std::uint64_t(0);
    sync_journal();
    m_saving_to = absolute_path(path);
    m_saving_mark = m_autosave.mark();
    m_saving_line = history_line(*m_document);
    m_saving_document = m_document;
    m_save_started = glfwGetTime();
    std::shared_ptr<const DocumentSnapshot> snapshot;
    if (const auto failure = [&]() -> std::optional<std::string> {
            try {
                snapshot = std::make_shared<const DocumentSnapshot>(
                    snapshot_document(*m_document, m_saving_mark));
            } catch (const std::bad_alloc&) {
                return "out of memory for the copy a save writes";
            }
            return std::nullopt;
        }()) {
        show_file_error("Could not save", *failure, "The document keeps its changes.");
        m_after_unsaved.reset();
        return;
    }
    m_save_job.start([snapshot, to = m_saving_to] { return save_document(*snapshot, to); });
    set_status("Saving " + m_saving_to.filename().string() + "...", false);
}

void App::poll_save() {
    if (!m_save_job.ready())
        return;
    std::string generation;
    const auto failure = error_of([&] { generation = m_save_job.take(); });
    const std::shared_ptr<Document> saved = std::exchange(m_saving_document, nullptr);
    const std::string name = m_saving_to.filename().string();
    if (failure) {
        m_after_unsaved.reset();
        show_file_error("Could not save", *failure,
                        "Nothing was written over " + name + "; the document keeps its changes.");
        return;
    }
    const double seconds = glfwGetTime() - m_save_started;
    if (saved != m_document) { // another document was opened meanwhile
        set_status(fmt::format("Saved {} in {:.2f} s", name, seconds), false);
        return;
    }
    m_save_path = m_saving_to;
    m_source = {.path = m_saving_to};
    m_saved = std::move(m_saving_line);
    m_saved_generation = generation;
    m_synced_revision = ~std::uint64_t(0); // dirty again if painted on meanwhile
    try {
        m_autosave.saved(m_save_path, generation, m_saving_mark, m_saved);
        set_status(fmt::format("Saved {} in {:.2f} s", name, seconds), false);
    } catch (const Error& e) {
        set_status(fmt::format("Saved {}, but autosave is off: {}", name, e.what()), true);
    }
    sync_journal();
    if (m_after_unsaved) {
        m_unsaved_answered = true;
        execute(*std::exchange(m_after_unsaved, std::nullopt));
    }
}

void App::draw_save_progress() {
    const bool saving = m_save_job.running();
    if (!saving && !m_export_job.running())
        return;
    // The writers do not report how far they are: the bar sweeps while the seconds count.
    const double t = glfwGetTime() - (saving ? m_save_started : m_export_started);
    const ScreenRect& c = m_layout.canvas;
    ImGui::SetNextWindowPos(ImVec2(float(c.x + c.width / 2), float(c.y + c.height - 60)),
                            ImGuiCond_Always, ImVec2(0.5f, 0));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoInputs;
    if (ImGui::Begin("##save progress", nullptr, flags)) {
        ImGui::Text("%s %s: %.1f s (painting goes on)", saving ? "Saving" : "Exporting",
                    (saving ? m_saving_to : m_exporting_to).filename().c_str(), t);
        ImGui::ProgressBar(float(0.5 + 0.5 * std::sin(t * 3.0)), ImVec2(240, 0), "");
    }
    ImGui::End();
}

void App::export_to(const std::filesystem::path& path) {
    if (!m_document)
        return;
    // The copy is made here, between strokes; the file is written on another thread.
    std::shared_ptr<const DocumentSnapshot> snapshot;
    try {
        snapshot = std::make_shared<const DocumentSnapshot>(snapshot_document(*m_document));
    } catch (const std::bad_alloc&) {
        show_file_error("Could not export", "out of memory for the copy an export writes",
                        "The document is unchanged.");
        return;
    }
    m_exporting_to = path;
    m_export_started = glfwGetTime();
    m_export_job.start([snapshot, path, options = ExportOptions{.bits = m_ui.export_bits}] {
        export_document(*snapshot, path, options);
    });
    set_status("Exporting " + path.filename().string() + "...", false);
}

void App::poll_export() {
    if (!m_export_job.ready())
        return;
    if (const auto failure = error_of([&] { m_export_job.take(); })) {
        show_file_error("Could not export", *failure, "The document is unchanged.");
        return;
    }
    set_status(fmt::format("Exported {} in {:.2f} s", m_exporting_to.filename().string(),
                           glfwGetTime() - m_export_started),
               false);
}

void App::answer_unsaved(const std::string& answer) {
    m_ui.unsaved_question.clear();
    if (answer == "save" && m_after_unsaved) {
        // The held command waits for the save (poll_save), or is dropped if it fails.
        execute({.kind = CommandKind::Save});
    } else if (answer == "discard" && m_after_unsaved) {
        m_unsaved_answered = true;
        execute(*std::exchange(m_after_unsaved, std::nullopt));
    } else {
        m_after_unsaved.reset();
    }
}

void App::answer_recovery(bool recover) {
    if (!m_recovered)
        return;
    const std::shared_ptr<Document> recovered = std::exchange(m_recovered, nullptr);
    m_ui.recovery_question.clear();
    if (recover) {
        if (recovered->canvas().width() != m_document->canvas().width() ||
            recovered->canvas().height() != m_document->canvas().height()) {
            show_file_error("Could not recover", "the journal's picture is not the file's size",
                            "The document is as it was saved.");
        } else {
            m_document = recovered;
            m_painter.set_document(m_document.get());
            m_canvas_texture.mark_all_dirty();
            m_inspection_shown.reset();
            // The journal rebuilt the model with its geometry; derive it only if it has none.
            m_geometry_wanted = !m_document->geometry();
            set_status("Recovered the unsaved work of " + m_source.label(), false);
        }
    } else {
        set_status("Discarded the unsaved work the journal held", false);
    }
    // A fresh journal from the file; recovered work is written into it at once by the sync.
    begin_journal();
    m_synced_revision = ~std::uint64_t(0);
    sync_journal();
}

void App::close_autosave() noexcept {
    if (!m_dirty || m_close_confirmed)
        m_autosave.discard();
    else
        m_autosave.close();
}

void App::show_file_error(const std::string& title, const std::string& message,
                          const std::string& note) {
    m_ui.error_title = title;
    m_ui.error_note = note;
    m_ui.error_popup = message;
    set_status(message, true);
}

} // namespace capriccio::app
