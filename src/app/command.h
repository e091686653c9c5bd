#pragma once
/// What the user asked the application to do, from a shortcut, a menu or a panel. The frame loop
/// carries commands out in one place, whatever produced them.
#include <string>

namespace capriccio::app {

enum class CommandKind {
    Undo,
    Redo,
    FitView,        ///< Ctrl+0
    ActualPixels,   ///< Ctrl+1: 100 %
    ZoomIn,         ///< Ctrl+= about the viewport's centre
    ZoomOut,        ///< Ctrl+-
    SelectBrush,    ///< B
    SelectEraser,   ///< E
    SelectFill,     ///< F (Shift+F in Krita; Photoshop's G): the fill tool
    PickPoint,      ///< the next click sets the current effect's Point parameter `argument`
    TrainDirection, ///< a right drag: `argument` degrees become the current effect's angle
    BrushSmaller,   ///< [
    BrushLarger,    ///< ]
    Open,           ///< opens `argument` (a file path) in the background
    OpenSample,     ///< opens the built-in sample scene `argument`
    ShowOpenDialog, ///< Ctrl+O
    ReleaseAccumulation,
    SelectCutout,     ///< C: the cut-out tool
    SelectDepthBrush, ///< D: the z-buffer brush
    LoadCutout,       ///< reads the cut-out picture `argument` (a path) for the cut-out tool
    CommitCutout,     ///< Enter: places the previewed cut-out (one undoable operation)
    CancelCutout,     ///< Esc: drops the preview
    HistoryGoTo,      ///< undoes or redoes until `argument` operations are applied
    Quit,             ///< Ctrl+Q
    // Files (document_files.cpp).
    Save,             ///< Ctrl+S: to the document's own file; the first time, asks where
    ShowSaveAsDialog, ///< Ctrl+Shift+S
    SaveAs,           ///< saves to `argument` (a path); the document is that file from then on
    ShowExportDialog, ///< Ctrl+Shift+E
    Export,           ///< writes `argument` in the format its extension names
    AnswerUnsaved,    ///< the unsaved-changes question: `argument` "save", "discard" or "cancel"
    AnswerRecovery,   ///< the recovery question: `argument` "recover" or "discard"
    // Models (import_job.cpp).
    ShowImportDialog, ///< Ctrl+I: File > Import model
    ImportModel,      ///< renders the model `argument` (a path) with the converter, then opens it
    CancelImport,     ///< Esc while importing
};

struct Command {
    CommandKind kind = CommandKind::Undo;
    std::string argument{};
    bool operator==(const Command&) const = default;
};

} // namespace capriccio::app
