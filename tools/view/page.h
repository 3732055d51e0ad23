// The preview page kine view writes: one self-contained index.html carrying the bundled
// script (view_assets.h), a JSON config and the model as base64, so that it plays from
// file:// (where Chromium blocks module scripts and fetches of other files) and from any server.
#pragma once

#include <string>
#include <vector>

namespace kine::cli::view {

// The learning curve of kine learn's curve.csv: one entry per epoch.
struct Curve {
  std::vector<double> epoch, actions, average;
};

struct PageInput {
  std::string title;         // shown on the page and in its <title>
  std::string summary;       // one line under the title (may be empty)
  std::string kind = "glb";  // "glb" or "bvh": how the page reads `model`
  std::string model;         // the GLB bytes or the BVH text
  std::string model_file;    // its name beside index.html ("model.glb")
  double fps = 0;            // 0: from the animation's keys
  double metres_per_unit = 1;  // the model's unit in metres: the page scales it to metres (BVH, or a glTF in centimetres)
  int touch_frame = -1, door_open_frame = -1;  // marked on the timeline; -1: none
  const Curve* curve = nullptr;
  std::string generator;     // "kine 0.1.0"
  std::string animation;     // the animation the page opens on, by name; empty: the last
};

std::string indexHtml(const PageInput& input);

// kine learn's curve.csv (header epoch,actions,average_actions,...): throws std::invalid_argument
// "line N: expected ..., found ..." for text that is not such a file.
Curve parseCurveCsv(const std::string& text);

}  // namespace kine::cli::view
