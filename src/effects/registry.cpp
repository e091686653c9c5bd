#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"

#include <fmt/format.h>

namespace capriccio::effects {

#define CAPRICCIO_EFFECT(name) const EffectInfo& name##_effect();
#include "effect_list.h"
#undef CAPRICCIO_EFFECT

const std::vector<const EffectInfo*>& effect_registry() {
#define CAPRICCIO_EFFECT(name) &name##_effect(),
    static const std::vector<const EffectInfo*> registry{
#include "effect_list.h"
    };
#undef CAPRICCIO_EFFECT
    return registry;
}

const EffectInfo* find_effect(std::string_view name) noexcept {
    for (const EffectInfo* info : effect_registry())
        if (info->name == name)
            return info;
    return nullptr;
}

std::unique_ptr<paint::ColourSource>
make_effect(std::string_view name, const EffectContext& context, const EffectParams& params) {
    const EffectInfo* info = find_effect(name);
    if (!info)
        throw ParameterError(fmt::format("no effect named '{}' (see `capriccio effects`)", name));
    if (info->needs_geometry && !context.geometry)
        throw ParameterError(fmt::format("{}: needs the geometry of the image (normals, "
                                         "planes, edges), which has not been derived",
                                         name));
    return info->create(context, resolve_params(info->name, info->params, params));
}

} // namespace capriccio::effects
