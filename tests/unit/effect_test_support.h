#pragma once
// Helpers for the effect tests: a sample document with its geometry, applying an effect as a
// fill, and comparing a canvas with a golden picture.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"
#include "capriccio/io/image_export.h"
#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"

namespace capriccio::test {

/// A document of sample scene `name` at `width` × `height`, with its geometry attached.
inline std::unique_ptr<Document> sample_document(const std::string& name, int width = 320,
                                                 int height = 200) {
    auto doc =
        std::make_unique<Document>(render_sample_scene(name, {.width = width, .height = height}));
    attach_geometry(*doc);
    return doc;
}

/// A fill of effect `effect` over the whole image (or the region `locks` select at (x, y)).
inline Operation effect_fill(const std::string& effect, effects::EffectParams params = {},
                             Rgb colour = {1, 1, 1},
                             paint::PaintMode mode = paint::PaintMode::Gouache,
                             paint::LockSpec locks = {}, float x = 0, float y = 0) {
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint = {.mode = mode, .locks = locks};
    op.colour.kind = ColourKind::Effect;
    op.colour.effect = effect;
    op.colour.params = std::move(params);
    op.colour.flat = {colour.r, colour.g, colour.b, 1.0f};
    op.fill_x = x;
    op.fill_y = y;
    return op;
}

/// The colour source of `effect` on `doc`, to read its rows directly.
inline std::unique_ptr<paint::ColourSource> make_source(const Document& doc,
                                                        const std::string& effect,
                                                        const effects::EffectParams& params = {},
                                                        Rgb colour = {1, 1, 1}) {
    const effects::EffectContext context{.input = doc.input(),
                                         .canvas = doc.canvas(),
                                         .depth = doc.depth(),
                                         .material = doc.material(),
                                         .geometry = doc.geometry(),
                                         .colour = colour};
    return effects::make_effect(effect, context, params);
}

/// Compares `canvas` as 8-bit sRGB with tests/golden/<name>.png: the mean absolute difference
/// must be at most `max_mean` levels and at most `max_outliers` of the channel values may
/// differ by more than 8 levels. CAPRICCIO_UPDATE_GOLDEN=1 writes the golden file instead.
inline void expect_matches_golden(const Plane<Rgba>& canvas, const std::string& name,
                                  double max_mean = 0.5, double max_outliers = 0.002) {
    const auto path =
        std::filesystem::path(CAPRICCIO_SOURCE_DIR) / "tests" / "golden" / (name + ".png");
    if (const char* update = std::getenv("CAPRICCIO_UPDATE_GOLDEN"); update && *update == '1') {
        std::filesystem::create_directories(path.parent_path());
        save_display_image(canvas, path);
        GTEST_SKIP() << "wrote golden " << path;
    }
    ASSERT_TRUE(std::filesystem::exists(path)) << "golden " << path << " is missing";
    const EPix golden = load_epix(path, {.strict = false});
    ASSERT_EQ(golden.width(), canvas.width());
    ASSERT_EQ(golden.height(), canvas.height());
    // Both through the same display transform: over white, sRGB, 8 bit.
    auto level = [](float premultiplied, float alpha) {
        const float v = premultiplied + (1.0f - alpha);
        return std::lround(255.0f * std::clamp(linear_to_srgb(v), 0.0f, 1.0f));
    };
    double total = 0;
    std::size_t outliers = 0, values = 0;
    for (int y = 0; y < canvas.height(); ++y)
        for (int x = 0; x < canvas.width(); ++x) {
            const Rgba a = canvas.at(x, y), b = golden.colour.at(x, y);
            const float ca[3] = {a.r, a.g, a.b}, cb[3] = {b.r, b.g, b.b};
            for (int c = 0; c < 3; ++c) {
                const long d = std::labs(level(ca[c], a.a) - level(cb[c], b.a));
                total += double(d);
                outliers += d > 8 ? 1 : 0;
                ++values;
            }
        }
    EXPECT_LE(total / double(values), max_mean) << "mean difference from golden " << name;
    EXPECT_LE(double(outliers) / double(values), max_outliers) << "outliers against " << name;
}

} // namespace capriccio::test
