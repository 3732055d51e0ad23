// Small JSON files users hand to `kine learn`: a Biped character ({"height": 1.6,
// "spine_links": 3, ...}, the fields of BipedOptions) and a door scene ({"wall_distance":
// 0.5, ...}, the fields of DoorSceneOptions). Errors name the file, line and column, what
// was expected and what was found.
#pragma once

#include <stdexcept>
#include <string>

#include "kine/biped.h"
#include "kine/scene.h"

namespace kine::formats {

// What a reader of a user file throws: its message is "file:line:column: expected X, found Y".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

BipedOptions readBipedJson(const std::string& path);
DoorSceneOptions readSceneJson(const std::string& path);

}  // namespace kine::formats
