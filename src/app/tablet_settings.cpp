// The user's tablet settings in the app: read at start, edited in Edit > Tablet, applied to the
// pens at once and saved when an edit is finished.
#include "app.h"

#include "capriccio/core/error.h"
#include "capriccio/tablet/pen_settings_file.h"

namespace capriccio::app {

void App::load_tablet_settings(const std::filesystem::path& path) {
    m_tablet_file = path;
    m_tablet_problem.clear();
    tablet::PenMappingSettings settings;
    try {
        if (!path.empty())
            if (auto read = tablet::read_pen_settings(path))
                settings = std::move(*read);
    } catch (const Error& e) {
        // One message, and the pens work with the defaults; saving replaces the broken file.
        m_tablet_problem = std::string("Not read: ") + e.what();
        m_ui.error_title = "Tablet settings not read";
        m_ui.error_popup = e.what();
        m_ui.error_note = "The default tablet settings are used; a change in Edit > Tablet "
                          "saves new ones over the file.";
        set_status("Tablet settings not read: " + std::string(e.what()), true);
    }
    m_tablet.set_settings(settings);
}

void App::save_tablet_settings() {
    if (m_tablet_file.empty())
        return;
    try {
        tablet::write_pen_settings(m_tablet_file, m_tablet.settings());
        m_tablet_problem.clear();
    } catch (const Error& e) {
        m_tablet_problem = std::string("Not saved: ") + e.what();
        set_status("Tablet settings not saved: " + std::string(e.what()), true);
    }
}

void App::tablet_frame() {
    if (!m_ui.show_tablet_panel) {
        m_ui.tablet_curve_drag.reset();
        return;
    }
    const TabletPanelInfo info{
        .tablets = m_tablet.active(),
        .situation = m_tablet.last_message(),
        .udev_rule = (std::filesystem::path(CAPRICCIO_DATA_DIR) / tablet::kUdevRulePath).string(),
        .pen_pressure = m_tablet.pen_pressure(),
        .settings_file = m_tablet_file.string(),
        .settings_problem = m_tablet_problem,
    };
    tablet::PenMappingSettings settings = m_tablet.settings();
    const TabletEdit edit = draw_tablet_panel(m_ui, info, settings);
    if (edit == TabletEdit::None)
        return;
    m_tablet.set_settings(settings);
    if (edit == TabletEdit::Done)
        save_tablet_settings();
}

} // namespace capriccio::app
