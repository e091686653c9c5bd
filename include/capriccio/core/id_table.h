#pragma once
/// Names (and optional display colours) of the material or object ids of an EPix.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "capriccio/core/colour.h"

namespace capriccio {

/// One named id: what the modeler called it, and the colour a mask view shows it in.
struct IdEntry {
    std::string name;
    std::optional<Rgb> display_colour;
    bool operator==(const IdEntry&) const = default;
};

/// Dense id table: id 0 means "none" and has no entry; ids 1..size() index the entries.
class IdTable {
public:
    /// Adds a name and returns its new id. Names need not be unique, but usually are.
    std::uint32_t add(std::string name, std::optional<Rgb> display_colour = std::nullopt);
    /// The id of the first entry called `name`, or 0 when there is none.
    std::uint32_t find(const std::string& name) const noexcept;
    /// The entry of id (1..size()); throws ParameterError for ids outside the table.
    const IdEntry& entry(std::uint32_t id) const;
    IdEntry& entry(std::uint32_t id);
    /// Name of `id`, "none" for 0, "#<id>" for ids outside the table.
    std::string name_or_placeholder(std::uint32_t id) const;
    /// Number of named ids (the largest valid id).
    std::uint32_t size() const noexcept { return std::uint32_t(m_entries.size()); }
    bool empty() const noexcept { return m_entries.empty(); }
    const std::vector<IdEntry>& entries() const noexcept { return m_entries; }

    bool operator==(const IdTable&) const = default;

private:
    std::vector<IdEntry> m_entries;
};

} // namespace capriccio
