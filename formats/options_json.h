// Small JSON files users hand to `kine learn`: a Biped character ({"height": 1.6,
// "spine_links": 3, ...}, the fields of BipedOptions) and a door scene ({"wall_distance":
// 0.5, ...}, the fields of DoorSceneOptions). Errors name the file, line and column, what
// was expected and what was found.
#pragma once

#include <string>

#include "formats/input_error.h"
#include "kine/biped.h"
#include "kine/scene.h"

namespace kine::formats {

BipedOptions readBipedJson(const std::string& path);
DoorSceneOptions readSceneJson(const std::string& path);

}  // namespace kine::formats
