// Triangles in the world to shapes on one panel of a picture: near-plane clipping and
// projection, the floor, the body's shadow, and the triangles lit (one light, Lambert,
// two-sided) and drawn far to near (painter's order by each piece's centroid depth, large
// triangles split first); scenery that stands between the camera and the body is drawn
// see-through, so a wall or a door never hides the character.
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/camera.h"
#include "render/picture.h"

namespace kine::render {

// What a triangle is part of: the camera frames the body and the targets; scenery (walls)
// only has to be there, and turns see-through where it stands between the camera and the body.
enum class Role { kBody, kTarget, kScenery };

struct Triangle {
  glm::vec3 p[3];      // world, +Y up, any unit (the floor is a plane y = floor)
  glm::vec3 colour;    // linear RGB 0..1, before lighting
  Role role = Role::kBody;
  int object = -1;     // triangles of one object (a wall) turn see-through together
};

inline constexpr float kSeeThrough = 0.22f;  // opacity of scenery between the camera and the body

float srgb(float linear);  // linear 0..1 (clamped) to sRGB
glm::vec3 srgb(const glm::vec3& linear);

// Where a panel draws: its camera, the near plane (view space z = -near) and the mapping from
// the image plane to pixels, pixels = centre + (q - mid) * scale.
struct PanelView {
  Camera camera;
  float near = 0.0f;
  glm::vec2 centre{0.0f}, mid{0.0f};
  float scale = 1.0f;
  glm::vec2 toPixels(const glm::vec2& q) const { return centre + (q - mid) * scale; }
};

// Draws into `out` (appending shapes). Keeps its working space between calls: one per strip.
class PanelRaster {
 public:
  // The bounds, in pixels, of what was drawn of the body since the last resetBounds().
  glm::vec2 body_min{0.0f}, body_max{0.0f};
  void resetBounds();

  // A world polygon, clipped at the near plane and projected; nothing when it is all behind.
  // `seam`: outlined in its own colour (hides the hairlines between neighbours) when opaque.
  void polygon(const PanelView& view, std::initializer_list<glm::vec3> world, const glm::vec3& fill, float opacity, bool seam,
               bool body, std::vector<Shape>& out);
  // A checkerboard floor at y = floor_y around `centre`, a few tiles across `radius`.
  void floor(const PanelView& view, const glm::vec3& centre, float radius, float floor_y, std::vector<Shape>& out);
  // The body's triangles flattened onto the floor along the light, in one translucent group
  // (overlaps do not darken twice).
  void shadow(const PanelView& view, const std::vector<Triangle>& triangles, const glm::vec3& toLight, float floor_y, std::vector<Shape>& out);
  // Every triangle, split until no edge is longer than `longest` (at most 9 halvings, fewer with
  // many triangles: about 2^18 pieces at most), sorted far to near, lit from `toLight`.
  // `object_count`: one more than the largest object id.
  void triangles(const PanelView& view, const std::vector<Triangle>& triangles, const glm::vec3& toLight, float longest, int object_count,
                 std::vector<Shape>& out);

 private:
  struct Drawn {
    float depth;
    int triangle;
  };
  void split(const Triangle& t, float longest, int max_level);
  void collectBodyPoints(const PanelView& view, const std::vector<Triangle>& triangles);
  bool hidesBody(const PanelView& view, const Triangle& t) const;

  std::vector<glm::vec3> poly_, scratch_;
  std::vector<Triangle> pieces_;
  std::vector<std::pair<Triangle, int>> stack_;
  std::vector<Drawn> order_;
  std::vector<unsigned char> see_through_;  // per object id: it hides the body in this frame
  std::vector<std::pair<float, glm::vec2>> body_points_;  // view depth and image point
  glm::vec2 body_lo_{0.0f}, body_hi_{0.0f};
  std::size_t stride_ = 1;
};

}  // namespace kine::render
