#pragma once
// Internals shared by the geometry kernels: a padded window buffer and the tolerances that
// follow from the camera and the depth's quantisation.
#include <cstddef>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>

#include "capriccio/core/rect.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::geometry_detail {

/// A buffer covering `rect` (global pixel coordinates), filled with `fill`.
template <class T>
class Window {
public:
    Window(Rect rect, T fill)
        : m_rect(rect), m_stride(rect.width()),
          m_data(std::size_t(rect.width()) * std::size_t(rect.height()), fill) {}
    /// The same, reusing `storage` (whose capacity avoids a fresh allocation and page faults).
    Window(Rect rect, T fill, std::vector<T>&& storage)
        : m_rect(rect), m_stride(rect.width()), m_data(std::move(storage)) {
        m_data.assign(std::size_t(rect.width()) * std::size_t(rect.height()), fill);
    }
    /// Gives the storage back for reuse.
    std::vector<T> release() noexcept { return std::move(m_data); }
    const Rect& rect() const noexcept { return m_rect; }
    /// Row `y`, indexed by x − rect().x0.
    T* row(int y) noexcept { return m_data.data() + std::size_t(y - m_rect.y0) * m_stride; }
    const T* row(int y) const noexcept {
        return m_data.data() + std::size_t(y - m_rect.y0) * m_stride;
    }
    T& at(int x, int y) noexcept { return row(y)[x - m_rect.x0]; }
    const T& at(int x, int y) const noexcept { return row(y)[x - m_rect.x0]; }

private:
    Rect m_rect;
    std::size_t m_stride;
    std::vector<T> m_data;
};

/// What the derivation needs to know about the camera and the depth, resolved once per image.
struct Setup {
    bool perspective = true;
    float fx = 1, fy = 1, cx = 0, cy = 0;
    glm::mat3 camera_to_world{1.0f}; ///< rotation part, for vectors
    glm::mat3 normal_to_world{1.0f}; ///< inverse transpose of the rotation part
    float quantum = 0;               ///< depth quantisation step, scene units
    int radius = 0;                  ///< smoothing radius
    float noise_deg = 0;             ///< expected normal noise from quantisation, degrees
};

/// Pairs deviating from the extrapolated depth by this many footprints (at least) are a
/// silhouette.
inline constexpr float kJumpFootprints = 12.0f;
/// Pixels read beyond the output rectangle by the per-pixel kernels (before smoothing).
inline constexpr int kHalo = 6;

/// The setup for resolved options (no field left to estimate).
Setup make_setup(const EPix& epix, const GeometryOptions& options);

/// Recomputes normals, curvature and edges of `g` inside `out` (clipped to the image).
void derive_pixels(Geometry& g, const EPix& epix, const Setup& setup, Rect out);

/// Redoes the plane and orientation segmentation of the whole image from g's per-pixel buffers.
void segment_planes(Geometry& g, const EPix& epix, const Setup& setup);

} // namespace capriccio::geometry_detail
