#include "kine/retarget.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace kine {

namespace {

// The joint a mapped joint's bone points to: the next role down the body.
RoleKey nextRole(const RoleKey& k, const RoleMap& roles) {
  switch (k.role) {
    case Role::kHips: return {Role::kSpine, RoleSide::kCenter, 0};
    case Role::kSpine:
      return roles.joint({Role::kSpine, RoleSide::kCenter, k.index + 1}) >= 0 ? RoleKey{Role::kSpine, RoleSide::kCenter, k.index + 1}
                                                                              : RoleKey{Role::kNeck, RoleSide::kCenter, 0};
    case Role::kNeck:
      return roles.joint({Role::kNeck, RoleSide::kCenter, k.index + 1}) >= 0 ? RoleKey{Role::kNeck, RoleSide::kCenter, k.index + 1}
                                                                             : RoleKey{Role::kHead, RoleSide::kCenter, 0};
    case Role::kClavicle: return {Role::kUpperArm, k.side, 0};
    case Role::kUpperArm: return {Role::kForearm, k.side, 0};
    case Role::kForearm: return {Role::kHand, k.side, 0};
    case Role::kThigh: return {Role::kCalf, k.side, 0};
    case Role::kCalf: return {Role::kFoot, k.side, 0};
    case Role::kFoot: return {Role::kToe, k.side, 0};
    default: return k;  // head, hand, toe: no bone to align
  }
}

// The rotation taking unit vector a onto unit vector b by the shortest arc.
glm::quat between(const glm::vec3& a, const glm::vec3& b) {
  const float d = glm::dot(a, b);
  if (d > 1.0f - 1e-7f) return glm::quat(1, 0, 0, 0);
  if (d < -1.0f + 1e-7f) {
    glm::vec3 axis = glm::cross(a, glm::vec3(1, 0, 0));
    if (glm::length(axis) < 1e-3f) axis = glm::cross(a, glm::vec3(0, 1, 0));
    return glm::angleAxis(3.14159265358979f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

}  // namespace

MotionClip retargetClip(const Skeleton& src, const RoleMap& srcRoles, const MotionClip& clip, const Skeleton& trg,
                        const RoleMap& trgRoles, RetargetReport* report) {
  validateClip(src, clip);
  requireBodyRoles(src, srcRoles);
  requireBodyRoles(trg, trgRoles);
  const Pose srcRest(src), trgRest(trg);

  // Source joint for each target joint, and the rest alignment A (world).
  const int n = trg.jointCount();
  std::vector<int> sourceOf(n, -1);
  std::vector<glm::quat> align(n, glm::quat(1, 0, 0, 0));
  const int srcSpines = srcRoles.chainLength(Role::kSpine), trgSpines = trgRoles.chainLength(Role::kSpine);
  const int srcNecks = srcRoles.chainLength(Role::kNeck), trgNecks = trgRoles.chainLength(Role::kNeck);
  int mapped = 0;
  for (int j = 0; j < n; ++j) {
    if (!trgRoles.role_of_joint[j]) continue;
    RoleKey k = *trgRoles.role_of_joint[j];
    RoleKey sk = k;
    // Chains of different lengths: map by position along the chain.
    if (k.role == Role::kSpine && trgSpines > 0) sk.index = std::min(srcSpines - 1, k.index * srcSpines / trgSpines);
    if (k.role == Role::kNeck && trgNecks > 0) sk.index = srcNecks > 0 ? std::min(srcNecks - 1, k.index * srcNecks / trgNecks) : -1;
    const int s = sk.index >= 0 ? srcRoles.joint(sk) : -1;
    if (s < 0) continue;
    sourceOf[j] = s;
    ++mapped;
    const RoleKey next = nextRole(k, trgRoles);
    const RoleKey srcNext = nextRole(sk, srcRoles);
    const int tj = trgRoles.joint(next), sj = srcRoles.joint(srcNext);
    if (tj >= 0 && sj >= 0 && !(next == k)) {
      const glm::vec3 dt = trgRest.world[tj].translation - trgRest.world[j].translation;
      const glm::vec3 ds = srcRest.world[sj].translation - srcRest.world[s].translation;
      if (glm::length(dt) > 1e-6f && glm::length(ds) > 1e-6f) align[j] = between(glm::normalize(dt), glm::normalize(ds));
    }
  }

  // Hip heights above each rig's lowest joint; a rig whose rest pose hangs below the floor
  // (BVH rests are built around the hips at the origin) is lifted to stand on it.
  const int hipsS = srcRoles.joint(Role::kHips), hipsT = trgRoles.joint(Role::kHips);
  auto lowest = [](const Skeleton& sk, const Pose& p) {
    float y = p.world[0].translation.y;
    for (int j = 0; j < sk.jointCount(); ++j) y = std::min(y, p.world[j].translation.y);
    return y;
  };
  const float groundS = lowest(src, srcRest), groundT = lowest(trg, trgRest);
  const float hS = srcRest.world[hipsS].translation.y - groundS, hT = trgRest.world[hipsT].translation.y - groundT;
  const float scale = hS > 1e-6f ? hT / hS : 1.0f;
  const float lift = groundT < -1e-6f ? groundS * scale - groundT : 0.0f;

  MotionClip out = makeRestClip(trg, clip.frameCount(), clip.frame_time, clip.hinge_count);
  out.hinge_angles = clip.hinge_angles;
  Pose srcPose(src), trgPose(trg);
  for (int f = 0; f < clip.frameCount(); ++f) {
    poseAtFrame(src, clip, f, srcPose);
    const glm::vec3 delta = srcPose.world[hipsS].translation - srcRest.world[hipsS].translation;
    trgPose.root_translation = trgRest.root_translation + glm::vec3(0.0f, lift, 0.0f) + delta * scale;
    // Parent before child: each joint's world is set, then its local follows from the parent's.
    for (int j = 0; j < n; ++j) {
      const int p = trg.parent(j);
      const glm::quat parentWorld = p < 0 ? glm::quat(1, 0, 0, 0) : trgPose.world[p].rotation;
      glm::quat local = trg.restRotation(j);
      if (sourceOf[j] >= 0) {
        const int s = sourceOf[j];
        const glm::quat world =
            srcPose.world[s].rotation * glm::inverse(srcRest.world[s].rotation) * align[j] * trgRest.world[j].rotation;
        local = glm::normalize(glm::inverse(parentWorld) * world);
      }
      trgPose.local_rotations[j] = local;
      trgPose.world[j].rotation = parentWorld * local;
      trgPose.world[j].translation = p < 0 ? trgPose.root_translation : trgPose.world[p].apply(trg.restOffset(j));
    }
    for (int j = 0; j < n; ++j) out.rotation(f, j) = trgPose.local_rotations[j];
    out.root_translation[f] = trgPose.root_translation;
  }
  if (report) {
    report->root_scale = scale;
    report->mapped_joints = mapped;
  }
  return out;
}

}  // namespace kine
