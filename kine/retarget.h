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

// A hand that must stay on a point of the world (the knob) over a range of frames.
struct HandContact {
  RoleSide side = RoleSide::kRight;
  int first_frame = 0, last_frame = 0;
  glm::vec3 point{0.0f};  // world, metres: where the source's hand joint is at first_frame
};

// Contacts kept by two-bone IK after the transfer: the hands listed, and (if `feet`) the
// source's stance feet, found where a foot stays still near the floor; each stance foot of the
// target is held where it lands. IK is blended in and out over `blend_frames` outside each
// contact, so the motion stays smooth.
struct ContactOptions {
  bool feet = true;
  std::vector<HandContact> hands;
  int blend_frames = 4;
  float still_m = 0.002f;  // a foot moving less than this between frames is still
};

struct RetargetReport {
  float root_scale = 1.0f;  // target hip height / source hip height
  int mapped_joints = 0;
  int stances = 0;                 // foot contacts held
  float max_foot_slide_m = 0.0f;   // largest drift of a held foot within its stance
  float max_hand_error_m = 0.0f;   // largest distance of a held hand from its point
};

// Throws std::invalid_argument when either skeleton lacks the body roles (requireBodyRoles).
MotionClip retargetClip(const Skeleton& source, const RoleMap& source_roles, const MotionClip& clip, const Skeleton& target,
                        const RoleMap& target_roles, RetargetReport* report = nullptr, const ContactOptions* contacts = nullptr);

}  // namespace kine
