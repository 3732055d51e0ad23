// A picture (render/picture.h) as PNG bytes, drawn by cairo (private to render/'s sources).
#pragma once

#include <string>

#include "render/picture.h"

namespace kine::render {

// Throws std::runtime_error when cairo fails.
std::string picturePng(const Picture& picture);

}  // namespace kine::render
