#pragma once
// The verbs of the `capriccio` tool. Each registers its flags on the app and runs through the
// library; errors propagate as capriccio::Error to main, which prints one line.
#include <CLI/CLI.hpp>

#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/io/load.h"

namespace capriccio::cli {

/// Flags that tell `load` what a file does not say itself (camera, depth image, id mask).
struct LoadFlags {
    LoadOptions options;
    std::vector<double> intrinsics;
    double depth_near = -1, depth_far = -1;
    bool near_is_black = false;

    /// Registers the flags on `command`; this object must outlive its parsing.
    void add_to(CLI::App& command);
    /// The options, after checking the combinations the flags cannot express (ParameterError).
    LoadOptions finish() const;
};

/// Writes a painted document: `.epix.exr` keeps the current depth, materials and normals with
/// the canvas as colour (the input of a second pass); `.capriccio` is the whole document with its
/// history; any other extension is a picture.
void write_document(const Document& document, const std::string& output);
/// Applies `op` to `doc`; with a `recipe_file`, records it there too (appended;
/// cutout_command.cpp).
void record_and_apply(Document& doc, const Operation& op, const std::string& recipe_file);

void add_info_command(CLI::App& app);
void add_sample_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_effects_command(CLI::App& app);
void add_fill_command(CLI::App& app);
void add_palette_command(CLI::App& app);
void add_apply_command(CLI::App& app);
void add_textures_command(CLI::App& app);
void add_cutouts_command(CLI::App& app);
void add_paste_command(CLI::App& app);
void add_zbrush_command(CLI::App& app);
void add_document_command(CLI::App& app); ///< document_command.cpp, with add_recover_command
void add_recover_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_tablets_command(CLI::App& app);

} // namespace capriccio::cli
