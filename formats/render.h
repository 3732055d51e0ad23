// Pictures of a motion: a filmstrip of frames side by side, each a shaded perspective view of
// triangles (the body and the scene) from one camera placed from the bounds of the motion.
// Triangles are lit by one light (Lambert, two-sided) and drawn far to near (painter's order,
// by each triangle's centroid depth, large ones split first); the body casts a soft shadow
// on the floor; a scene object that stands between the camera and the body is drawn
// see-through, so a wall or a door never hides the character. The picture is a list of 2D
// shapes written as SVG text or, through cairo, as a PNG: both come from the same shapes, so
// they show the same thing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace kine::formats {

// What a triangle is part of: the camera frames the body and the targets; scenery (walls)
// only has to be there, and turns see-through where it stands between the camera and the body.
enum class RenderRole { kBody, kTarget, kScenery };

struct RenderTriangle {
  glm::vec3 p[3];      // world, +Y up, any unit (the floor is the plane y = floor_y)
  glm::vec3 colour;    // linear RGB 0..1, before lighting
  RenderRole role = RenderRole::kBody;
  int object = -1;     // triangles of one object (a wall) turn see-through together
};

// A mark drawn over the picture: a polyline in the world (the door's swing on the floor), or
// a ring around a world point with a label (the touch).
struct RenderMark {
  std::vector<glm::vec3> line;   // two or more points: a polyline
  glm::vec3 point{0.0f};         // line empty: a ring around this point
  std::string label;             // beside the ring or the line's last point
  glm::vec3 colour{0.85f, 0.15f, 0.1f};
};

struct RenderFrame {
  std::vector<RenderTriangle> triangles;
  std::vector<RenderMark> marks;
  int frame = 0;          // shown under the panel: "frame 37  1.23 s"
  double time_s = 0.0;
  std::string note;       // a third caption item, e.g. "touch" or "door 42°"; may be empty
  bool highlight = false; // the caption of a key frame (the touch) stands out
};

enum class RenderView { kFront, kSide, kThreeQuarter };
// "front", "side" or "three-quarter"; throws std::invalid_argument "expected ..., got ...".
RenderView parseRenderView(const std::string& name);

struct RenderOptions {
  int width = 1800;        // the whole strip, pixels: 64-16384
  int height = 460;        // 64-16384; a caption band of about 9% of it is under the frames
  RenderView view = RenderView::kThreeQuarter;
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
void validate(const RenderOptions& options);

// A 2D shape in pixels (origin top left, y down), in the order drawn.
struct Shape {
  enum Kind { kPolygon, kPolyline, kCircle, kText, kGroupBegin, kGroupEnd } kind = kPolygon;
  // polygon corners, polyline points; circle centre; text anchor (baseline); for a group, an
  // optional clip rectangle as {origin, size}
  std::vector<glm::vec2> points;
  glm::vec3 fill{0.0f};           // sRGB 0..1 (polygon fill, text colour)
  glm::vec3 stroke{0.0f};         // sRGB 0..1 (polyline, circle, polygon seam)
  float opacity = 1.0f;           // polygon and group opacity
  float stroke_width = 0.0f;      // 0: no stroke
  float radius = 0.0f;            // circle
  float font_size = 0.0f;         // text, pixels
  bool bold = false;
  bool centred = false;           // text centred on its anchor (else it starts there)
  std::string text;
};

struct Picture {
  int width = 0;
  int height = 0;
  glm::vec3 background{1.0f};     // sRGB
  std::vector<Shape> shapes;
  // Where each frame's panel is (x, y, width, height) and where its scene is drawn: panels
  // [k] is frames[k]'s, image_area excludes the caption band.
  struct Panel {
    glm::vec2 origin{0.0f}, size{0.0f};
    glm::vec2 image_min{0.0f}, image_max{0.0f};  // the bounds of what was drawn of the scene
  };
  std::vector<Panel> panels;
};

// The filmstrip of `frames`, one panel each, left to right. Throws std::invalid_argument for
// no frames, non-finite points, more than kMaxRenderTriangles over all frames, or bad
// options. Large triangles are split for the depth order, at most about 2^18 pieces a frame.
inline constexpr std::size_t kMaxRenderTriangles = 16'000'000;
Picture renderFilmstrip(const std::vector<RenderFrame>& frames, const RenderOptions& options);

std::string pictureSvg(const Picture& picture);
// PNG bytes through cairo; throws std::runtime_error when cairo fails.
std::string picturePng(const Picture& picture);

// The 12 triangles of a box (centre, unit axes as columns, half extents), outward faces
// counter-clockwise.
void appendBoxTriangles(const glm::vec3& centre, const glm::vec3 axes[3], const glm::vec3& half_extents,
                        const glm::vec3& colour, RenderRole role, std::vector<RenderTriangle>& out, int object = -1);

// `count` frame indices evenly spread over [0, frame_count), first and last included, with
// each of `keep` (when in range) replacing the nearest chosen one other than the first, the
// last and the key frames before it (a key frame with none left to replace is left out);
// sorted, no duplicates.
std::vector<int> chooseFrames(int frame_count, int count, const std::vector<int>& keep = {});

}  // namespace kine::formats
