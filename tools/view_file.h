// The preview folder of a file, as `kine view` and `kine demo` write it.
#pragma once

#include <string>

#include "tools/rig_file.h"

namespace kine::cli {

struct ViewRequest {
  std::string input, out;  // the file to play; the folder to write (made if missing)
  float fps = 0.0f;        // action.json: frames per second of the bake; 0: 30
  RigOptions rig;          // .bvh: its units
  std::string animation;   // glTF: the animation the page opens on, by name; empty: the last (the one kine just added)
};

// Writes out/index.html, the model beside it and three.js's LICENSE, whole or not at all;
// returns "PATH (what it plays; ...)". Throws InputError / std::invalid_argument for bad
// input, OutputError or OutputError when the folder cannot be written.
std::string writeViewFolder(const ViewRequest& request);

}  // namespace kine::cli
