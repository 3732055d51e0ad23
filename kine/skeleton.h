// The skeleton model: joint names, parents (parent before child), rest offsets and
// rotations, named degrees of freedom with limits, and a body box per segment.
// A RawSkeleton is the editable description; buildSkeleton validates it once and returns an
// immutable Skeleton that every algorithm (FK, IK, collision) takes by const reference.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "kine/obb.h"

namespace kine {

// One rotational degree of freedom of a joint: a rotation about `axis` (unit, in the joint's
// rest frame) limited to [min_degrees, max_degrees]. A positive angle is the anatomical
// positive direction named by `name` (flexion, abduction, twist, ...).
struct RawDof {
  std::string name;
  glm::vec3 axis{1.0f, 0.0f, 0.0f};
  float min_degrees = -180.0f;
  float max_degrees = 180.0f;
};

struct RawJoint {
  std::string name;
  int parent = -1;                       // index of an earlier joint, or -1 for the root
  glm::vec3 offset{0.0f};                // from the parent joint, in the parent's frame; metres
  glm::quat rest_rotation{1, 0, 0, 0};   // local rotation at rest (identity for a Biped)
  std::vector<RawDof> dofs;              // applied in order: R = rest * R(d0) * R(d1) * ...
  std::optional<Obb> box;                // body box in this joint's frame, or none (end nodes)
};

struct RawSkeleton {
  std::vector<RawJoint> joints;
};

// The runtime form of a degree of freedom: radians.
struct Dof {
  std::string name;
  glm::vec3 axis{1.0f, 0.0f, 0.0f};
  float min_radians = 0.0f;
  float max_radians = 0.0f;
};

class Skeleton {
 public:
  int jointCount() const { return static_cast<int>(names_.size()); }
  const std::string& name(int joint) const { return names_[joint]; }
  int parent(int joint) const { return parents_[joint]; }
  const glm::vec3& restOffset(int joint) const { return offsets_[joint]; }
  const glm::quat& restRotation(int joint) const { return rest_rotations_[joint]; }
  std::span<const Dof> dofs(int joint) const {
    return {dofs_.data() + dof_begin_[joint], dofs_.data() + dof_begin_[joint + 1]};
  }
  // Index of the joint's first DOF in the skeleton-wide DOF numbering.
  int firstDof(int joint) const { return dof_begin_[joint]; }
  int dofCount() const { return static_cast<int>(dofs_.size()); }
  const std::optional<Obb>& box(int joint) const { return boxes_[joint]; }

  std::span<const int> parents() const { return parents_; }
  std::span<const glm::vec3> restOffsets() const { return offsets_; }
  std::span<const std::string> names() const { return names_; }

  // The joint with this exact name, or -1.
  int find(std::string_view name) const;
  // The joint's children, in index order.
  std::vector<int> children(int joint) const;

 private:
  friend Skeleton buildSkeleton(const RawSkeleton& raw);
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<glm::vec3> offsets_;
  std::vector<glm::quat> rest_rotations_;
  std::vector<Dof> dofs_;
  std::vector<int> dof_begin_;  // jointCount() + 1 entries
  std::vector<std::optional<Obb>> boxes_;
};

// Validates and freezes a raw description. Throws std::invalid_argument naming the joint
// and what was expected: at least one joint; joint 0 the only root; parents earlier in the
// list; unique non-empty names; finite offsets; unit rest rotations; unit DOF axes; limits
// with min <= max within [-360, 360] degrees; boxes with finite centres, orthonormal axes and
// non-negative extents.
Skeleton buildSkeleton(const RawSkeleton& raw);

}  // namespace kine
