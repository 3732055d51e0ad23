// The 3ds Max Biped's vocabulary in one table: for each part (the name after the root, such as
// "L UpperArm"), its word in Character Studio's BVH files (LeftShoulder), the biped.getNode
// limb and link that find it in MAXScript (#larm, link 2), and its joint role. The BVH writer's
// cs profile, the MAXScript writer and the role tests read it; nothing else spells these names.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "kine/ik.h"
#include "kine/rig/roles.h"

namespace kine {

struct BipedPart {
  std::string_view part;      // "L UpperArm"
  std::string_view cs_word;   // "LeftShoulder"; empty when Character Studio has none
  std::string_view max_limb;  // "#larm"; empty when biped.getNode has no link for it
  int max_link = 0;           // 1-based link in the limb
  RoleKey role;
};

std::span<const BipedPart> bipedParts();
// The part with this name, or nullptr.
const BipedPart* findBipedPart(std::string_view part);
// The part with this role, or nullptr.
const BipedPart* bipedPartFor(const RoleKey& role);
// The full joint name of a part under a root: "Bip01" + " " + "L UpperArm".
std::string bipedJointName(const std::string& root_name, const BipedPart& part);

// The arm (UpperArm > Forearm > Hand) or leg (Thigh > Calf > Foot) of a Biped-named skeleton
// whose root is `root_name`. Throws std::invalid_argument if the joints are missing or not
// chained.
TwoBoneChain armChain(const Skeleton& skeleton, Side side, const std::string& root_name = "Bip01");
TwoBoneChain legChain(const Skeleton& skeleton, Side side, const std::string& root_name = "Bip01");

}  // namespace kine
