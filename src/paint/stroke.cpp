#include "capriccio/paint/stroke.h"

#include "capriccio/core/random.h"
#include "capriccio/paint/surface.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace capriccio::paint {
namespace {

StrokeSample lerp(const StrokeSample& a, const StrokeSample& b, float t) {
    auto mix = [t](float p, float q) { return p + (q - p) * t; };
    return {.x = mix(a.x, b.x),
            .y = mix(a.y, b.y),
            .pressure = mix(a.pressure, b.pressure),
            .tilt_x = mix(a.tilt_x, b.tilt_x),
            .tilt_y = mix(a.tilt_y, b.tilt_y),
            .time = a.time + (b.time - a.time) * double(t),
            .buttons = t < 0.5f ? a.buttons : b.buttons};
}

Dab make_dab(const Brush& brush, const StrokeSample& s, int index, std::uint64_t seed,
             float radius_px) {
    Dab dab{.x = s.x,
            .y = s.y,
            .radius = brush.radius * std::max(0.0f, brush.pressure_to_size(s.pressure)),
            .opacity =
                std::clamp(brush.opacity * brush.pressure_to_opacity(s.pressure), 0.0f, 1.0f),
            .flow = std::clamp(brush.flow, 0.0f, 1.0f),
            .hardness = std::clamp(brush.hardness, 0.0f, 1.0f),
            .space = brush.space,
            .index = index};
    if (brush.jitter > 0) {
        SplitMix64 random = random_stream(seed, std::uint64_t(index));
        // A uniform point in the unit disc, by angle and square-rooted radius.
        const double angle = 6.283185307179586 * random.uniform();
        const double r = std::sqrt(random.uniform()) * double(brush.jitter * radius_px);
        dab.x += float(r * std::cos(angle));
        dab.y += float(r * std::sin(angle));
    }
    return dab;
}

} // namespace

float StrokeDabber::radius_px(const StrokeSample& s, const Surface& surface) const {
    // The dab's radius in pixels at a sample, for spacing; never below half a pixel so that a
    // stroke over the background (or a tiny brush) still advances.
    float r = m_brush.radius * std::max(0.0f, m_brush.pressure_to_size(s.pressure));
    if (m_brush.space == BrushSpace::Perspective) {
        const float ppu = surface.pixels_per_unit(s.x, s.y);
        r = ppu > 0 ? r * ppu : 0.0f;
    }
    return std::max(r, 0.5f);
}

void StrokeDabber::add(const StrokeSample& b, const Surface& surface, std::vector<Dab>& out) {
    const float spacing = std::max(m_brush.spacing, 0.01f);
    if (!m_started) {
        m_started = true;
        m_last = b;
        const float r = radius_px(b, surface);
        out.push_back(make_dab(m_brush, b, m_count++, m_seed, r));
        m_to_next = 2 * spacing * r;
        return;
    }
    const StrokeSample a = std::exchange(m_last, b);
    const float length = std::hypot(b.x - a.x, b.y - a.y);
    float at = 0; // pixels along this segment already walked
    while (length - at >= m_to_next) {
        at += m_to_next;
        const StrokeSample s = lerp(a, b, at / length);
        const float r = radius_px(s, surface);
        out.push_back(make_dab(m_brush, s, m_count++, m_seed, r));
        m_to_next = 2 * spacing * r;
    }
    m_to_next -= length - at;
}

std::vector<Dab> stroke_to_dabs(const Brush& brush, const std::vector<StrokeSample>& samples,
                                std::uint64_t seed, const Surface& surface) {
    std::vector<Dab> dabs;
    StrokeDabber dabber(brush, seed);
    for (const StrokeSample& s : samples)
        dabber.add(s, surface, dabs);
    return dabs;
}

void paint_stroke(Surface& surface, const Brush& brush, const std::vector<StrokeSample>& samples,
                  std::uint64_t seed) {
    if (samples.empty())
        return;
    surface.begin_stroke(samples.front().x, samples.front().y);
    surface.draw_dabs(stroke_to_dabs(brush, samples, seed, surface));
    surface.end_stroke();
}

} // namespace capriccio::paint
