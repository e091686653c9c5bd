#pragma once
/// Recipes: a document's history (or any list of operations) as a file, replayed headless on
/// the same render, on a new render of the same view after the model changed, or on a render
/// from another camera. Format: docs/recipe-format.md.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "capriccio/document/document.h"
#include "capriccio/document/operation.h"

namespace capriccio {

/// One operation and where it touched the model, so that it can land on the same surfaces of
/// another render.
struct RecipeStep {
    Operation op;
    /// Stroke, DepthStroke: the world point under each sample (none over the background).
    std::vector<std::optional<glm::dvec3>> sample_world;
    /// Fill: the world point under the pixel the locks are captured at, and its material's name.
    /// PlaceCutout: the world point under the pixel clicked.
    std::optional<glm::dvec3> fill_world;
    std::string fill_material;
    /// DepthStroke: the world point under each of the new plane's points.
    std::vector<std::optional<glm::dvec3>> plane_world;
    bool operator==(const RecipeStep&) const = default;
};

struct Recipe {
    int width = 0, height = 0; ///< the size of the image it was recorded on
    std::vector<RecipeStep> steps;
    bool operator==(const Recipe&) const = default;
};

/// How a recipe's strokes and fills find their place on the image they are replayed on.
enum class RecipeAnchor {
    /// The same view: strokes by image position (scaled to the image's size), fills and their
    /// locks by material name (the nearest pixel of that material when the one recorded has
    /// another now).
    Image,
    /// Any camera of the same model: strokes and fills by their world points, projected
    /// through the image's camera; where a point is hidden or outside, as Image.
    World,
};

/// The operations of `document` with their anchors on its current depth and materials.
Recipe record_recipe(const Document& document);
/// Adds `op` as applied to `document` (before it is applied: the anchors are read now).
void record_step(Recipe& recipe, const Document& document, const Operation& op);

/// The recipe's operations placed on `target` as `anchor` says.
std::vector<Operation> place_recipe(const Recipe& recipe, const Document& target,
                                    RecipeAnchor anchor);

/// Applies the recipe to `target`, calling `progress(done, total)` after each step.
void apply_recipe(const Recipe& recipe, Document& target, RecipeAnchor anchor,
                  const std::function<void(std::size_t, std::size_t)>& progress = {});

/// The recipe as JSON. A cut-out is referred to by its picture: the project's own drawings by
/// name ("art"), the shipped samples/cutouts/ by name ("sample"), any other file by its path
/// relative to `folder` (the recipe's folder; empty: as the cut-out was read). Throws
/// ParameterError for a cut-out that was not read from a file.
std::string recipe_json(const Recipe& recipe, const std::filesystem::path& folder = {});
/// Parses recipe JSON; `source` names it in messages, cut-out files are found relative to
/// `folder`. Throws FormatError naming the place (a cut-out picture that is missing or no longer
/// the one recorded included).
Recipe parse_recipe(const std::string& text, const std::string& source,
                    std::vector<std::string>* warnings = nullptr,
                    const std::filesystem::path& folder = {});
/// Where the shipped cut-outs are: $CAPRICCIO_DATA_DIR/samples/cutouts, else the source tree's.
std::filesystem::path shipped_cutouts_folder();
Recipe read_recipe(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);
void save_recipe(const Recipe& recipe, const std::filesystem::path& path);

} // namespace capriccio
