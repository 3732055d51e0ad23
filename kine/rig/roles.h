// Joint roles: what a joint is in the body (hips, spine chain, neck, head, clavicle, upper arm,
// forearm, hand, thigh, calf, foot, toe; left or right), recognised from the names of the
// common rig families: 3ds Max Biped (Bip01 L UpperArm, Bip001_L_Thigh), Character Studio /
// Biovision BVH (Hips, LeftHip, LeftCollar, LeftShoulder, LeftElbow), CMU mocap (LHipJoint,
// LeftUpLeg, LeftArm, LeftForeArm, lhumerus), Mixamo (mixamorig:LeftArm), Blender/Rigify
// (upper_arm.L, DEF-upper_arm.L, DEF-spine.006 the head), Unreal's mannequin (pelvis, thigh_l,
// upperarm_l, lowerarm_l), VRM/VRoid (J_Bip_L_UpperArm, J_Bip_C_Hips), Daz Genesis (lShldrBend,
// lForearmBend, lThighBend, lShin, abdomenLower), the b_ family (b_l_arm, b_l_wrist, b_l_upleg)
// and plain English.
// Retargeting maps joints by role, never by name.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kine/side.h"
#include "kine/skeleton.h"

namespace kine {

enum class Role { kHips, kSpine, kNeck, kHead, kClavicle, kUpperArm, kForearm, kHand, kThigh, kCalf, kFoot, kToe };

struct RoleKey {
  Role role = Role::kHips;
  Side side = Side::kCenter;
  int index = 0;  // position in the spine or neck chain, from the hips up

  bool operator==(const RoleKey&) const = default;
};

// "hips", "spine 2", "left upper arm", ... and back (throws std::invalid_argument).
std::string roleName(const RoleKey& key);
RoleKey parseRole(const std::string& name);

struct RoleMap {
  std::vector<std::optional<RoleKey>> role_of_joint;  // one per joint
  std::vector<bool> by_structure;                     // per joint: its role came from the chain's shape
  std::vector<bool> by_shape;                         // per joint: from the rest pose's shape, no name saying anything
  std::vector<int> left_over;                         // joints with no role
  // The joint with this role, or -1.
  int joint(const RoleKey& key) const;
  int joint(Role role, Side side = Side::kCenter, int index = 0) const { return joint({role, side, index}); }
  int chainLength(Role role) const;  // spine or neck links found
};

// Roles from the joint names (and the hierarchy, for the spine and neck chains and to tell
// Character Studio's LeftShoulder, an upper arm, from Mixamo's, a clavicle). `overrides` maps
// joint names to role names and wins over the names; throws std::invalid_argument naming
// override joints the skeleton does not have, or roles that are not roles.
// Where the names do not say it, the chain's shape does: below a found joint, the next role
// down the limb is its only child, or the child that parents the most joints (the forearm's
// child that parents the fingers is the hand; the calf's, the foot; the foot's, the toe; the
// last neck or spine link's, the head); a missing thigh is a found calf's parent, missing hips
// the joint where both thighs meet. Such roles are marked by_structure.
// When no name gives a limb (UUIDs, "joint17"), the rest pose's shape gives the whole body
// (+Y up; facing where the feet point, ankle to toe, so left is up x forward): the feet are the
// two lowest leaves, the hands the two leaves farthest out on each side, the hips and chest
// where their chains meet, the head on the highest leaf's chain (roles.cc says how each link
// is told). Those roles are marked by_structure and by_shape.
RoleMap mapRoles(const Skeleton& skeleton, const std::vector<std::pair<std::string, std::string>>& overrides = {});

// The roles a body action needs: hips, a spine, both arms (upper arm, forearm, hand) and both
// legs (thigh, calf, foot). Throws std::invalid_argument listing the missing roles and the
// joint names seen.
void requireBodyRoles(const Skeleton& skeleton, const RoleMap& roles);

}  // namespace kine
