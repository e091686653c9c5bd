#include "shader_sources.h"

#include "capriccio/core/error.h"

#include <string>

namespace capriccio::app {

std::string_view shader_source(std::string_view name) {
    for (const ShaderSource& s : embedded_shaders())
        if (s.name == name)
            return s.text;
    throw Error("no embedded shader named '" + std::string(name) + "' (is it in shaders/?)");
}

} // namespace capriccio::app
