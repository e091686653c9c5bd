#pragma once
/// A stable 64-bit digest of a picture (FNV-1a over its size and pixel bits): a replay tells by
/// it when a file it refers to is no longer the picture recorded, and the crash test compares
/// what was on screen with what was recovered.
#include <cstdint>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio {

std::uint64_t picture_digest(const Plane<Rgba>& image) noexcept;

} // namespace capriccio
