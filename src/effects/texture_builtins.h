#pragma once
// The built-in textures: each one is generated procedurally, in memory, from its own code
// (internal to src/effects; `find_texture` caches them).
#include <memory>
#include <span>
#include <string_view>

#include "capriccio/effects/texture.h"

namespace capriccio::effects {

struct BuiltinTexture {
    std::string_view name;
    std::string_view description; ///< one line, for the docs and `capriccio textures`
    std::shared_ptr<const Texture> (*make)();
};

/// Every built-in texture, in a fixed order.
std::span<const BuiltinTexture> builtin_textures();

} // namespace capriccio::effects
