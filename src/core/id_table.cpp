#include "capriccio/core/id_table.h"

#include "capriccio/core/error.h"

namespace capriccio {

std::uint32_t IdTable::add(std::string name, std::optional<Rgb> display_colour) {
    m_entries.push_back({std::move(name), display_colour});
    return size();
}

std::uint32_t IdTable::find(const std::string& name) const noexcept {
    for (std::size_t i = 0; i < m_entries.size(); ++i)
        if (m_entries[i].name == name)
            return std::uint32_t(i + 1);
    return 0;
}

const IdEntry& IdTable::entry(std::uint32_t id) const {
    if (id == 0 || id > size())
        throw ParameterError("id " + std::to_string(id) + " is not in the table");
    return m_entries[id - 1];
}

IdEntry& IdTable::entry(std::uint32_t id) {
    return const_cast<IdEntry&>(static_cast<const IdTable&>(*this).entry(id));
}

std::string IdTable::name_or_placeholder(std::uint32_t id) const {
    if (id == 0)
        return "none";
    if (id > size())
        return "#" + std::to_string(id);
    return m_entries[id - 1].name;
}

} // namespace capriccio
