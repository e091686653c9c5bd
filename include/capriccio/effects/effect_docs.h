#pragma once
/// The effect registry written out: as JSON for tools (`capriccio effects --json`) and as the
/// Markdown of docs/effects.md. Both come from the declarations, never by hand.
#include <string>

namespace capriccio::effects {

/// Every effect with its parameters (key, label, type, range, UI range, unit, default, help,
/// choices) as a JSON array.
std::string registry_json(int indent = 2);

/// docs/effects.md: one section per effect with its parameter table; each effect's picture is
/// linked as `<image_dir>/<name>.png`.
std::string registry_markdown(const std::string& image_dir);

} // namespace capriccio::effects
