// `capriccio effects [--json | --markdown]`: the effect library, from its declarations.
#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"
#include "capriccio/effects/effect_docs.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_effects_command(CLI::App& app) {
    struct Args {
        bool json = false, markdown = false, names = false;
        std::string image_dir = "effects", example;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("effects", "List the effect library and its parameters");
    c->add_flag("--json", args->json, "Every effect and parameter declaration as JSON");
    c->add_flag("--markdown", args->markdown, "The Markdown of docs/effects.md");
    c->add_option("--images", args->image_dir, "Folder of the pictures --markdown links");
    c->add_flag("--names", args->names, "Only the effects' names, one a line");
    c->add_option("--example", args->example,
                  "The `fill` arguments of the effect's docs picture, one a line");
    c->callback([args] {
        if (args->names) {
            for (const effects::EffectInfo* e : effects::effect_registry())
                fmt::print("{}\n", e->name);
            return;
        }
        if (!args->example.empty()) {
            const effects::EffectInfo* e = effects::find_effect(args->example);
            if (!e)
                throw ParameterError(fmt::format("no effect named '{}'", args->example));
            for (const std::string& a : e->example)
                fmt::print("{}\n", a);
            return;
        }
        if (args->json) {
            fmt::print("{}\n", effects::registry_json());
            return;
        }
        if (args->markdown) {
            fmt::print("{}", effects::registry_markdown(args->image_dir));
            return;
        }
        for (const effects::EffectInfo* e : effects::effect_registry()) {
            fmt::print("{:<16} {:<10} {}\n", e->name, e->category, e->help);
            for (const effects::ParamSpec& p : e->params)
                fmt::print("    {:<14} {:<8} default {}{}{}\n", p.key,
                           effects::param_type_name(p.type),
                           effects::format_param_value(p.default_value), p.unit.empty() ? "" : " ",
                           p.unit);
        }
    });
}

} // namespace capriccio::cli
