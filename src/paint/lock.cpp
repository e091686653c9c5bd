#include "capriccio/paint/lock.h"

#include "capriccio/core/error.h"
#include "core/simd_clones.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace capriccio::paint {

LockSources LockSources::from(const EPix& epix) {
    return {.material = &epix.material,
            .depth = &epix.depth,
            .input_colour = &epix.colour,
            .material_coverage = epix.material_coverage ? &*epix.material_coverage : nullptr,
            .normal = epix.normal ? &*epix.normal : nullptr};
}

bool CapturedLock::none() const noexcept {
    return !(material || plane || orientation_id || orientation_normal || colour || depth_range ||
             background);
}

CapturedLock capture_lock(const LockSpec& spec, const LockSources& sources, int x, int y) {
    CapturedLock lock;
    const Plane<float>* depth = sources.depth;
    const bool any = spec.material || spec.plane || spec.orientation || spec.colour ||
                     spec.depth_range || spec.background || spec.automatic;
    if (!any)
        return lock;
    if (!depth || depth->empty())
        throw ParameterError("locks need the depth of the image");
    x = std::clamp(x, 0, depth->width() - 1);
    y = std::clamp(y, 0, depth->height() - 1);
    const float d0 = depth->at(x, y);
    const bool on_surface = std::isfinite(d0);

    bool want_material = spec.material, want_plane = spec.plane;
    bool want_background = spec.background;
    if (spec.automatic) {
        if (!on_surface)
            want_background = true;
        else if (sources.plane && sources.plane->at(x, y) != 0)
            want_plane = true;
        else
            want_material = true;
    }
    if (want_material) {
        if (!sources.material)
            throw ParameterError("a material lock needs material ids");
        lock.material = true;
        lock.material_key = sources.material->at(x, y);
        lock.material_coverage = sources.material_coverage &&
                                 sources.material_coverage->ranks() > 0 && lock.material_key != 0;
    }
    if (want_plane) {
        if (!sources.plane)
            throw ParameterError("a plane lock needs plane ids (from the geometry module)");
        lock.plane = true;
        lock.plane_key = sources.plane->at(x, y);
    }
    if (spec.orientation) {
        if (sources.orientation) {
            lock.orientation_id = true;
            lock.orientation_key = sources.orientation->at(x, y);
        } else if (sources.normal) {
            lock.orientation_normal = true;
            lock.normal_key = sources.normal->at(x, y);
            lock.cos_tolerance =
                float(std::cos(double(spec.orientation_tolerance_deg) * 3.141592653589793 / 180));
            // The sky has no normal: a zero key must match nothing rather than everything.
            if (glm::dot(lock.normal_key, lock.normal_key) < 0.5f)
                lock.cos_tolerance = 2;
        } else {
            throw ParameterError("an orientation lock needs orientation ids or normals");
        }
    }
    if (spec.colour) {
        if (!sources.input_colour)
            throw ParameterError("a colour lock needs the input colour");
        lock.colour = true;
        lock.colour_key = sources.input_colour->at(x, y);
        lock.colour_tolerance = spec.colour_tolerance;
    }
    if (spec.depth_range) {
        lock.depth_range = true;
        // Over the background the range is empty: depth +inf compares false with everything.
        lock.depth_lo = on_surface ? d0 - spec.depth_below : std::numeric_limits<float>::infinity();
        lock.depth_hi =
            on_surface ? d0 + spec.depth_above : -std::numeric_limits<float>::infinity();
    }
    lock.background = want_background;
    return lock;
}

namespace {

/// The id locks (material, plane, orientation) of a row: up to three rows of ids and their
/// keys. Unused slots repeat the first test, which changes nothing: one kernel serves any count.
struct IdTests {
    const std::uint32_t* ids[3] = {};
    std::uint32_t keys[3] = {};
    int count = 0;
    void add(const std::uint32_t* row, std::uint32_t key) noexcept {
        ids[count] = row;
        keys[count] = key;
        ++count;
        for (int k = count; k < 3; ++k) {
            ids[k] = ids[0];
            keys[k] = keys[0];
        }
    }
};

// Every id test of a pixel in one pass, as one select (GCC vectorises `c ? v : 0`, not
// `v * float(c)`), so irregular lock patterns cost the same as regular ones. One pass: with a
// pass per lock, perf put the mask's time on reloading what the pass before had just stored.
// The differences are OR-ed and compared once: a compare per id, each under the mask of the
// one before, made GCC load the later ids through masked loads, which cost a 1000-dab stroke
// 2.5 times its time where the first lock failed. With `Scaled` a pixel that passes keeps the
// mask so far in `out` (the material's coverage), else it gets 1.
template <bool Scaled>
void mask_ids(const IdTests& t, int n, float* out) noexcept {
    const std::uint32_t *a = t.ids[0], *b = t.ids[1], *c = t.ids[2];
    const std::uint32_t ka = t.keys[0], kb = t.keys[1], kc = t.keys[2];
    for (int i = 0; i < n; ++i) {
        const std::uint32_t differ = (a[i] ^ ka) | (b[i] ^ kb) | (c[i] ^ kc);
        const float v = Scaled ? out[i] : 1.0f;
        out[i] = differ == 0 ? v : 0.0f;
    }
}

} // namespace

CAPRICCIO_SIMD_CLONES
void lock_mask_row(const CapturedLock& lock, const LockSources& s, int y, int x0, int x1,
                   float* out) noexcept {
    const int n = x1 - x0;
    IdTests tests;
    bool covered = false; // `out` holds the material's coverage
    if (lock.material) {
        if (lock.material_coverage) {
            // The anti-aliased matte: the summed coverage of the key over the ranks.
            const IdCoverage& cov = *s.material_coverage;
            float* acc = out;
            std::fill(acc, acc + n, 0.0f);
            for (int r = 0; r < cov.ranks(); ++r) {
                const std::uint32_t* ids = cov.ids[std::size_t(r)].row(y).data() + x0;
                const float* c = cov.coverage[std::size_t(r)].row(y).data() + x0;
                const std::uint32_t key = lock.material_key;
                // `ids[i] == key ? c[i] : 0` as a bit mask: GCC will not if-convert the
                // conditional load, and the masked value is the same bits.
                for (int i = 0; i < n; ++i) {
                    const std::uint32_t keep = 0u - std::uint32_t(ids[i] == key);
                    acc[i] += std::bit_cast<float>(std::bit_cast<std::uint32_t>(c[i]) & keep);
                }
            }
            for (int i = 0; i < n; ++i)
                acc[i] = std::min(acc[i], 1.0f);
            covered = true;
        } else {
            tests.add(s.material->row(y).data() + x0, lock.material_key);
        }
    }
    if (lock.plane)
        tests.add(s.plane->row(y).data() + x0, lock.plane_key);
    if (lock.orientation_id)
        tests.add(s.orientation->row(y).data() + x0, lock.orientation_key);
    if (tests.count > 0)
        covered ? mask_ids<true>(tests, n, out) : mask_ids<false>(tests, n, out);
    else if (!covered)
        std::fill(out, out + n, 1.0f);
    if (lock.orientation_normal) {
        const glm::vec3* nrm = s.normal->row(y).data() + x0;
        const glm::vec3 k = lock.normal_key;
        const float c = lock.cos_tolerance;
        for (int i = 0; i < n; ++i)
            out[i] = nrm[i].x * k.x + nrm[i].y * k.y + nrm[i].z * k.z >= c ? out[i] : 0.0f;
    }
    if (lock.colour) {
        const Rgba* px = s.input_colour->row(y).data() + x0;
        const Rgba k = lock.colour_key;
        const float tol = lock.colour_tolerance;
        for (int i = 0; i < n; ++i) {
            // Same as std::max({r, g, b}) (first largest), without the initializer list.
            const float d = std::max(std::max(std::fabs(px[i].r - k.r), std::fabs(px[i].g - k.g)),
                                     std::fabs(px[i].b - k.b));
            out[i] = d <= tol ? out[i] : 0.0f;
        }
    }
    if (lock.depth_range) {
        const float* d = s.depth->row(y).data() + x0;
        const float lo = lock.depth_lo, hi = lock.depth_hi;
        for (int i = 0; i < n; ++i)
            out[i] = d[i] >= lo && d[i] <= hi ? out[i] : 0.0f;
    }
    if (lock.background) {
        const float* d = s.depth->row(y).data() + x0;
        const float inf = std::numeric_limits<float>::infinity();
        for (int i = 0; i < n; ++i)
            out[i] = d[i] == inf ? out[i] : 0.0f;
    }
}

} // namespace capriccio::paint
