#pragma once
/// The project's own entourage: a tree, a person, a street lamp, a girder and a neon sign, drawn
/// by code (signed distance shapes, shaded from the upper left), so the project ships cut-outs
/// it made itself.
#include <string>
#include <vector>

#include "capriccio/model/cutout.h"

namespace capriccio::model {

/// The names `make_cutout_art` knows, in a stable order: "tree", "person", "lamp", "girder",
/// "sign".
std::vector<std::string> cutout_art_names();

/// Draws cut-out `name` `height_px` pixels tall, with its origin (where it stands) and real
/// height. Throws ParameterError for an unknown name (listing the known ones) or a height
/// outside [16, 4096].
Cutout make_cutout_art(const std::string& name, int height_px = 512);

} // namespace capriccio::model
