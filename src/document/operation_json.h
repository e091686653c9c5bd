#pragma once
// JSON for recipe steps (an operation with its world anchors), shared by recipes and document
// files. Internal to the library. A cut-out's picture is not written here: `CutoutCodec` says how
// it is referred to (recipes: by file; documents: by a picture stored beside the JSON).
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "capriccio/document/recipe.h"
#include "json_codec.h"

namespace capriccio::operation_json {

struct CutoutCodec {
    /// The reference to `cutout`'s picture (an object merged into the step's "cutout").
    std::function<nlohmann::json(const model::Cutout& cutout)> write;
    /// The cut-out a reference names, with its picture; `where` places messages.
    std::function<model::Cutout(const json_codec::Reader& r, const nlohmann::json& reference,
                                const std::string& where)>
        read;
};

nlohmann::json step_to_json(const RecipeStep& step, const CutoutCodec& cutouts);
RecipeStep step_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                          const std::string& where, const CutoutCodec& cutouts);

} // namespace capriccio::operation_json
