// Retargeting a motion from one skeleton to another by joint roles. Each mapped target joint
// takes the source joint's world rotation relative to the source's rest, applied to the
// target's rest after aligning the two rests' bone directions (so T-pose, A-pose, arms-down
// and bones-along-X rigs all transfer without twisting):
//   W_trg(t) = W_src(t) * inv(W_src_rest) * A * W_trg_rest,  A: target rest bone -> source rest bone
// then back to local rotations. Unmapped joints keep their rest rotation. The root moves by
// the source hips' displacement scaled by the ratio of hip heights.
#pragma once

#include "kine/motion_clip.h"
#include "kine/roles.h"
#include "kine/skeleton.h"

namespace kine {

struct RetargetReport {
  float root_scale = 1.0f;  // target hip height / source hip height
  int mapped_joints = 0;
};

// Throws std::invalid_argument when either skeleton lacks the body roles (requireBodyRoles).
MotionClip retargetClip(const Skeleton& source, const RoleMap& source_roles, const MotionClip& clip, const Skeleton& target,
                        const RoleMap& target_roles, RetargetReport* report = nullptr);

}  // namespace kine
