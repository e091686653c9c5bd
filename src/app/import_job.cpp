// File > Import model: the converter renders the model beside it while the window goes on, with
// its progress lines and Cancel; the EPix it wrote is then opened like any other file.
#include "app.h"
#include "capriccio/core/error.h"

#include <GLFW/glfw3.h>
#include <fmt/format.h>

namespace capriccio::app {

void App::execute_import_command(const Command& command) {
    switch (command.kind) {
    case CommandKind::ShowImportDialog:
        if (!m_import.running())
            m_ui.show_import_dialog = true;
        break;
    case CommandKind::ImportModel: {
        const std::filesystem::path model = command.argument;
        const int w = m_ui.import_size[0], h = m_ui.import_size[1];
        if (!std::filesystem::is_regular_file(model)) {
            show_file_error("Could not import", "no model file " + model.string(), "");
            break;
        }
        if (w < 16 || h < 16 || w > 16384 || h > 16384) {
            show_file_error("Could not import",
                            fmt::format("the size {}x{} is not between 16 and 16384 pixels", w, h),
                            "");
            break;
        }
        std::error_code ec;
        const auto app = std::filesystem::read_symlink("/proc/self/exe", ec);
        try {
            m_import.start(converter_executable(app), {.model = model,
                                                       .output = import_output_for(model),
                                                       .width = w,
                                                       .height = h,
                                                       .shadows = m_ui.import_shadows});
            m_import_started = glfwGetTime();
            set_status("Importing " + model.filename().string() + "...", false);
        } catch (const Error& e) {
            show_file_error("Could not import", e.what(), "");
        }
        break;
    }
    case CommandKind::CancelImport:
        m_import.cancel();
        break;
    default:
        break;
    }
}

void App::poll_import() {
    const std::optional<ModelImport::Outcome> o = m_import.poll();
    if (!o)
        return;
    if (o->cancelled) {
        set_status("Import cancelled", false);
        std::error_code ec;
        std::filesystem::remove(o->output, ec); // a picture cut short is no picture
    } else if (!o->ok) {
        show_file_error("Could not import", o->message, "");
    } else {
        set_status(fmt::format("Imported in {:.1f} s: {}", glfwGetTime() - m_import_started,
                               o->output.filename().string()),
                   false);
        execute({.kind = CommandKind::Open, .argument = o->output.string()});
    }
}

void App::draw_import_progress() {
    if (!m_import.running())
        return;
    const double t = glfwGetTime() - m_import_started;
    if (progress_overlay(m_ui, m_layout.canvas,
                         {.id = "##import progress",
                          .title = fmt::format("Importing the model: {:.1f} s", t),
                          .detail = m_import.progress(),
                          .seconds = t,
                          .cancel_label = "Cancel (Esc)##import",
                          .widget = "Cancel import"}))
        m_import.cancel();
}

} // namespace capriccio::app
