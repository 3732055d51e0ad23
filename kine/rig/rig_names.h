// Joint vocabularies of other rig families, by role, for renaming a rig so that another tool
// recognises it (kine convert --names). Today: Mixamo's ("mixamorig:LeftArm"), the names its
// auto-rigger gives every character and that Blender, Unity and Unreal retargeting presets
// expect. The Biped and Character Studio words live in kine/rig/biped_names.h.
#pragma once

#include <string>

#include "kine/rig/roles.h"

namespace kine {

// Mixamo's name for a role, namespace included: hips "mixamorig:Hips"; spine links 0, 1, 2
// "mixamorig:Spine", "Spine1", "Spine2" (and a 4th, not in Mixamo's rig, "Spine3"); neck
// "mixamorig:Neck" (then "Neck1", ...); "Head"; clavicle "LeftShoulder"; upper arm "LeftArm";
// forearm "LeftForeArm"; hand "LeftHand"; thigh "LeftUpLeg"; calf "LeftLeg"; foot "LeftFoot";
// toe "LeftToeBase" (Right... likewise). "" for a role without a side where one is needed.
std::string mixamoJointName(const RoleKey& role);

}  // namespace kine
