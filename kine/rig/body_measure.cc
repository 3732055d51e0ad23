#include "kine/rig/body_measure.h"

#include <algorithm>
#include <stdexcept>

#include "kine/biped.h"
#include "kine/fk.h"

namespace kine {

namespace {
// Along the bones from joint a to joint b through their common ancestor.
float pathLength(const Skeleton& s, int a, int b) {
  std::vector<int> up;
  for (int p = a; p >= 0; p = s.parent(p)) up.push_back(p);
  float fromB = 0;
  int meet = b;
  while (meet >= 0 && std::find(up.begin(), up.end(), meet) == up.end()) {
    fromB += glm::length(s.restOffset(meet));
    meet = s.parent(meet);
  }
  float fromA = 0;
  for (int p = a; p >= 0 && p != meet; p = s.parent(p)) fromA += glm::length(s.restOffset(p));
  return fromA + fromB;
}
}  // namespace

BodyMeasure measureBody(const Skeleton& s, const RoleMap& roles) {
  requireBodyRoles(s, roles);
  const Pose rest(s);
  auto at = [&](int j) { return rest.world[j].translation; };
  auto joint = [&](Role r, Side side) { return roles.joint(r, side); };
  auto bone = [&](Role a, Role b) {
    float sum = 0;
    for (const Side side : {Side::kLeft, Side::kRight}) sum += glm::distance(at(joint(a, side)), at(joint(b, side)));
    return 0.5f * sum;
  };
  BodyMeasure m;
  m.thigh = bone(Role::kThigh, Role::kCalf);
  m.shin = bone(Role::kCalf, Role::kFoot);
  m.upper_arm = bone(Role::kUpperArm, Role::kForearm);
  m.forearm = bone(Role::kForearm, Role::kHand);
  // The hand: to the tip of its first chain of children when the rig has fingers.
  float hand = 0;
  int hands = 0;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const int h = joint(Role::kHand, side);
    int tip = h;
    while (!s.children(tip).empty()) tip = s.children(tip).front();
    if (tip != h) {
      hand += glm::distance(at(h), at(tip));
      ++hands;
    }
  }
  m.hand = hands > 0 ? hand / static_cast<float>(hands) : 0.0f;
  m.shoulder_width = glm::distance(at(joint(Role::kUpperArm, Side::kLeft)), at(joint(Role::kUpperArm, Side::kRight)));
  m.hip_width = glm::distance(at(joint(Role::kThigh, Side::kLeft)), at(joint(Role::kThigh, Side::kRight)));
  // Trunk: the bone path from the hips up to the joint above both upper arms (the chest).
  const int hips = roles.joint(Role::kHips);
  const int armL = joint(Role::kUpperArm, Side::kLeft), armR = joint(Role::kUpperArm, Side::kRight);
  std::vector<int> aboveL;
  for (int p = armL; p >= 0; p = s.parent(p)) aboveL.push_back(p);
  int chest = -1;
  for (int p = armR; p >= 0 && chest < 0; p = s.parent(p)) {
    if (std::find(aboveL.begin(), aboveL.end(), p) != aboveL.end()) chest = p;
  }
  float trunk = 0;
  bool hipsBelowChest = false;
  for (int p = chest; p >= 0; p = s.parent(p)) {
    if (p == hips) {
      hipsBelowChest = true;
      break;
    }
    trunk += glm::length(s.restOffset(p));
  }
  if (!hipsBelowChest || chest < 0) trunk = glm::distance(at(hips), 0.5f * (at(armL) + at(armR)));
  m.trunk = std::max(trunk, 0.0f);
  const int head = roles.joint(Role::kHead);
  bool headAboveHips = false;
  float toHead = 0;
  for (int p = head; p >= 0; p = s.parent(p)) {
    if (p == hips) {
      headAboveHips = true;
      break;
    }
    toHead += glm::length(s.restOffset(p));
  }
  m.hips_to_head = head >= 0 && headAboveHips ? toHead : 0.0f;
  // Upright or not.
  auto down = [&](Side side) {
    const glm::vec3 d = at(joint(Role::kFoot, side)) - at(joint(Role::kThigh, side));
    return glm::length(d) > 1e-9f && glm::normalize(d).y < -0.95f;
  };
  const glm::vec3 up = at(joint(Role::kUpperArm, Side::kLeft)) + at(joint(Role::kUpperArm, Side::kRight)) - 2.0f * at(hips);
  m.upright = down(Side::kLeft) && down(Side::kRight) && glm::length(up) > 1e-9f && glm::normalize(up).y > 0.95f;
  if (m.upright) {
    float top = rest.world[0].translation.y, ground = top;
    for (const Transform& t : rest.world) {
      top = std::max(top, t.translation.y);
      ground = std::min(ground, t.translation.y);
    }
    m.ground = ground;
    m.height = top - ground;
    // A head joint with nothing above it is the skull's pivot, not the top of the head.
    if (head >= 0 && at(head).y >= top - 1e-6f * m.height) m.height = (top - ground) / anthropometry::kHeadJointHeight;
    return m;
  }
  // Not standing: widths along the bones between the sides (the rest may fold them together).
  m.shoulder_width = pathLength(s, armL, armR);
  m.hip_width = pathLength(s, joint(Role::kThigh, Side::kLeft), joint(Role::kThigh, Side::kRight));
  m.height = m.hips_to_head > 0 ? (m.thigh + m.shin + m.hips_to_head) / (anthropometry::kHeadJointHeight - anthropometry::kAnkleHeight)
                                : (m.thigh + m.shin) / (anthropometry::kHipHeight - anthropometry::kAnkleHeight);
  return m;
}

float rigSize(const Skeleton& s) {
  const RoleMap roles = mapRoles(s);
  try {
    const BodyMeasure m = measureBody(s, roles);
    if (m.height > 0) return m.height;
  } catch (const std::invalid_argument&) {
    // Not a body we can read: the rest pose's extent below.
  }
  const glm::vec3 d = restExtent(s);
  return std::max(d.x, std::max(d.y, d.z));
}

glm::vec3 restExtent(const Skeleton& s) {
  const Pose rest(s);
  glm::vec3 lo = rest.world[0].translation, hi = lo;
  for (const Transform& t : rest.world) {
    lo = glm::min(lo, t.translation);
    hi = glm::max(hi, t.translation);
  }
  return hi - lo;
}

bool restStandsAlongZ(const Skeleton& s) {
  const glm::vec3 d = restExtent(s);
  return d.z > 1.5f * d.y;
}

namespace {
// The proportions of a measured rig, whatever its height (the caller rescales a rig that is
// not a human height before building a Biped from it).
void validateProportions(const BipedOptions& measured) {
  BipedOptions o = measured;
  o.height = 1.75f;
  validate(o);
}
}  // namespace

BipedOptions bipedLike(const Skeleton& rig, const RoleMap& roles) {
  const BodyMeasure m = measureBody(rig, roles);
  BipedOptions o;
  o.height = m.height;
  if (!(o.height > 0.05f) || !std::isfinite(o.height)) {
    throw std::invalid_argument("character: expected legs that make a rig taller than 5 cm, measured " + std::to_string(o.height) +
                                " m (thigh " + std::to_string(m.thigh) + " m, shin " + std::to_string(m.shin) + " m)");
  }
  const float H = o.height;
  BipedProportions& p = o.proportions;
  if (m.upright) {
    // Standing at rest: the landmark heights as they are, above the lowest joint.
    const Pose rest(rig);
    auto at = [&](Role r, Side side = Side::kCenter) { return rest.world[roles.joint(r, side)].translation; };
    auto both = [&](Role r) { return 0.5f * (at(r, Side::kLeft) + at(r, Side::kRight)); };
    p.shoulder_height = (both(Role::kUpperArm).y - m.ground) / H;
    p.hip_height = (both(Role::kThigh).y - m.ground) / H;
    p.knee_height = (both(Role::kCalf).y - m.ground) / H;
    p.ankle_height = std::max(0.01f, (both(Role::kFoot).y - m.ground) / H);
    p.chin_height = roles.joint(Role::kHead) >= 0 ? (at(Role::kHead).y - m.ground) / H : p.shoulder_height + 0.052f;
  } else {
    // Any other rest (lying, bones along X): heights stacked along the bones from the standard
    // ankle height.
    p.ankle_height = anthropometry::kAnkleHeight;
    p.knee_height = p.ankle_height + m.shin / H;
    p.hip_height = p.knee_height + m.thigh / H;
    p.shoulder_height = p.hip_height + m.trunk / H;
    p.chin_height = m.hips_to_head > 0 ? p.hip_height + m.hips_to_head / H : p.shoulder_height + 0.052f;
  }
  p.chin_height = std::max(p.chin_height, p.shoulder_height + 0.01f);
  // Lengths and widths along the bones, whatever the rest.
  p.upper_arm = m.upper_arm / H;
  p.forearm = m.forearm / H;
  p.shoulder_width = m.shoulder_width / H;
  p.hip_width = m.hip_width / H;
  if (m.hand > 0) p.hand = std::max(0.02f, m.hand / H);
  validateProportions(o);
  return o;
}

}  // namespace kine
