// The registry's declarations are complete and consistent, and every effect honours the colour
// source contract on a real sample.
#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"
#include "capriccio/effects/effect_docs.h"
#include "effect_test_support.h"

#include <cmath>
#include <set>
#include <vector>

using namespace capriccio;
using namespace capriccio::effects;

TEST(EffectRegistry, NamesAreUniqueAndDeclarationsConsistent) {
    std::set<std::string> names;
    for (const EffectInfo* e : effect_registry()) {
        EXPECT_TRUE(names.insert(e->name).second) << e->name;
        EXPECT_FALSE(e->label.empty()) << e->name;
        EXPECT_FALSE(e->category.empty()) << e->name;
        EXPECT_FALSE(e->help.empty()) << e->name;
        EXPECT_NE(e->create, nullptr) << e->name;
        std::set<std::string> keys;
        for (const ParamSpec& p : e->params) {
            EXPECT_TRUE(keys.insert(p.key).second) << e->name << "." << p.key;
            EXPECT_FALSE(p.label.empty()) << e->name << "." << p.key;
            EXPECT_FALSE(p.help.empty()) << e->name << "." << p.key;
            if (p.type == ParamType::Number || p.type == ParamType::Integer) {
                EXPECT_LE(p.min, p.ui_min) << e->name << "." << p.key;
                EXPECT_LT(p.ui_min, p.ui_max) << e->name << "." << p.key;
                EXPECT_LE(p.ui_max, p.max) << e->name << "." << p.key;
                EXPECT_FALSE(p.logarithmic && p.ui_min <= 0) << e->name << "." << p.key;
            }
        }
        // The defaults are valid values.
        EXPECT_NO_THROW(resolve_params(e->name, e->params, {})) << e->name;
        EXPECT_EQ(find_effect(e->name), e);
    }
    EXPECT_EQ(find_effect("no such effect"), nullptr);
}

TEST(EffectRegistry, BadParametersAreRefusedWithTheirName) {
    const std::vector<ParamSpec> specs{{.key = "density",
                                        .label = "Density",
                                        .min = 0,
                                        .max = 2,
                                        .ui_min = 0,
                                        .ui_max = 1,
                                        .default_value = 0.5,
                                        .help = "h"},
                                       {.key = "kind",
                                        .label = "Kind",
                                        .type = ParamType::Choice,
                                        .default_value = std::string("a"),
                                        .help = "h",
                                        .choices = {"a", "b"}}};
    EXPECT_EQ(resolve_params("fx", specs, {}).number("density"), 0.5);
    auto message = [&](const EffectParams& p) {
        try {
            resolve_params("fx", specs, p);
        } catch (const ParameterError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message({{"density", 3.0}}).find("'density' must be in [0, 2]"), std::string::npos);
    EXPECT_NE(message({{"density", std::nan("")}}).find("density"), std::string::npos);
    EXPECT_NE(message({{"density", true}}).find("must be number"), std::string::npos);
    EXPECT_NE(message({{"kind", std::string("c")}}).find("one of a, b"), std::string::npos);
    EXPECT_NE(message({{"other", 1.0}}).find("no parameter 'other'"), std::string::npos);
}

TEST(EffectRegistry, TextValuesParseAndFormatBack) {
    const ParamSpec number{.key = "n", .label = "N", .help = "h"};
    EXPECT_EQ(std::get<double>(parse_param_value(number, " 0.25 ")), 0.25);
    EXPECT_THROW(parse_param_value(number, "0.25x"), ParameterError);
    EXPECT_THROW(parse_param_value(number, "inf"), ParameterError);
    const ParamSpec colour{.key = "c", .label = "C", .type = ParamType::Colour, .help = "h"};
    const Rgb white = std::get<Rgb>(parse_param_value(colour, "#ffffff"));
    EXPECT_FLOAT_EQ(white.r, 1.0f);
    const Rgb c = std::get<Rgb>(parse_param_value(colour, "0.5,0.25,1"));
    EXPECT_EQ(std::get<Rgb>(parse_param_value(colour, format_param_value(c))), c);
    EXPECT_THROW(parse_param_value(colour, "#ff00"), ParameterError);
    EXPECT_THROW(parse_param_value(colour, "1,2"), ParameterError);
    const ParamSpec toggle{.key = "t", .label = "T", .type = ParamType::Toggle, .help = "h"};
    EXPECT_EQ(std::get<bool>(parse_param_value(toggle, "on")), true);
    EXPECT_THROW(parse_param_value(toggle, "maybe"), ParameterError);
}

TEST(EffectRegistry, UnknownEffectAndMissingGeometryAreClearErrors) {
    Document doc(render_sample_scene("boxes", {.width = 64, .height = 40}));
    EXPECT_THROW(doc.apply(test::effect_fill("no such effect")), ParameterError);
    for (const EffectInfo* e : effect_registry()) {
        if (e->needs_geometry) {
            EXPECT_THROW(doc.apply(test::effect_fill(e->name)), ParameterError) << e->name;
        }
    }
    EXPECT_FALSE(doc.can_undo()); // refused operations leave no trace
}

// Every effect, with its defaults, gives finite colours and an effect scale in [0, 1] on every
// pixel of a real sample, and a fill with it is undone byte for byte.
TEST(EffectRegistry, EveryEffectHonoursTheColourSourceContract) {
    auto doc = test::sample_document("courtyard", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    for (const EffectInfo* e : effect_registry()) {
        auto source = test::make_source(*doc, e->name, {}, {0.8f, 0.6f, 0.4f});
        std::vector<Rgba> row(160);
        std::size_t bad = 0;
        for (int y = 0; y < 100; ++y) {
            source->colour_row(y, 0, 160, row.data());
            for (const Rgba& p : row)
                bad += !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) &&
                         p.a >= 0.0f && p.a <= 1.0f);
        }
        EXPECT_EQ(bad, 0u) << e->name;
        doc->apply(test::effect_fill(e->name));
        ASSERT_TRUE(doc->undo());
        EXPECT_TRUE(doc->canvas() == before) << e->name << " was not undone exactly";
    }
}

TEST(EffectRegistry, DocsListEveryEffectAndParameter) {
    const std::string md = registry_markdown("effects");
    const std::string json = registry_json();
    for (const EffectInfo* e : effect_registry()) {
        EXPECT_NE(md.find("(`" + e->name + "`)"), std::string::npos) << e->name;
        EXPECT_NE(md.find("effects/" + e->name + ".png"), std::string::npos) << e->name;
        EXPECT_NE(json.find("\"" + e->name + "\""), std::string::npos) << e->name;
        for (const ParamSpec& p : e->params)
            EXPECT_NE(md.find("`" + p.key + "`"), std::string::npos) << e->name << "." << p.key;
    }
}
