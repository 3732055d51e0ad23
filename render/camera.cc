#include "render/camera.h"

#include <cmath>
#include <stdexcept>

namespace kine::render {

View parseView(const std::string& name) {
  if (name == "front") return View::kFront;
  if (name == "side") return View::kSide;
  if (name == "three-quarter") return View::kThreeQuarter;
  throw std::invalid_argument("--view: expected front, side or three-quarter, got '" + name + "'");
}

Camera placeCamera(View view, const glm::vec3& facing, const glm::vec3& centre, float radius) {
  const glm::vec3 worldUp(0, 1, 0);
  glm::vec3 heading = facing;
  heading.y = 0;
  heading = glm::normalize(heading);
  const glm::vec3 rightOfCharacter = glm::cross(heading, worldUp);
  glm::vec3 toEye;
  switch (view) {
    case View::kFront: toEye = heading + 0.18f * worldUp; break;
    case View::kSide: toEye = rightOfCharacter + 0.18f * worldUp; break;
    // 35 degrees off the back, 30 above: the goal ahead faces the camera more than it turns away.
    default: toEye = (-heading * 0.819f + rightOfCharacter * 0.574f) * 0.87f + 0.5f * worldUp; break;
  }
  toEye = glm::normalize(toEye);
  Camera c;
  const float distance = radius / std::sin(0.5f * kFovY) * 1.05f;
  c.eye = centre + toEye * distance;
  c.back = toEye;
  c.right = glm::normalize(glm::cross(worldUp, c.back));
  c.up = glm::cross(c.back, c.right);
  c.focal = 1.0f / std::tan(0.5f * kFovY);
  return c;
}

void clipNear(std::vector<glm::vec3>& poly, float near, std::vector<glm::vec3>& scratch) {
  scratch.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3& a = poly[i];
    const glm::vec3& b = poly[(i + 1) % n];
    const bool ina = a.z <= -near, inb = b.z <= -near;
    if (ina) scratch.push_back(a);
    if (ina != inb) {
      const float t = (-near - a.z) / (b.z - a.z);
      scratch.push_back(a + (b - a) * t);
    }
  }
  poly.swap(scratch);
}

}  // namespace kine::render
