// FK against analytic chains and against a naive product of 4x4 matrices in double.
#include "kine/fk.h"

#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/rotation.h"

namespace kine {
namespace {

constexpr float kQuarter = 1.5707963267948966f;

Skeleton straightChain() {
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, {0, 0, 0}, {1, 0, 0, 0}, {{"bend", {0, 0, 1}, -180, 180}}, std::nullopt});
  raw.joints.push_back({"mid", 0, {1, 0, 0}, {1, 0, 0, 0}, {{"bend", {0, 0, 1}, -180, 180}}, std::nullopt});
  raw.joints.push_back({"tip", 1, {1, 0, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  return buildSkeleton(raw);
}

void expectNear(const glm::vec3& a, const glm::vec3& b, float tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(ForwardKinematics, QuarterTurnsGiveExactPositions) {
  const Skeleton s = straightChain();
  Pose pose(s);
  expectNear(pose.world[2].translation, {2, 0, 0}, 1e-7f, "rest");
  const float a[2] = {kQuarter, 0};
  applyDofAngles(s, a, pose);
  forwardKinematics(s, pose);
  expectNear(pose.world[1].translation, {0, 1, 0}, 1e-6f, "root turned");
  expectNear(pose.world[2].translation, {0, 2, 0}, 1e-6f, "root turned");
  const float b[2] = {kQuarter, kQuarter};
  applyDofAngles(s, b, pose);
  pose.local_translations[0] = {5, 0, -1};
  forwardKinematics(s, pose);
  expectNear(pose.world[1].translation, {5, 1, -1}, 1e-6f, "both turned, moved");
  expectNear(pose.world[2].translation, {4, 1, -1}, 1e-6f, "both turned, moved");
  // The tip's frame has turned half a revolution.
  expectNear(pose.world[2].rotation * glm::vec3(1, 0, 0), {-1, 0, 0}, 1e-6f, "tip axis");
}

TEST(ForwardKinematics, RestPoseIsTheTPose) {
  const Skeleton s = makeBiped();
  const Pose pose(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    const glm::quat& q = pose.world[j].rotation;
    EXPECT_NEAR(std::fabs(q.w), 1.0f, 1e-7f) << s.name(j);
  }
}

// The reference: for each joint, multiply 4x4 matrices from the root down, in double.
glm::dmat4 naiveWorld(const Skeleton& s, const Pose& pose, int joint) {
  std::vector<int> chain;
  for (int j = joint; j >= 0; j = s.parent(j)) chain.insert(chain.begin(), j);
  glm::dmat4 m(1.0);
  for (int j : chain) {
    const glm::dvec3 offset = j == 0 ? glm::dvec3(pose.local_translations[0]) : glm::dvec3(s.restOffset(j));
    const glm::quat& q = pose.local_rotations[j];
    m = m * glm::translate(glm::dmat4(1.0), offset) * glm::dmat4(glm::mat4_cast(q));
  }
  return m;
}

TEST(ForwardKinematics, RandomBipedPosesMatchNaiveMatrixProducts) {
  const std::uint64_t seed = 42;
  std::mt19937_64 rng(seed);
  for (const float height : {1.75f, 0.9f, 2.4f}) {
    BipedOptions o;
    o.height = height;
    o.fingers = 5;
    o.spine_links = 4;
    const Skeleton s = makeBiped(o);
    Pose pose(s);
    std::vector<float> angles(s.dofCount());
    for (int trial = 0; trial < 50; ++trial) {
      for (int j = 0; j < s.jointCount(); ++j) {
        for (std::size_t k = 0; k < s.dofs(j).size(); ++k) {
          const Dof& d = s.dofs(j)[k];
          angles[s.firstDof(j) + k] = std::uniform_real_distribution<float>(d.min_radians, d.max_radians)(rng);
        }
      }
      applyDofAngles(s, angles, pose);
      pose.local_translations[0] = {std::uniform_real_distribution<float>(-3, 3)(rng), 1.0f, 0.5f};
      forwardKinematics(s, pose);
      for (int j = 0; j < s.jointCount(); ++j) {
        const glm::dmat4 ref = naiveWorld(s, pose, j);
        expectNear(pose.world[j].translation, glm::vec3(ref[3]), 2e-6f * std::max(1.0f, height) * 3,
                   s.name(j) + " position, seed " + std::to_string(seed));
        const glm::mat4 rot = pose.world[j].matrix();
        for (int c = 0; c < 3; ++c) expectNear(glm::vec3(rot[c]), glm::vec3(ref[c]), 1e-5f, s.name(j) + " axis");
      }
    }
  }
}

TEST(ForwardKinematics, DofAnglesComposeInOrder) {
  const Skeleton s = makeBiped();
  const int upper = s.find("Bip01 L UpperArm");
  const float a[3] = {0.3f, -0.2f, 0.5f};
  const glm::quat q = dofRotation(s, upper, a);
  const std::span<const Dof> d = s.dofs(upper);
  const glm::quat expected = axisAngle(d[0].axis, a[0]) * axisAngle(d[1].axis, a[1]) * axisAngle(d[2].axis, a[2]);
  EXPECT_NEAR(std::fabs(glm::dot(q, expected)), 1.0f, 1e-6f);
  EXPECT_TRUE(withinLimits(s, upper, a));
  const float outside[3] = {0.0f, 0.0f, 2.0f};  // twist past 90 degrees
  EXPECT_FALSE(withinLimits(s, upper, outside));
}

}  // namespace
}  // namespace kine
