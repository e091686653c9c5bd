#pragma once
/// The history panel: the operations that made the picture, each with its key parameters; a
/// click on one goes back (or forward) to the state just after it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "capriccio/document/document.h"
#include "command.h"

namespace capriccio::app {

/// One line naming `op` and its key parameters ("Stroke: hatching, gouache, 12 px, 40 samples").
std::string describe_operation(const Operation& op);

/// The labels of the applied operations and of those undone (which redo brings back), kept in
/// step with a document by reading it again only when the painter's revision changes. The
/// Document lists only applied operations, so the undone ones are remembered as they go.
class HistoryList {
public:
    /// Re-reads `document` when `revision` differs from the last call's (null: empty).
    void sync(const Document* document, std::uint64_t revision);
    /// Applied operations, oldest first.
    const std::vector<std::string>& applied() const noexcept { return m_applied; }
    /// Undone operations, the next redo first.
    const std::vector<std::string>& undone() const noexcept { return m_undone; }

private:
    const Document* m_document = nullptr;
    std::uint64_t m_revision = ~std::uint64_t(0);
    std::vector<std::string> m_applied, m_undone;
};

/// Lines of the history list shown at once (it scrolls beyond).
inline constexpr int kHistoryRows = 4;

/// The history section of the toolbox: Undo, Redo, the list (a click pushes a HistoryGoTo
/// command with the number of operations to keep applied; the first line is the input) and the
/// memory the undo data takes.
struct UiState;
void draw_history_list(UiState& ui, const Document* document, const HistoryList& history,
                       std::vector<Command>& commands);

} // namespace capriccio::app
