// `capriccio-app [FILE]`: the desktop application. Without FILE it opens the built-in sample.
// `--script`, `--frames` and `--screenshot` run it unattended (tests, documentation pictures).
#include "app.h"
#include "capriccio/core/error.h"
#include "script.h"

#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
    using namespace capriccio::app;
    CLI::App cli{"Capriccio: paint renderings that know their geometry"};
    cli.set_version_flag("--version", "capriccio-app " CAPRICCIO_VERSION);
    std::string file, sample = "city", script, screenshot, palette, tablet_settings;
    int frames = 0;
    std::vector<int> size;
    cli.add_option("FILE", file, "An EPix or any file `capriccio info` reads");
    cli.add_option("--sample", sample, "The built-in sample to open without FILE")
        ->capture_default_str();
    cli.add_option("--script", script, "Feed this input script (see src/app/script.h), then exit");
    cli.add_option("--frames", frames, "Run this many frames once the document is open, then exit");
    cli.add_option("--screenshot", screenshot,
                   "Write the window as a PNG before exiting (after --script / --frames)");
    cli.add_option("--size", size, "Window size in screen units, e.g. --size 1280 800")
        ->expected(2);
    cli.add_option("--palette", palette, "The brush palette to list (default: the project's)");
    cli.add_option("--tablet-settings", tablet_settings,
                   "The tablet settings file (default: $XDG_CONFIG_HOME/capriccio/tablet.json, "
                   "else ~/.config/capriccio/tablet.json)");
    bool interactive = false;
    cli.add_flag("--interactive", interactive,
                 "With --screenshot: take input until the window is closed, then write it");
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return cli.exit(e);
    }
    try {
        AppOptions options{.sample = sample};
        if (!file.empty())
            options.file = file;
        if (!palette.empty())
            options.palette = palette;
        if (!tablet_settings.empty())
            options.tablet_settings = tablet_settings;
        if (size.size() == 2) {
            options.width = size[0];
            options.height = size[1];
        }
        const bool unattended =
            !interactive && (!script.empty() || frames > 0 || !screenshot.empty());
        options.vsync = !unattended;
        // Read the script first: a typo should fail before a window opens.
        const auto steps = script.empty() ? std::vector<ScriptStep>{} : load_script(script);
        App app(options);
        if (!unattended) {
            app.run();
            // What the window showed when it was closed (for tests driving it with real events).
            if (!screenshot.empty())
                write_screenshot(app.capture_frame(), screenshot);
            return 0;
        }
        app.run_until_idle();
        run_script(app, steps);
        for (int i = 0; i < frames; ++i)
            app.frame();
        if (!screenshot.empty())
            write_screenshot(app.capture_frame(), screenshot);
    } catch (const capriccio::Error& e) {
        std::fprintf(stderr, "capriccio-app: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "capriccio-app: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "capriccio-app: unexpected error: %s\n", e.what());
        return 1;
    }
    return 0;
}
