// Small JSON files users hand to `kine learn`: a Biped character ({"height": 1.6,
// "spine_links": 3, ...}, the fields of BipedOptions) and a door scene ({"wall_distance":
// 0.5, ...}, the fields of DoorSceneOptions). Errors name the file, line and column, the
// field, what was expected and what was found, on one line.
#pragma once

#include <string>

#include "formats/input_error.h"
#include "kine/biped.h"
#include "kine/scene.h"

namespace kine::formats {

// A character file describes a person: its height is 0.5 to 3 m (validate() alone takes any
// height in (0, 3], for programs that build toy Bipeds). action.json's readers hold to it too.
inline constexpr double kMinCharacterHeightM = 0.5;
inline constexpr double kMaxCharacterHeightM = 3.0;

// Every field is optional (the defaults of BipedOptions / DoorSceneOptions); unknown fields,
// numbers a float cannot hold, whole numbers past an int and values outside the ranges of
// validate() and makeDoorScene() are InputErrors.
BipedOptions readBipedJson(const std::string& path);
DoorSceneOptions readSceneJson(const std::string& path);

}  // namespace kine::formats
