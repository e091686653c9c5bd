// `capriccio textures -o DIR`: writes every built-in texture as a PNG (the textures/ folder of
// the repository is made by it).
#include "capriccio/core/error.h"
#include "capriccio/effects/texture.h"
#include "capriccio/io/image_export.h"
#include "commands.h"

#include <filesystem>
#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_textures_command(CLI::App& app) {
    auto dir = std::make_shared<std::string>();
    CLI::App* c = app.add_subcommand("textures", "Write every built-in texture as a PNG");
    c->add_option("-o,--output", *dir, "The folder to write NAME.png into")->required();
    c->callback([dir] {
        std::error_code ec;
        std::filesystem::create_directories(*dir, ec);
        if (ec)
            throw FileError(*dir, "cannot create the folder: " + ec.message());
        for (const std::string& name : effects::builtin_texture_names()) {
            const auto texture = effects::find_texture(name);
            Plane<Rgba> picture(texture->width(), texture->height());
            if (texture->is_grey()) {
                // Grey values are display levels: a file written here reads back as the same
                // values (texture files' greys are taken as they look).
                const Plane<float>& g = texture->grey_level(0);
                for (std::size_t i = 0; i < g.size(); ++i) {
                    const float v = srgb_to_linear(g.pixels()[i]);
                    picture.pixels()[i] = {v, v, v, 1.0f};
                }
            } else {
                picture = texture->colour_level(0);
            }
            const auto path = std::filesystem::path(*dir) / (name + ".png");
            save_display_image(picture, path);
            fmt::print("wrote {} ({}x{}): {}\n", path.string(), texture->width(), texture->height(),
                       effects::builtin_texture_description(name));
        }
    });
}

} // namespace capriccio::cli
