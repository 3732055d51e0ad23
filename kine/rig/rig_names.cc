#include "kine/rig/rig_names.h"

namespace kine {

std::string mixamoJointName(const RoleKey& key) {
  const std::string ns = "mixamorig:";
  auto numbered = [&](const char* word) { return ns + word + (key.index > 0 ? std::to_string(key.index) : std::string()); };
  switch (key.role) {
    case Role::kHips: return ns + "Hips";
    case Role::kSpine: return numbered("Spine");
    case Role::kNeck: return numbered("Neck");
    case Role::kHead: return ns + "Head";
    default: break;
  }
  if (key.side == Side::kCenter) return "";
  const std::string side = key.side == Side::kLeft ? "Left" : "Right";
  switch (key.role) {
    case Role::kClavicle: return ns + side + "Shoulder";
    case Role::kUpperArm: return ns + side + "Arm";
    case Role::kForearm: return ns + side + "ForeArm";
    case Role::kHand: return ns + side + "Hand";
    case Role::kThigh: return ns + side + "UpLeg";
    case Role::kCalf: return ns + side + "Leg";
    case Role::kFoot: return ns + side + "Foot";
    case Role::kToe: return ns + side + "ToeBase";
    default: return "";
  }
}

}  // namespace kine
