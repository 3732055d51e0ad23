#include "kine/rig/biped_names.h"

#include <stdexcept>

namespace kine {

namespace {
constexpr Side kL = Side::kLeft, kR = Side::kRight, kC = Side::kCenter;
const BipedPart kParts[] = {
    {"Pelvis", "Hips", "#pelvis", 0, {Role::kHips, kC, 0}},
    {"Spine", "Chest", "#spine", 1, {Role::kSpine, kC, 0}},
    {"Spine1", "Chest2", "#spine", 2, {Role::kSpine, kC, 1}},
    {"Spine2", "Chest3", "#spine", 3, {Role::kSpine, kC, 2}},
    {"Spine3", "Chest4", "#spine", 4, {Role::kSpine, kC, 3}},
    {"Neck", "Neck", "#neck", 1, {Role::kNeck, kC, 0}},
    {"Neck1", "Neck2", "#neck", 2, {Role::kNeck, kC, 1}},
    {"Neck2", "Neck3", "#neck", 3, {Role::kNeck, kC, 2}},
    {"Neck3", "Neck4", "#neck", 4, {Role::kNeck, kC, 3}},
    {"Head", "Head", "#head", 0, {Role::kHead, kC, 0}},
    {"L Clavicle", "LeftCollar", "#larm", 1, {Role::kClavicle, kL, 0}},
    {"L UpperArm", "LeftShoulder", "#larm", 2, {Role::kUpperArm, kL, 0}},
    {"L Forearm", "LeftElbow", "#larm", 3, {Role::kForearm, kL, 0}},
    {"L Hand", "LeftWrist", "#larm", 4, {Role::kHand, kL, 0}},
    {"R Clavicle", "RightCollar", "#rarm", 1, {Role::kClavicle, kR, 0}},
    {"R UpperArm", "RightShoulder", "#rarm", 2, {Role::kUpperArm, kR, 0}},
    {"R Forearm", "RightElbow", "#rarm", 3, {Role::kForearm, kR, 0}},
    {"R Hand", "RightWrist", "#rarm", 4, {Role::kHand, kR, 0}},
    {"L Thigh", "LeftHip", "#lleg", 1, {Role::kThigh, kL, 0}},
    {"L Calf", "LeftKnee", "#lleg", 2, {Role::kCalf, kL, 0}},
    {"L Foot", "LeftAnkle", "#lleg", 3, {Role::kFoot, kL, 0}},
    {"L Toe0", "LeftToe", "", 0, {Role::kToe, kL, 0}},
    {"R Thigh", "RightHip", "#rleg", 1, {Role::kThigh, kR, 0}},
    {"R Calf", "RightKnee", "#rleg", 2, {Role::kCalf, kR, 0}},
    {"R Foot", "RightAnkle", "#rleg", 3, {Role::kFoot, kR, 0}},
    {"R Toe0", "RightToe", "", 0, {Role::kToe, kR, 0}},
};
}  // namespace

std::span<const BipedPart> bipedParts() { return kParts; }

const BipedPart* findBipedPart(std::string_view part) {
  for (const BipedPart& p : kParts) {
    if (p.part == part) return &p;
  }
  return nullptr;
}

const BipedPart* bipedPartFor(const RoleKey& role) {
  for (const BipedPart& p : kParts) {
    if (p.role == role) return &p;
  }
  return nullptr;
}

std::string bipedJointName(const std::string& root, const BipedPart& part) { return root + " " + std::string(part.part); }

namespace {
// The Biped's chain of three roles on one side, by the vocabulary's names.
TwoBoneChain namedChain(const Skeleton& s, const std::string& root, Side side, Role a, Role b, Role c) {
  std::string names[3];
  int joints[3];
  const Role roles[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    names[k] = bipedJointName(root, *bipedPartFor({roles[k], side, 0}));
    joints[k] = s.find(names[k]);
  }
  const TwoBoneChain chain{joints[0], joints[1], joints[2]};
  if (chain.upper < 0 || chain.middle < 0 || chain.end < 0) {
    throw std::invalid_argument("two-bone chain: expected joints '" + names[0] + "', '" + names[1] + "', '" + names[2] + "' in the skeleton");
  }
  validateChain(s, chain);
  return chain;
}
}  // namespace

TwoBoneChain armChain(const Skeleton& s, Side side, const std::string& root) {
  return namedChain(s, root, side, Role::kUpperArm, Role::kForearm, Role::kHand);
}

TwoBoneChain legChain(const Skeleton& s, Side side, const std::string& root) {
  return namedChain(s, root, side, Role::kThigh, Role::kCalf, Role::kFoot);
}

}  // namespace kine
