// Pose data and forward kinematics. A Pose is the mutable per-evaluation data sized from a
// Skeleton: local rotations and translations, and the world transforms FK fills in.
// world[j] = world[parent] * (T(local_translations_j) * R(local_rotations_j)); at rest every
// local translation is the joint's rest offset, and a moving joint's replaces it (as a BVH
// position channel does); the root's is its world position.
#pragma once

#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "kine/skeleton.h"

namespace kine {

// A rigid transform: p -> rotation * p + translation.
struct Transform {
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 translation{0.0f};

  glm::vec3 apply(const glm::vec3& p) const { return translation + rotation * p; }
  glm::mat4 matrix() const;
};

Transform operator*(const Transform& a, const Transform& b);
Transform inverse(const Transform& t);

struct Pose {
  Pose() = default;
  // The rest pose of `skeleton`, world transforms filled in.
  explicit Pose(const Skeleton& skeleton);

  std::vector<glm::quat> local_rotations;     // full local rotation, rest rotation included
  std::vector<glm::vec3> local_translations;  // from the parent, in its frame (the root: world)
  std::vector<Transform> world;            // output of forwardKinematics
};

// Fills pose.world from the local rotations and translations. Does not allocate;
// the pose must be sized from this skeleton.
void forwardKinematics(const Skeleton& skeleton, Pose& pose);

// Resets local rotations and translations to the rest rotations and offsets.
void setRestPose(const Skeleton& skeleton, Pose& pose);

// rest_rotation(joint) * R(dof0, a0) * R(dof1, a1) * ...; `radians` has one angle per DOF.
glm::quat dofRotation(const Skeleton& skeleton, int joint, std::span<const float> radians);

// Sets every jointed joint's local rotation from a skeleton-wide angle vector indexed by
// Skeleton::firstDof (size Skeleton::dofCount()).
void applyDofAngles(const Skeleton& skeleton, std::span<const float> radians, Pose& pose);

// Whether each angle lies within its DOF's limits (up to `tolerance` radians).
bool withinLimits(const Skeleton& skeleton, int joint, std::span<const float> radians,
                  float tolerance = 1e-6f);

}  // namespace kine
