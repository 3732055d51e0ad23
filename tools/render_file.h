// The filmstrip of a file, as `kine render` and `kine demo` draw it.
#pragma once

#include <string>
#include <vector>

#include "render/camera.h"
#include "tools/rig_file.h"

namespace kine::cli {

struct RenderRequest {
  int frames = 6;
  int width = 1800, height = 460;
  render::View view = render::View::kThreeQuarter;
  bool svg = false;  // else PNG
  RigOptions rig;    // for a BVH or glTF input
};

struct RenderResult {
  std::string bytes;              // the PNG or SVG
  int frames = 0;
  std::vector<int> frame_numbers; // the frames drawn, in order
  int touch_frame = -1;           // action.json: the frame the palm reaches the knob
};

// An action.json (by its .json extension), a .bvh, or a .gltf/.glb. Throws InputError for a
// malformed file, std::invalid_argument for bad options.
RenderResult renderFile(const std::string& input, const RenderRequest& request);

}  // namespace kine::cli
