#include "kine/fk.h"

#include <cassert>

#include <glm/gtc/matrix_transform.hpp>

#include "kine/rotation.h"

namespace kine {

glm::mat4 Transform::matrix() const {
  glm::mat4 m = glm::mat4_cast(rotation);
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

Transform operator*(const Transform& a, const Transform& b) {
  return Transform{a.rotation * b.rotation, a.translation + a.rotation * b.translation};
}

Transform inverse(const Transform& t) {
  const glm::quat r = glm::conjugate(t.rotation);
  return Transform{r, -(r * t.translation)};
}

Pose::Pose(const Skeleton& skeleton)
    : local_rotations(skeleton.jointCount()), local_translations(skeleton.jointCount()), world(skeleton.jointCount()) {
  setRestPose(skeleton, *this);
  forwardKinematics(skeleton, *this);
}

void setRestPose(const Skeleton& skeleton, Pose& pose) {
  for (int j = 0; j < skeleton.jointCount(); ++j) {
    pose.local_rotations[j] = skeleton.restRotation(j);
    pose.local_translations[j] = skeleton.restOffset(j);
  }
}

void forwardKinematics(const Skeleton& skeleton, Pose& pose) {
  const int n = skeleton.jointCount();
  assert(static_cast<int>(pose.world.size()) == n && static_cast<int>(pose.local_rotations.size()) == n &&
         static_cast<int>(pose.local_translations.size()) == n);
  const int* parents = skeleton.parents().data();
  const glm::vec3* offsets = pose.local_translations.data();
  const glm::quat* local = pose.local_rotations.data();
  Transform* world = pose.world.data();
  world[0].rotation = local[0];
  world[0].translation = offsets[0];
  for (int j = 1; j < n; ++j) {
    const Transform& p = world[parents[j]];
    world[j].rotation = p.rotation * local[j];
    world[j].translation = p.translation + p.rotation * offsets[j];
  }
}

glm::quat dofRotation(const Skeleton& skeleton, int joint, std::span<const float> radians) {
  const std::span<const Dof> dofs = skeleton.dofs(joint);
  assert(radians.size() >= dofs.size());
  glm::quat q = skeleton.restRotation(joint);
  for (std::size_t k = 0; k < dofs.size(); ++k) q = q * axisAngle(dofs[k].axis, radians[k]);
  return q;
}

void applyDofAngles(const Skeleton& skeleton, std::span<const float> radians, Pose& pose) {
  assert(static_cast<int>(radians.size()) == skeleton.dofCount());
  for (int j = 0; j < skeleton.jointCount(); ++j) {
    const int first = skeleton.firstDof(j);
    const std::size_t count = skeleton.dofs(j).size();
    if (count > 0) pose.local_rotations[j] = dofRotation(skeleton, j, radians.subspan(first, count));
  }
}

bool withinLimits(const Skeleton& skeleton, int joint, std::span<const float> radians, float tolerance) {
  const std::span<const Dof> dofs = skeleton.dofs(joint);
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (radians[k] < dofs[k].min_radians - tolerance || radians[k] > dofs[k].max_radians + tolerance) return false;
  }
  return true;
}

}  // namespace kine
