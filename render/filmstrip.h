// A filmstrip: frames of a motion side by side, each a shaded perspective view of triangles
// (the body and the scene, render/raster.h) from a camera placed from the bounds of the
// motion (render/camera.h), with marks drawn over it and a caption band under it. The
// result is a picture (render/picture.h), written by render/svg.h or render/png.h.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/camera.h"
#include "render/picture.h"
#include "render/raster.h"

namespace kine::render {

// A mark drawn over the picture: a polyline in the world (the door's swing on the floor), or
// a ring around a world point with a label (the touch).
struct Mark {
  std::vector<glm::vec3> line;   // two or more points: a polyline
  glm::vec3 point{0.0f};         // line empty: a ring around this point
  std::string label;             // beside the ring or the line's last point
  glm::vec3 colour{0.85f, 0.15f, 0.1f};
};

struct Frame {
  std::vector<Triangle> triangles;
  std::vector<Mark> marks;
  int frame = 0;          // shown under the panel: "frame 37  1.23 s"
  double time_s = 0.0;
  std::string note;       // a third caption item, e.g. "touch" or "door 42°"; may be empty
  bool highlight = false; // the caption of a key frame (the touch) stands out
};

struct FilmstripOptions {
  int width = 1800;        // the whole strip, pixels: 64-16384
  int height = 460;        // 64-16384; a caption band of about 9% of it is under the frames
  View view = View::kThreeQuarter;
  // Where the character faces (world, on the floor plane) and where it stands: the views are
  // taken relative to them. front: facing the camera; side: from the character's right;
  // three-quarter: from behind its right shoulder and above, looking where it goes.
  glm::vec3 heading{0.0f, 0.0f, 1.0f};
  float floor_y = 0.0f;
  float size_hint = 0.0f;  // the body's height in the triangles' unit; 0: taken from the bounds
  std::string title;       // optional, top left of the first panel
};
// Throws std::invalid_argument naming the option for a size outside its range or a heading
// without a component on the floor plane.
void validate(const FilmstripOptions& options);

struct Filmstrip {
  Picture picture;
  // Where each frame's panel is (x, y, width, height) and where its scene is drawn: panels
  // [k] is frames[k]'s; the image bounds exclude the caption band.
  struct Panel {
    glm::vec2 origin{0.0f}, size{0.0f};
    glm::vec2 image_min{0.0f}, image_max{0.0f};  // the bounds of what was drawn of the body
  };
  std::vector<Panel> panels;
};

// The filmstrip of `frames`, one panel each, left to right. Throws std::invalid_argument for
// no frames, non-finite points, more than kMaxTriangles over all frames, or bad options.
// Large triangles are split for the depth order, at most about 2^18 pieces a frame.
inline constexpr std::size_t kMaxTriangles = 16'000'000;
Filmstrip renderFilmstrip(const std::vector<Frame>& frames, const FilmstripOptions& options);

// `count` frame indices evenly spread over [0, frame_count), first and last included, with
// each of `keep` (when in range) replacing the nearest chosen one other than the first, the
// last and the key frames before it (a key frame with none left to replace is left out);
// sorted, no duplicates.
std::vector<int> chooseFrames(int frame_count, int count, const std::vector<int>& keep = {});

}  // namespace kine::render
