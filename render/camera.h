// The camera of a picture: a pinhole looking at the centre of what it must show, from a view
// taken relative to where the character faces, far enough for a bounding sphere to fit its
// lens; and the near-plane clip that keeps projected polygons in front of it.
#pragma once

#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace kine::render {

enum class View { kFront, kSide, kThreeQuarter };
// "front", "side" or "three-quarter"; throws std::invalid_argument "expected ..., got ...".
View parseView(const std::string& name);

inline constexpr float kFovY = 0.61f;  // vertical field of view, radians (35 degrees: a portrait lens)

struct Camera {
  glm::vec3 eye{0.0f}, right{1, 0, 0}, up{0, 1, 0}, back{0, 0, 1};  // view basis (looking along -back)
  float focal = 1.0f;  // 1 / tan(kFovY / 2): a point at the lens's vertical edge projects to y = -1 or 1
  // View space: x right, y up, z toward the viewer (visible points have z < 0).
  glm::vec3 view(const glm::vec3& p) const {
    const glm::vec3 d = p - eye;
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, back)};
  }
  // A view-space point (z < 0) on the image plane: x right, y down, the centre of view at 0.
  glm::vec2 project(const glm::vec3& v) const { return {focal * v.x / -v.z, -focal * v.y / -v.z}; }
};

// The camera of `view` aimed at `centre`, at the distance where a sphere of `radius` about it
// fits the lens with 5% to spare. World +Y is up; `heading` (along the floor, any length but
// not vertical) is where the character faces. front: facing the camera; side: from the
// character's right; three-quarter: from behind its right shoulder and above.
Camera placeCamera(View view, const glm::vec3& heading, const glm::vec3& centre, float radius);

// Sutherland-Hodgman against the near plane z = -near of a view-space polygon, in place:
// what is left has every point at z <= -near. `scratch` is working space.
void clipNear(std::vector<glm::vec3>& polygon, float near, std::vector<glm::vec3>& scratch);

}  // namespace kine::render
