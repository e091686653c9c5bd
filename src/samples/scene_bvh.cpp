#include "samples/scene_bvh.h"

#include <numeric>

#include <glm/common.hpp>

namespace capriccio::samples {
namespace {

constexpr std::uint32_t kLeafSize = 4;

Aabb merge(const Aabb& a, const Aabb& b) noexcept {
    return {glm::min(a.min, b.min), glm::max(a.max, b.max)};
}

glm::dvec3 centre(const Aabb& b) noexcept {
    return 0.5 * (b.min + b.max);
}

} // namespace

Bvh::Bvh(const std::vector<Aabb>& items) {
    if (items.empty())
        return;
    m_items.resize(items.size());
    std::iota(m_items.begin(), m_items.end(), 0u);
    m_nodes.reserve(2 * items.size());
    m_nodes.emplace_back();
    build(0, items, 0, std::uint32_t(items.size()));
}

void Bvh::build(std::uint32_t node, const std::vector<Aabb>& items, std::uint32_t begin,
                std::uint32_t end) {
    Aabb box, centres;
    for (std::uint32_t i = begin; i < end; ++i) {
        box = merge(box, items[m_items[i]]);
        const glm::dvec3 c = centre(items[m_items[i]]);
        centres = merge(centres, {c, c});
    }
    m_nodes[node].box = box;
    if (end - begin <= kLeafSize) {
        m_nodes[node].first = begin;
        m_nodes[node].count = end - begin;
        return;
    }
    // Median split on the axis where the centres spread most; ties broken by id so the tree
    // does not depend on the standard library's partitioning.
    const glm::dvec3 extent = centres.max - centres.min;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(m_items.begin() + begin, m_items.begin() + mid, m_items.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                         const double ca = centre(items[a])[axis], cb = centre(items[b])[axis];
                         return ca < cb || (ca == cb && a < b);
                     });
    // Both children are allocated before either is built, so they are adjacent.
    const auto left = std::uint32_t(m_nodes.size());
    m_nodes.emplace_back();
    m_nodes.emplace_back();
    m_nodes[node].first = left;
    m_nodes[node].count = 0;
    build(left, items, begin, mid);
    build(left + 1, items, mid, end);
}

} // namespace capriccio::samples
