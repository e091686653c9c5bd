// `capriccio`: the command-line tool. Each verb is a thin layer over libcapriccio.
#include "capriccio/core/error.h"
#include "commands.h"

#include <cstdio>
#include <exception>
#include <new>

int main(int argc, char** argv) {
    CLI::App app{"Capriccio: paint renderings that know their geometry"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "capriccio " CAPRICCIO_VERSION);
    capriccio::cli::add_info_command(app);
    capriccio::cli::add_sample_command(app);
    capriccio::cli::add_convert_command(app);
    capriccio::cli::add_inspect_command(app);
    capriccio::cli::add_export_command(app);
    capriccio::cli::add_effects_command(app);
    capriccio::cli::add_fill_command(app);
    capriccio::cli::add_palette_command(app);
    capriccio::cli::add_apply_command(app);
    capriccio::cli::add_textures_command(app);
    capriccio::cli::add_cutouts_command(app);
    capriccio::cli::add_paste_command(app);
    capriccio::cli::add_zbrush_command(app);
    capriccio::cli::add_render_command(app);
    capriccio::cli::add_tablets_command(app);
    capriccio::cli::add_document_command(app);
    capriccio::cli::add_recover_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const capriccio::Error& e) {
        std::fprintf(stderr, "capriccio: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "capriccio: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "capriccio: unexpected error: %s\n", e.what());
        return 1;
    }
    return 0;
}
