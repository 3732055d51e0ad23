// Retargeting a motion from one skeleton to another by joint roles. Each mapped target joint
// takes the source joint's world rotation relative to the source's rest, applied to the
// target's rest after aligning the two rests' bone directions (so T-pose, A-pose, arms-down
// and bones-along-X rigs all transfer without twisting):
//   W_trg(t) = W_src(t) * inv(W_src_rest) * A * W_trg_rest,  A: target rest bone -> source rest bone
// then back to local rotations. Unmapped joints keep their rest rotation. Root motion is the
// world translation of the source's hips role, whichever joint carries it (the root, or a
// child of a still root as in Bandai Namco's files), scaled by the ratio of leg lengths
// (measured along the bones, so any rest pose works) and put on the target joint that
// carries its own motion (the hips, or the root above them). When both rests stand upright and
// face different ways (each rig's facing is left x up, its left across the thighs and upper
// arms), the source's world is first turned about +Y through the origin to face the target's
// way: with D = W_src(t) * inv(W_src_rest) and Y that turn,
//   W_trg(t) = Y * D * inv(Y) * A * W_trg_rest,  A against the turned source's rest bones,
// and the root travel and the hand contacts' points are turned by Y too.
#pragma once

#include "kine/motion_clip.h"
#include "kine/rig/roles.h"
#include "kine/skeleton.h"

namespace kine {

// A hand that must stay on a point of the world (the knob) over a range of frames.
struct HandContact {
  Side side = Side::kRight;
  int first_frame = 0, last_frame = 0;
  glm::vec3 point{0.0f};  // the source's world, metres: where its hand joint is at first_frame (turned with the source)
};

// Contacts kept by two-bone IK after the transfer: the hands listed, and (if `feet`) the
// source's stance feet, found where a foot stays near the floor and nearly still as the clip
// plays it (its height and its speed: captured feet skate a few centimetres over a stance);
// each stance foot of the target is held at one point, where the transfer puts it in the
// middle of the stance, so that it does not skate at all. Outside each contact the correction
// IK made at its nearer end fades out over `blend_frames`, so the motion stays smooth and a
// contact the transfer already keeps (the proportions scaled alike) changes no frame.
struct ContactOptions {
  bool feet = true;
  std::vector<HandContact> hands;
  int blend_frames = 4;
  // A foot slower than this many of the source's leg lengths a second is still: 0.15, 13.5 cm/s
  // for a 0.9 m leg (a foot skating 4 cm over a 0.6 s stance moves at 6.7 cm/s; a swinging foot
  // leaves the floor at over 0.5 m/s).
  float still_legs_per_s = 0.15f;
};

// One contact held after the transfer, and how well.
struct ContactResult {
  bool foot = false;  // a stance foot; else a hand on its point
  Side side = Side::kRight;
  int first_frame = 0, last_frame = 0;
  glm::vec3 point{0.0f};  // where it is held, target world, metres
  float max_error_m = 0.0f;  // largest distance of the end joint from the point within the contact
};

struct RetargetReport {
  float root_scale = 1.0f;  // target leg length / source leg length
  int mapped_joints = 0;
  int motion_joint = 0;            // the target joint that carries the root motion
  float turn_radians = 0.0f;       // the source's world turned by this about +Y, through the origin, to the target's facing
  int stances = 0;                 // foot contacts held
  float max_foot_slide_m = 0.0f;   // largest drift of a held foot within its stance
  float max_hand_error_m = 0.0f;   // largest distance of a held hand from its point
  std::vector<ContactResult> contacts;
};

struct RetargetOptions {
  // The target joint that carries the root motion; -1: rootMotionJoint(target, roles, nullptr).
  int motion_joint = -1;
  const ContactOptions* contacts = nullptr;  // none: no IK after the transfer
};

// Where a rig carries its root motion: the hips when they are the root, or when they have a
// translation track in the rig's own motion `own` (Bandai Namco: a still `joint_Root` above
// walking `Hips`); otherwise the root (a Biped's Bip01 above its pelvis).
int rootMotionJoint(const Skeleton& skeleton, const RoleMap& roles, const MotionClip* own);

// Sum of the rest bone lengths hip -> knee -> ankle, averaged over both legs (metres).
float legLength(const Skeleton& skeleton, const RoleMap& roles);

// Throws std::invalid_argument when either skeleton lacks the body roles (requireBodyRoles), or
// the clip is not a clip of `source`.
MotionClip retargetClip(const Skeleton& source, const RoleMap& source_roles, const MotionClip& clip, const Skeleton& target,
                        const RoleMap& target_roles, const RetargetOptions& options = {}, RetargetReport* report = nullptr);

}  // namespace kine
