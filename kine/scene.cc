#include "kine/scene.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "kine/rotation.h"

namespace kine {

int Scene::findObject(std::string_view name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Scene::findHinge(std::string_view name) const {
  for (std::size_t i = 0; i < hinges.size(); ++i) {
    if (hinges[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Obb worldBox(const Scene& scene, int object, std::span<const float> hinge_angles, std::span<const glm::vec3> mover_offsets) {
  const SceneObject& o = scene.objects[object];
  if (o.mover >= 0) {
    Obb b = o.box;
    if (static_cast<std::size_t>(o.mover) < mover_offsets.size()) b.center += mover_offsets[o.mover];
    return b;
  }
  if (o.hinge < 0) return o.box;
  const SceneHinge& h = scene.hinges[o.hinge];
  const glm::mat3 r = glm::mat3_cast(axisAngle(h.axis, hinge_angles[o.hinge]));
  Obb b = o.box;
  b.center = h.pivot + r * (o.box.center - h.pivot);
  b.axes = r * o.box.axes;
  return b;
}

glm::vec3 Placement::direction(const glm::vec3& d) const {
  const float c = std::cos(heading_radians), sn = std::sin(heading_radians);
  return {c * d.x + sn * d.z, d.y, -sn * d.x + c * d.z};
}
glm::quat Placement::rotation() const { return glm::angleAxis(heading_radians, glm::vec3(0.0f, 1.0f, 0.0f)); }
glm::vec3 Placement::point(const glm::vec3& p) const { return direction(p) + position; }
Obb Placement::box(const Obb& b) const {
  if (identity()) return b;
  Obb o = b;
  o.center = point(b.center);
  for (int i = 0; i < 3; ++i) o.axes[i] = direction(b.axes[i]);
  return o;
}
Placement Placement::inverse() const {
  Placement inv;
  inv.heading_radians = -heading_radians;
  inv.position = -inv.direction(position);
  return inv;
}

Scene placed(const Scene& scene, const Placement& p) {
  if (p.identity()) return scene;
  Scene s = scene;
  for (SceneObject& o : s.objects) o.box = p.box(o.box);
  for (SceneHinge& h : s.hinges) {
    h.pivot = p.point(h.pivot);
    h.axis = p.direction(h.axis);
  }
  return s;
}

}  // namespace kine
