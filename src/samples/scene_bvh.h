#pragma once
// A small bounding volume hierarchy over the bounded primitives of a sample scene, so a city of
// a few hundred boxes costs a handful of intersection tests per ray.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "samples/scene_primitives.h"

namespace capriccio::samples {

class Bvh {
public:
    Bvh() = default;
    /// Builds over `items` (finite bounds); an item's index in the vector is its id.
    explicit Bvh(const std::vector<Aabb>& items);

    /// Calls `visit(id)` for every item whose bounds the ray meets within [0, t_max], nearest
    /// nodes first. `t_max` is read again after each visit, so a caller that shrinks it (the
    /// nearest hit so far) prunes the rest; `visit` returns true to stop at once (any hit).
    template <class Visit>
    void traverse(const Ray& ray, const double& t_max, Visit&& visit) const;

    bool empty() const noexcept { return m_nodes.empty(); }

private:
    struct Node {
        Aabb box;
        std::uint32_t first = 0; ///< leaf: first index into m_items; inner: left child
        std::uint32_t count = 0; ///< leaf: number of items; inner: 0
    };
    void build(std::uint32_t node, const std::vector<Aabb>& items, std::uint32_t begin,
               std::uint32_t end);

    std::vector<Node> m_nodes;
    std::vector<std::uint32_t> m_items;
};

namespace detail {

/// Entry distance of the ray into `b` within [0, t_max], or +inf when it misses.
inline double slab_entry(const Aabb& b, const glm::dvec3& o, const glm::dvec3& inv,
                         double t_max) noexcept {
    double t0 = 0.0, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
        const double u = (b.min[a] - o[a]) * inv[a], v = (b.max[a] - o[a]) * inv[a];
        t0 = std::max(t0, std::min(u, v));
        t1 = std::min(t1, std::max(u, v));
    }
    return t0 <= t1 ? t0 : kInf;
}

} // namespace detail

template <class Visit>
void Bvh::traverse(const Ray& ray, const double& t_max, Visit&& visit) const {
    if (m_nodes.empty())
        return;
    // A huge finite reciprocal instead of 1/0 keeps 0·inv finite for rays parallel to a slab.
    glm::dvec3 inv;
    for (int a = 0; a < 3; ++a)
        inv[a] = 1.0 / (ray.direction[a] == 0 ? 1e-300 : ray.direction[a]);
    std::uint32_t stack[64];
    int top = 0;
    if (detail::slab_entry(m_nodes[0].box, ray.origin, inv, t_max) == kInf)
        return;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = m_nodes[stack[--top]];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                if (visit(m_items[i]))
                    return;
            continue;
        }
        const std::uint32_t l = node.first, r = node.first + 1;
        const double tl = detail::slab_entry(m_nodes[l].box, ray.origin, inv, t_max);
        const double tr = detail::slab_entry(m_nodes[r].box, ray.origin, inv, t_max);
        // Push the farther child first so the nearer one is visited first.
        const bool left_first = tl <= tr;
        const double t_far = left_first ? tr : tl, t_near = left_first ? tl : tr;
        if (t_far != kInf)
            stack[top++] = left_first ? r : l;
        if (t_near != kInf)
            stack[top++] = left_first ? l : r;
    }
}

} // namespace capriccio::samples
