#pragma once
/// The cut-out tool: choose a cut-out, click where it stands, move, scale and rotate it over a
/// live preview, then commit it as one PlaceCutout operation (or cancel).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/document.h"
#include "capriccio/model/cutout.h"
#include "input_event.h"
#include "view_transform.h"

namespace capriccio::app {

/// A cut-out the toolbox lists: a picture file with its real height (from a cutouts.json).
struct CutoutEntry {
    std::string name;
    std::filesystem::path file;
    double height_m = 1.75;
    glm::dvec2 origin{0.5, 1.0};
    bool operator==(const CutoutEntry&) const = default;
};

/// The entries of the `cutouts.json` in `folder` (the project's samples/cutouts). Throws
/// FileError or FormatError for a missing or broken index.
std::vector<CutoutEntry> read_cutout_index(const std::filesystem::path& folder);

/// Reads the cut-out at `path`: its height and origin from a cutouts.json beside it, else
/// `height_m` and a bottom-centre origin. Throws as model::load_cutout.
model::Cutout load_cutout_file(const std::filesystem::path& path, double height_m);

/// What the toolbox sets for the cut-out tool. The live placement is the click point plus
/// these, so the sliders, the wheel and the keys edit the same values.
struct CutoutSettings {
    std::vector<CutoutEntry> library{}; ///< the project's cut-outs
    std::string library_label{};        ///< where they came from, or why there are none
    std::string open_path{};            ///< the Open file field
    float open_height_m = 1.75f;        ///< real height of an opened file without an index
    model::CutoutStance stance = model::CutoutStance::Upright;
    model::CutoutColour colour = model::CutoutColour::Own;
    float scale = 1;
    float rotation_deg = 0;
    float slide_m = 0;
    float lift_m = 0;
    bool shadow = false;
    float sun_azimuth_deg = 135; ///< about the up axis, from world +X
    float sun_elevation_deg = 40;
    float shadow_strength = 0.6f;
    // Shown by the panel, written by the App each frame.
    std::string loaded{};    ///< the name of the loaded cut-out, or empty
    bool previewing = false; ///< a placement waits for Commit or Cancel
};

/// The placement of a click at image point `at` with `settings`, for a scene with `units`.
model::CutoutPlacement cutout_placement(const CutoutSettings& settings, glm::dvec2 at,
                                        const SceneUnits& units);

/// The live placement and its preview image. The preview is the canvas with the cut-out
/// composited in (render_cutout_preview); the document does not change until commit.
class CutoutTool {
public:
    void set_cutout(model::Cutout cutout);
    const model::Cutout* cutout() const noexcept { return m_cutout ? &*m_cutout : nullptr; }

    /// Starts previewing the cut-out standing at image point `at`; false (with `error` set)
    /// where nothing stands there. Needs a cut-out.
    bool begin(const Document& document, glm::dvec2 at, const CutoutSettings& settings,
               std::string& error);
    bool active() const noexcept { return m_active; }
    glm::dvec2 anchor() const noexcept { return m_anchor; }
    /// Moves the click point by `delta` image pixels (a drag).
    void move_by(glm::dvec2 delta) noexcept { m_anchor += delta; }
    /// The picture rectangle the preview covers (empty when none).
    Rect bounds() const noexcept { return m_bounds; }

    /// Brings the preview up to date with `settings` and the anchor, and returns the rectangle
    /// of the preview that changed (to upload). A placement that fails (dragged onto the sky)
    /// keeps the last good one and sets `error`.
    Rect update(const Document& document, const CutoutSettings& settings, Rgb tint,
                std::string& error);
    /// The canvas changed under the preview (an undo): copy `rect` of it again.
    void canvas_changed(const Document& document, Rect rect);
    /// The image to show while active: the canvas with the cut-out in.
    const Plane<Rgba>& preview() const noexcept { return m_preview; }

    /// The operation placing the previewed cut-out, and the end of the preview.
    Operation commit(Rgb tint);
    /// Ends the preview; returns the rectangle to show from the canvas again.
    Rect cancel() noexcept;

private:
    std::optional<model::Cutout> m_cutout;
    bool m_active = false;
    bool m_stale = true;
    glm::dvec2 m_anchor{0.0};
    model::CutoutPlacement m_shown{}; ///< the placement the preview shows
    Rgb m_shown_tint{};
    Rect m_bounds{};
    Plane<Rgba> m_preview;
};

} // namespace capriccio::app
