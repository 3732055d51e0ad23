#include "kine/skeleton.h"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include <glm/geometric.hpp>

namespace kine {

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

[[noreturn]] void fail(const RawJoint& joint, int index, const std::string& what) {
  throw std::invalid_argument("skeleton joint " + std::to_string(index) + " '" + joint.name + "': " + what);
}
}  // namespace

int Skeleton::find(std::string_view name) const {
  for (int j = 0; j < jointCount(); ++j) {
    if (names_[j] == name) return j;
  }
  return -1;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (int j = joint + 1; j < jointCount(); ++j) {
    if (parents_[j] == joint) out.push_back(j);
  }
  return out;
}

Skeleton buildSkeleton(const RawSkeleton& raw) {
  if (raw.joints.empty()) throw std::invalid_argument("skeleton: expected at least one joint, got none");
  Skeleton s;
  std::unordered_set<std::string> seen;
  s.dof_begin_.push_back(0);
  for (int j = 0; j < static_cast<int>(raw.joints.size()); ++j) {
    const RawJoint& joint = raw.joints[j];
    if (joint.name.empty()) fail(joint, j, "expected a non-empty name");
    if (!seen.insert(joint.name).second) fail(joint, j, "expected a unique name, got a second joint of that name");
    if (j == 0 && joint.parent != -1) fail(joint, j, "expected the first joint to be the root (parent -1), got parent " + std::to_string(joint.parent));
    if (j > 0 && (joint.parent < 0 || joint.parent >= j)) {
      fail(joint, j, "expected a parent among the earlier joints 0.." + std::to_string(j - 1) + ", got " + std::to_string(joint.parent));
    }
    if (!finite(joint.offset)) fail(joint, j, "expected a finite offset");
    const glm::quat& q = joint.rest_rotation;
    const float qn = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!(std::fabs(qn - 1.0f) < 1e-4f)) fail(joint, j, "expected a unit rest rotation, got norm " + std::to_string(qn));
    for (const RawDof& dof : joint.dofs) {
      if (dof.name.empty()) fail(joint, j, "expected every degree of freedom to have a name");
      if (!finite(dof.axis) || std::fabs(glm::length(dof.axis) - 1.0f) > 1e-4f) {
        fail(joint, j, "degree of freedom '" + dof.name + "': expected a unit axis");
      }
      if (!(dof.min_degrees <= dof.max_degrees) || dof.min_degrees < -360.0f || dof.max_degrees > 360.0f) {
        fail(joint, j, "degree of freedom '" + dof.name + "': expected limits with min <= max within [-360, 360] degrees, got [" +
                           std::to_string(dof.min_degrees) + ", " + std::to_string(dof.max_degrees) + "]");
      }
      constexpr float kDegToRad = 3.14159265358979323846f / 180.0f;
      s.dofs_.push_back(Dof{dof.name, glm::normalize(dof.axis), dof.min_degrees * kDegToRad, dof.max_degrees * kDegToRad});
    }
    if (joint.box) {
      const Obb& b = *joint.box;
      if (!finite(b.center) || !finite(b.half_extents) || b.half_extents.x < 0 || b.half_extents.y < 0 || b.half_extents.z < 0) {
        fail(joint, j, "expected a body box with a finite centre and non-negative half extents");
      }
      for (int a = 0; a < 3; ++a) {
        for (int c = 0; c < 3; ++c) {
          const float d = glm::dot(b.axes[a], b.axes[c]);
          if (std::fabs(d - (a == c ? 1.0f : 0.0f)) > 1e-4f) fail(joint, j, "expected a body box with orthonormal axes");
        }
      }
    }
    s.names_.push_back(joint.name);
    s.parents_.push_back(joint.parent);
    s.offsets_.push_back(joint.offset);
    s.rest_rotations_.push_back(glm::normalize(joint.rest_rotation));
    s.dof_begin_.push_back(static_cast<int>(s.dofs_.size()));
    s.boxes_.push_back(joint.box);
  }
  return s;
}

}  // namespace kine
