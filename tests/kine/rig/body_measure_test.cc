// kine/rig/body_measure: a rig measured along its bones gives the same body whatever its rest
// pose. The oracle is the distance between the joints' rest world positions.
#include "kine/rig/body_measure.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kine/biped.h"
#include "kine/fk.h"
#include "kine/rig/roles.h"

namespace kine {
namespace {

float restDistance(const Skeleton& s, const std::string& a, const std::string& b) {
  const Pose rest(s);
  return glm::distance(rest.world[s.find(a)].translation, rest.world[s.find(b)].translation);
}

// The Biped of `height` with its root turned 90 degrees about +X: lying on its back along +Z.
Skeleton lyingBiped(float height) {
  BipedOptions o;
  o.height = height;
  RawSkeleton raw = bipedDescription(o);
  raw.joints[0].rest_rotation = glm::angleAxis(std::numbers::pi_v<float> / 2.0f, glm::vec3(1.0f, 0.0f, 0.0f));
  return buildSkeleton(raw);
}

TEST(BodyMeasure, SegmentsAreTheDistancesBetweenTheirJoints) {
  BipedOptions o;
  o.height = 1.62f;
  const Skeleton s = makeBiped(o);
  const BodyMeasure m = measureBody(s, mapRoles(s));
  EXPECT_TRUE(m.upright);
  const float thigh = 0.5f * (restDistance(s, "Bip01 L Thigh", "Bip01 L Calf") + restDistance(s, "Bip01 R Thigh", "Bip01 R Calf"));
  const float shin = 0.5f * (restDistance(s, "Bip01 L Calf", "Bip01 L Foot") + restDistance(s, "Bip01 R Calf", "Bip01 R Foot"));
  EXPECT_NEAR(m.thigh, thigh, 1e-5f);
  EXPECT_NEAR(m.shin, shin, 1e-5f);
  EXPECT_NEAR(m.upper_arm, restDistance(s, "Bip01 R UpperArm", "Bip01 R Forearm"), 1e-5f);
  EXPECT_NEAR(m.forearm, restDistance(s, "Bip01 R Forearm", "Bip01 R Hand"), 1e-5f);
  EXPECT_NEAR(m.shoulder_width, restDistance(s, "Bip01 L UpperArm", "Bip01 R UpperArm"), 1e-5f);
  EXPECT_NEAR(m.hip_width, restDistance(s, "Bip01 L Thigh", "Bip01 R Thigh"), 1e-5f);
  // Upright, the height is the rest pose's, lowest joint to highest: the toes stand 1% of the
  // height above the floor, the head's nub at the top of the head.
  const Pose rest(s);
  float lo = 1e9f, hi = -1e9f;
  for (const Transform& t : rest.world) {
    lo = std::min(lo, t.translation.y);
    hi = std::max(hi, t.translation.y);
  }
  EXPECT_NEAR(m.ground, lo, 1e-6f);
  EXPECT_NEAR(m.height, hi - lo, 1e-4f);
}

TEST(BodyMeasure, ALyingRigHasTheSameBonesAndAboutTheSameHeight) {
  BipedOptions o;
  o.height = 1.80f;
  const Skeleton up = makeBiped(o);
  const Skeleton lying = lyingBiped(1.80f);
  const BodyMeasure a = measureBody(up, mapRoles(up));
  const BodyMeasure b = measureBody(lying, mapRoles(lying));
  EXPECT_TRUE(a.upright);
  EXPECT_FALSE(b.upright);
  for (auto [x, y] : {std::pair{a.thigh, b.thigh}, {a.shin, b.shin}, {a.upper_arm, b.upper_arm}, {a.forearm, b.forearm},
                      {a.trunk, b.trunk}, {a.hips_to_head, b.hips_to_head}}) {
    EXPECT_NEAR(x, y, 1e-5f);
  }
  // Not upright, the height is the one the bones imply, as documented: ankle (0.039 H) + shin +
  // thigh + hips to the head joint (0.90 H). The Biped's own head joint stands a little lower
  // than the standard's, so this is within 4% of its height.
  EXPECT_NEAR(b.height, (b.thigh + b.shin + b.hips_to_head) / (0.90f - 0.039f), 1e-4f);
  EXPECT_NEAR(b.height, 1.80f, 0.04f * 1.80f);
}

TEST(BodyMeasure, ExtentsAndTheZUpRest) {
  BipedOptions o;
  o.height = 1.70f;
  const Skeleton up = makeBiped(o);
  const glm::vec3 e = restExtent(up);
  EXPECT_GT(e.y, e.z);  // standing: taller than deep (the T-pose's arm span is its widest)
  EXPECT_FALSE(restStandsAlongZ(up));
  const Skeleton lying = lyingBiped(1.70f);
  const glm::vec3 f = restExtent(lying);
  // Turned about X: the Y and Z extents swap, X stays.
  EXPECT_NEAR(f.z, e.y, 1e-4f);
  EXPECT_NEAR(f.y, e.z, 1e-4f);
  EXPECT_NEAR(f.x, e.x, 1e-4f);
  EXPECT_TRUE(restStandsAlongZ(lying));
  // rigSize: the standing height from the legs, whatever the rest.
  EXPECT_NEAR(rigSize(lying), rigSize(up), 0.03f * 1.70f);
}

TEST(BodyMeasure, ABipedMeasuredGivesItsProportionsBack) {
  BipedOptions o;
  o.height = 1.6f;
  o.proportions.upper_arm = 0.2f;
  o.proportions.hip_height = 0.56f;
  const Skeleton s = makeBiped(o);
  const BipedProportions standard;
  // Measuring a Biped gives its proportions back, up to the toes standing 1% of the height
  // above the floor (the rig's lowest joint is all a measurement can see).
  const BipedOptions m = bipedLike(s, mapRoles(s));
  EXPECT_NEAR(m.height, 0.99f * 1.6f, 1e-3f);
  EXPECT_NEAR(m.proportions.upper_arm * m.height, 0.2f * 1.6f, 1e-4f);
  EXPECT_NEAR(m.proportions.forearm * m.height, standard.forearm * 1.6f, 1e-4f);
  EXPECT_NEAR(m.proportions.hip_height * m.height, (0.56f - 0.01f) * 1.6f, 1e-4f);
  EXPECT_NEAR(m.proportions.shoulder_width * m.height, standard.shoulder_width * 1.6f, 1e-4f);
}

TEST(BodyMeasure, ARigWithoutLegsIsSizedByItsExtent) {
  RawSkeleton raw;
  raw.joints.push_back({"a", -1, glm::vec3(0.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  raw.joints.push_back({"b", 0, glm::vec3(0.0f, 0.0f, 3.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  const Skeleton s = buildSkeleton(raw);
  EXPECT_NEAR(rigSize(s), 3.0f, 1e-6f);
  RawSkeleton point;
  point.joints.push_back({"a", -1, glm::vec3(0.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  EXPECT_EQ(rigSize(buildSkeleton(point)), 0.0f);
}

}  // namespace
}  // namespace kine
