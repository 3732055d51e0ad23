#include "kine/biped.h"


#include "kine/fk.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kine {

namespace {

// Builds joints from rest world positions (identity rest rotations make every joint frame
// parallel to the world, so offsets are plain differences and boxes are axis aligned).
class Builder {
 public:
  int add(std::string name, int parent, glm::vec3 position, std::vector<RawDof> dofs = {}) {
    RawJoint j;
    j.name = std::move(name);
    j.parent = parent;
    j.offset = parent < 0 ? position : position - positions_[parent];
    j.dofs = std::move(dofs);
    raw_.joints.push_back(std::move(j));
    positions_.push_back(position);
    return static_cast<int>(raw_.joints.size()) - 1;
  }
  // A body box given by its world-space bounds at rest.
  void box(int joint, glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 a = glm::min(lo, hi), b = glm::max(lo, hi);
    Obb obb;
    obb.center = 0.5f * (a + b) - positions_[joint];
    obb.half_extents = 0.5f * (b - a);
    raw_.joints[joint].box = obb;
  }
  const glm::vec3& position(int joint) const { return positions_[joint]; }
  RawSkeleton take() { return std::move(raw_); }

 private:
  RawSkeleton raw_;
  std::vector<glm::vec3> positions_;
};

RawDof dof(const char* name, glm::vec3 axis, float lo, float hi) { return RawDof{name, axis, lo, hi}; }

void checkRange(const char* option, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw std::invalid_argument(std::string(option) + ": expected " + std::to_string(lo) + " to " +
                                std::to_string(hi) + ", got " + std::to_string(value));
  }
}

}  // namespace

void validate(const BipedOptions& o) {
  if (!(o.height > 0.0f && o.height <= 3.0f)) {
    throw std::invalid_argument("height: expected metres in (0, 3], got " + std::to_string(o.height));
  }
  checkRange("spine_links", o.spine_links, 1, 4);
  checkRange("neck_links", o.neck_links, 1, 4);
  checkRange("fingers", o.fingers, 0, 5);
  checkRange("finger_links", o.finger_links, 1, 3);
  checkRange("toes", o.toes, 0, 5);
  checkRange("toe_links", o.toe_links, 1, 3);
  const BipedProportions& p = o.proportions;
  const std::pair<const char*, float> ratios[] = {{"shoulder_height", p.shoulder_height}, {"chin_height", p.chin_height},
                                                  {"hip_height", p.hip_height},           {"knee_height", p.knee_height},
                                                  {"ankle_height", p.ankle_height},       {"upper_arm", p.upper_arm},
                                                  {"forearm", p.forearm},                 {"hand", p.hand},
                                                  {"shoulder_width", p.shoulder_width},   {"hip_width", p.hip_width},
                                                  {"foot_length", p.foot_length}};
  for (const auto& [name, v] : ratios) {
    if (!(v > 0.0f && v < 1.0f)) {
      throw std::invalid_argument(std::string("proportions.") + name + ": expected a fraction of the height in (0, 1), got " +
                                  std::to_string(v));
    }
  }
  if (!(p.ankle_height < p.knee_height && p.knee_height < p.hip_height && p.hip_height < p.shoulder_height &&
        p.shoulder_height < p.chin_height)) {
    throw std::invalid_argument("proportions: expected ankle < knee < hip < shoulder < chin heights");
  }
  if (o.root_name.empty() || o.root_name.find_first_of(" \t\n") != std::string::npos) {
    throw std::invalid_argument("root_name: expected a non-empty name without spaces (Bip01, Bip001), got '" +
                                o.root_name + "'");
  }
}

namespace {
// One arm (side 0 left, +X; 1 right, -X) under the last spine link: clavicle, upper arm,
// forearm, hand and fingers. Palms face down (-Y) in the T-pose, thumbs forward (+Z).
void addArm(Builder& b, const BipedOptions& o, int side, int lastSpine) {
  const float H = o.height;
  const BipedProportions& P = o.proportions;
  const std::string& root = o.root_name;
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const float shoulderY = P.shoulder_height * H;
  const float s = side == 0 ? 1.0f : -1.0f;
  const std::string prefix = root + (side == 0 ? " L " : " R ");
  const float clavX = 0.02f * H, shoulderX = 0.5f * P.shoulder_width * H;
  const float elbowX = shoulderX + P.upper_arm * H, wristX = elbowX + P.forearm * H;
  const int clavicle = b.add(prefix + "Clavicle", lastSpine, {s * clavX, shoulderY, 0},
                             {dof("elevation", s * Z, -10, 30), dof("protraction", -s * Y, -15, 25)});
  b.box(clavicle, {s * clavX, shoulderY - 0.015f * H, -0.015f * H}, {s * shoulderX, shoulderY + 0.015f * H, 0.015f * H});
  const int upper = b.add(prefix + "UpperArm", clavicle, {s * shoulderX, shoulderY, 0},
                          {dof("abduction", s * Z, -90, 90), dof("flexion", -s * Y, -90, 180),
                           dof("twist", s * X, -90, 90)});
  b.box(upper, {s * shoulderX, shoulderY - 0.025f * H, -0.025f * H}, {s * elbowX, shoulderY + 0.025f * H, 0.025f * H});
  const int fore = b.add(prefix + "Forearm", upper, {s * elbowX, shoulderY, 0}, {dof("flexion", -s * Y, 0, 150)});
  b.box(fore, {s * elbowX, shoulderY - 0.02f * H, -0.02f * H}, {s * wristX, shoulderY + 0.02f * H, 0.02f * H});
  const int hand = b.add(prefix + "Hand", fore, {s * wristX, shoulderY, 0},
                         {dof("flexion", -s * Z, -70, 80), dof("deviation", -s * Y, -30, 20),
                          dof("twist", s * X, -80, 80)});
  const float palm = 0.05f * H, handWidth = 0.055f * H, handTip = wristX + P.hand * H;
  b.box(hand, {s * wristX, shoulderY - 0.01f * H, -0.5f * handWidth},
        {s * (o.fingers > 0 ? wristX + palm : handTip), shoulderY + 0.01f * H, 0.5f * handWidth});
  for (int f = 0; f < o.fingers; ++f) {
    // The thumb (Finger0) sits forward and nearer the wrist once there are other fingers.
    const bool thumb = f == 0 && o.fingers > 1;
    const int others = thumb ? o.fingers - 1 : o.fingers;
    const int slot = thumb ? 0 : (o.fingers > 1 ? f - 1 : 0);
    const float z = thumb ? 0.5f * handWidth
                          : (others > 1 ? 0.5f * handWidth * (1.0f - 2.0f * static_cast<float>(slot) / static_cast<float>(others - 1)) * 0.8f : 0.0f);
    const float baseX = thumb ? wristX + 0.02f * H : wristX + palm;
    const float length = thumb ? 0.04f * H : handTip - baseX;
    const float width = thumb ? 0.018f * H : std::min(0.018f * H, handWidth / static_cast<float>(others));
    const float linkLength = length / static_cast<float>(o.finger_links);
    int p = hand;
    for (int k = 0; k < o.finger_links; ++k) {
      const float x = baseX + static_cast<float>(k) * linkLength;
      const std::string name = prefix + "Finger" + std::to_string(f) + (k == 0 ? "" : std::to_string(k));
      p = b.add(name, p, {s * x, shoulderY, z}, {dof("flexion", -s * Z, 0, 90)});
      b.box(p, {s * x, shoulderY - 0.0075f * H, z - 0.5f * width}, {s * (x + linkLength), shoulderY + 0.0075f * H, z + 0.5f * width});
    }
    b.add(prefix + "Finger" + std::to_string(f) + "Nub", p, {s * (baseX + length), shoulderY, z});
  }
}

// One leg (side 0 left, 1 right) hanging under the pelvis at its hip joint: thigh, calf, foot, toes.
void addLeg(Builder& b, const BipedOptions& o, int side, int pelvis) {
  const float H = o.height;
  const BipedProportions& P = o.proportions;
  const std::string& root = o.root_name;
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const float hipY = P.hip_height * H;
  const float s = side == 0 ? 1.0f : -1.0f;
  const std::string prefix = root + (side == 0 ? " L " : " R ");
  const float x = s * 0.5f * P.hip_width * H;
  const float kneeY = P.knee_height * H, ankleY = P.ankle_height * H;
  const int thigh = b.add(prefix + "Thigh", pelvis, {x, hipY, 0},
                          {dof("flexion", -X, -30, 120), dof("abduction", s * Z, -30, 45),
                           dof("internal_rotation", -s * Y, -45, 45)});
  b.box(thigh, {x - 0.045f * H, kneeY, -0.045f * H}, {x + 0.045f * H, hipY, 0.045f * H});
  const int calf = b.add(prefix + "Calf", thigh, {x, kneeY, 0}, {dof("flexion", X, 0, 150)});
  b.box(calf, {x - 0.03f * H, ankleY, -0.03f * H}, {x + 0.03f * H, kneeY, 0.03f * H});
  const int foot = b.add(prefix + "Foot", calf, {x, ankleY, 0},
                         {dof("dorsiflexion", -X, -50, 20), dof("inversion", -s * Z, -20, 30)});
  const float heelZ = -0.23f * P.foot_length * H, ballZ = 0.56f * P.foot_length * H, tipZ = 0.77f * P.foot_length * H;
  const float footWidth = 0.055f * H, toeY = 0.01f * H;
  b.box(foot, {x - 0.5f * footWidth, 0, heelZ}, {x + 0.5f * footWidth, ankleY + 0.01f * H, o.toes > 0 ? ballZ : tipZ});
  for (int t = 0; t < o.toes; ++t) {
    const float width = footWidth / static_cast<float>(o.toes);
    // Toe0 is the big toe, on the inside of the foot.
    const float tx = x - s * (0.5f * footWidth - (static_cast<float>(t) + 0.5f) * width);
    const float linkLength = (tipZ - ballZ) / static_cast<float>(o.toe_links);
    int p = foot;
    for (int k = 0; k < o.toe_links; ++k) {
      const float z = ballZ + static_cast<float>(k) * linkLength;
      const std::string name = prefix + "Toe" + std::to_string(t) + (k == 0 ? "" : std::to_string(k));
      p = b.add(name, p, {tx, toeY, z}, {dof("flexion", X, -60, 40)});
      b.box(p, {tx - 0.5f * width, 0, z}, {tx + 0.5f * width, 2 * toeY, z + linkLength});
    }
    b.add(prefix + "Toe" + std::to_string(t) + "Nub", p, {tx, toeY, tipZ});
  }
}
}  // namespace

RawSkeleton bipedDescription(const BipedOptions& o) {
  validate(o);
  const float H = o.height;
  const BipedProportions& P = o.proportions;
  const std::string& root = o.root_name;
  Builder b;
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

  // Trunk. Widths and depths are body-box sizes (fractions of H) chosen from the same
  // tables: chest breadth ~0.17 H, trunk depth ~0.11 H, head breadth ~0.09 H.
  const float hipY = P.hip_height * H;
  const int bip = b.add(root, -1, {0, hipY, 0},
                        {dof("yaw", Y, -180, 180), dof("pitch", X, -180, 180), dof("roll", Z, -180, 180)});
  const int pelvis = b.add(root + " Pelvis", bip, {0, hipY, 0},
                           {dof("tilt", X, -30, 30), dof("obliquity", -Z, -20, 20), dof("rotation", Y, -30, 30)});
  b.box(pelvis, {-0.5f * 0.20f * H, hipY - 0.04f * H, -0.055f * H}, {0.5f * 0.20f * H, hipY + 0.03f * H, 0.055f * H});

  const float spineBase = hipY + 0.03f * H;
  const float shoulderY = P.shoulder_height * H;
  const float spineLink = (shoulderY - spineBase) / static_cast<float>(o.spine_links);
  int parent = pelvis;
  const float ns = static_cast<float>(o.spine_links);
  for (int i = 0; i < o.spine_links; ++i) {
    const float y = spineBase + static_cast<float>(i) * spineLink;
    const std::string name = root + " Spine" + (i == 0 ? "" : std::to_string(i));
    parent = b.add(name, parent, {0, y, 0},
                   {dof("flexion", X, -30 / ns, 45 / ns), dof("lateral_bend", -Z, -30 / ns, 30 / ns),
                    dof("twist", Y, -40 / ns, 40 / ns)});
    b.box(parent, {-0.085f * H, y, -0.055f * H}, {0.085f * H, y + spineLink, 0.055f * H});
  }
  const int lastSpine = parent;

  const float chinY = P.chin_height * H;
  const float neckLink = (chinY - shoulderY) / static_cast<float>(o.neck_links);
  const float nn = static_cast<float>(o.neck_links);
  for (int i = 0; i < o.neck_links; ++i) {
    const float y = shoulderY + static_cast<float>(i) * neckLink;
    const std::string name = root + " Neck" + (i == 0 ? "" : std::to_string(i));
    parent = b.add(name, parent, {0, y, 0},
                   {dof("flexion", X, -40 / nn, 60 / nn), dof("lateral_bend", -Z, -40 / nn, 40 / nn),
                    dof("twist", Y, -70 / nn, 70 / nn)});
    b.box(parent, {-0.03f * H, y, -0.03f * H}, {0.03f * H, y + neckLink, 0.03f * H});
  }
  const int head = b.add(root + " Head", parent, {0, chinY, 0},
                         {dof("flexion", X, -30, 40), dof("lateral_bend", -Z, -30, 30), dof("twist", Y, -60, 60)});
  b.box(head, {-0.045f * H, chinY, -0.055f * H}, {0.045f * H, H, 0.055f * H});
  b.add(root + " HeadNub", head, {0, H, 0});

  // Arms, left (+X) then right (-X); legs, left then right.
  for (int side = 0; side < 2; ++side) addArm(b, o, side, lastSpine);
  for (int side = 0; side < 2; ++side) addLeg(b, o, side, pelvis);
  return b.take();
}

Skeleton makeBiped(const BipedOptions& options) { return buildSkeleton(bipedDescription(options)); }

}  // namespace kine
