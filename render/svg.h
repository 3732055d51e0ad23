// A picture (render/picture.h) as SVG text: one element per shape, in order, a group per
// group. Texts are valid UTF-8 with XML's reserved characters escaped, whatever their bytes.
#pragma once

#include <string>

#include "render/picture.h"

namespace kine::render {

std::string pictureSvg(const Picture& picture);

}  // namespace kine::render
