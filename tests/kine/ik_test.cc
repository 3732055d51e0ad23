// Two-bone IK, checked by running FK again on the result.
#include "kine/ik.h"

#include <random>

#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/rig/biped_names.h"

namespace kine {
namespace {

struct Limb {
  const char* label;
  bool arm;
  Side side;
};
const Limb kLimbs[] = {{"left arm", true, Side::kLeft}, {"right arm", true, Side::kRight},
                       {"left leg", false, Side::kLeft}, {"right leg", false, Side::kRight}};

TwoBoneChain chainOf(const Skeleton& s, const Limb& l) { return l.arm ? armChain(s, l.side) : legChain(s, l.side); }

// Random angles within the limits of the chain's two joints; everything else at rest.
void randomChainPose(const Skeleton& s, const TwoBoneChain& c, std::mt19937_64& rng, Pose& pose, float margin = 0.0f) {
  for (int joint : {c.upper, c.middle}) {
    float a[3] = {0, 0, 0};
    const std::span<const Dof> d = s.dofs(joint);
    for (std::size_t k = 0; k < d.size(); ++k) {
      a[k] = std::uniform_real_distribution<float>(d[k].min_radians + margin, d[k].max_radians - margin)(rng);
    }
    pose.local_rotations[joint] = dofRotation(s, joint, std::span<const float>(a, d.size()));
  }
  forwardKinematics(s, pose);
}

// The angles the solver set are within the limits and are what the pose holds; decomposing
// the pose's rotations independently finds angles within the limits too (to float rounding,
// which grows near gimbal lock).
void expectWithinLimits(const Skeleton& s, const Pose& pose, const TwoBoneChain& c, const IkResult& r,
                        const std::string& what) {
  const std::size_t nu = s.dofs(c.upper).size();
  EXPECT_TRUE(withinLimits(s, c.upper, std::span<const float>(r.upper_radians, nu), 0.0f)) << what;
  EXPECT_TRUE(withinLimits(s, c.middle, std::span<const float>(&r.middle_radians, 1), 0.0f)) << what;
  EXPECT_NEAR(std::fabs(glm::dot(dofRotation(s, c.upper, std::span<const float>(r.upper_radians, nu)),
                                 pose.local_rotations[c.upper])), 1.0f, 1e-6f) << what;
  for (int joint : {c.upper, c.middle}) {
    float a[3];
    jointAngles(s, pose, joint, a);
    const std::size_t n = s.dofs(joint).size();
    EXPECT_TRUE(withinLimits(s, joint, std::span<const float>(a, n), 1e-4f))
        << s.name(joint) << " " << what << ": " << glm::degrees(a[0]) << " " << glm::degrees(a[1]) << " " << glm::degrees(a[2]);
    const glm::quat q = dofRotation(s, joint, std::span<const float>(a, n));
    EXPECT_NEAR(std::fabs(glm::dot(q, pose.local_rotations[joint])), 1.0f, 1e-5f) << s.name(joint) << " " << what;
  }
}

TEST(TwoBoneIk, ReachableTargetsAreReachedWithThePoseThatMadeThem) {
  const std::uint64_t seed = 2024;
  std::mt19937_64 rng(seed);
  const Skeleton s = makeBiped();
  for (const Limb& limb : kLimbs) {
    const TwoBoneChain c = chainOf(s, limb);
    for (int trial = 0; trial < 300; ++trial) {
      Pose truth(s);
      randomChainPose(s, c, rng, truth, 0.02f);
      const glm::vec3 target = truth.world[c.end].translation;
      const glm::vec3 pole = truth.world[c.middle].translation - truth.world[c.upper].translation;
      Pose pose(s);
      const IkResult r = solveTwoBoneIk(s, pose, c, target, pole);
      Pose check = pose;
      forwardKinematics(s, check);
      const float residual = glm::distance(check.world[c.end].translation, target);
      ASSERT_TRUE(r.reached) << limb.label << " trial " << trial << " seed " << seed << " residual " << r.residual;
      ASSERT_LE(residual, 1e-5f) << limb.label << " trial " << trial;
      EXPECT_NEAR(r.residual, residual, 1e-6f);
      expectWithinLimits(s, pose, c, r, std::string(limb.label) + " trial " + std::to_string(trial));
      // The middle joint ends where the generating pose had it (the pole fixes the swivel).
      EXPECT_LT(glm::distance(check.world[c.middle].translation, truth.world[c.middle].translation), 1e-4f)
          << limb.label << " trial " << trial;
    }
  }
}

TEST(TwoBoneIk, ReachableTargetsWithArbitraryPolesStayWithinLimits) {
  const std::uint64_t seed = 31;
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const Skeleton s = makeBiped();
  int reached = 0, total = 0;
  for (const Limb& limb : kLimbs) {
    const TwoBoneChain c = chainOf(s, limb);
    for (int trial = 0; trial < 200; ++trial) {
      Pose truth(s);
      randomChainPose(s, c, rng, truth, 0.02f);
      Pose pose(s);
      const IkResult r = solveTwoBoneIk(s, pose, c, truth.world[c.end].translation, {n(rng), n(rng), n(rng)});
      expectWithinLimits(s, pose, c, r, std::string(limb.label) + " trial " + std::to_string(trial));
      reached += r.reached;
      ++total;
    }
  }
  // The pole only steers the swivel: with the bounded search most targets are still reached.
  EXPECT_GT(reached, total * 9 / 10) << reached << " of " << total;
}

TEST(TwoBoneIk, TooFarTargetsStretchTheLimbTowardThem) {
  const Skeleton s = makeBiped();
  const TwoBoneChain c = armChain(s, Side::kRight);
  Pose pose(s);
  const glm::vec3 shoulder = pose.world[c.upper].translation;
  const float reach = glm::length(s.restOffset(c.middle)) + glm::length(s.restOffset(c.end));
  // Straight ahead and down, well within the shoulder's range, twice the reach away.
  const glm::vec3 dir = glm::normalize(glm::vec3(-0.2f, -0.3f, 1.0f));
  const IkResult r = solveTwoBoneIk(s, pose, c, shoulder + 2.0f * reach * dir, {-1, 0, 0});
  EXPECT_FALSE(r.reached);
  EXPECT_NEAR(r.residual, reach, 1e-4f);
  const glm::vec3 wrist = pose.world[c.end].translation;
  EXPECT_LT(glm::distance(wrist, shoulder + reach * dir), 1e-4f);
  expectWithinLimits(s, pose, c, r, "too far");
}

TEST(TwoBoneIk, TooCloseTargetsBendAsFarAsTheElbowAllows) {
  const Skeleton s = makeBiped();
  const TwoBoneChain c = armChain(s, Side::kLeft);
  Pose pose(s);
  const glm::vec3 shoulder = pose.world[c.upper].translation;
  const glm::vec3 target = shoulder + glm::vec3(0.02f, 0.0f, 0.03f);
  const IkResult r = solveTwoBoneIk(s, pose, c, target, {0, 0, -1});
  EXPECT_FALSE(r.reached);
  float elbow;
  jointAngles(s, pose, c.middle, &elbow);
  EXPECT_NEAR(elbow, s.dofs(c.middle)[0].max_radians, 1e-4f);
  // The closest the wrist can come is the fully bent distance from the shoulder.
  const float a = glm::length(s.restOffset(c.middle)), b = glm::length(s.restOffset(c.end));
  const float bent = std::sqrt(a * a + b * b + 2 * a * b * std::cos(s.dofs(c.middle)[0].max_radians));
  EXPECT_NEAR(glm::distance(pose.world[c.end].translation, shoulder), bent, 1e-4f);
  expectWithinLimits(s, pose, c, r, "too close");
}

TEST(TwoBoneIk, RandomTargetsAnywhereNeverBreakLimits) {
  const std::uint64_t seed = 8;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  const Skeleton s = makeBiped();
  for (const Limb& limb : kLimbs) {
    const TwoBoneChain c = chainOf(s, limb);
    for (int trial = 0; trial < 200; ++trial) {
      Pose pose(s);
      const glm::vec3 target = pose.world[c.upper].translation + glm::vec3(u(rng), u(rng), u(rng));
      const IkResult r = solveTwoBoneIk(s, pose, c, target, {u(rng), u(rng), u(rng)});
      expectWithinLimits(s, pose, c, r, std::string(limb.label) + " trial " + std::to_string(trial));
      EXPECT_NEAR(r.residual, glm::distance(pose.world[c.end].translation, target), 1e-5f);
    }
  }
}

TEST(TwoBoneIk, ChainsAreValidated) {
  const Skeleton s = makeBiped();
  EXPECT_THROW(armChain(s, Side::kLeft, "Bip001"), std::invalid_argument);
  TwoBoneChain wrong = armChain(s, Side::kLeft);
  std::swap(wrong.middle, wrong.end);
  EXPECT_THROW(validateChain(s, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace kine

namespace kine {
namespace {

TEST(TwoBoneIkUnconstrained, ReachesReachableTargetsAndStretchesTowardFarOnes) {
  // A rig without DOFs, as read from a BVH: the Biped's geometry with its limits stripped.
  RawSkeleton raw = bipedDescription();
  for (RawJoint& j : raw.joints) j.dofs.clear();
  const Skeleton s = buildSkeleton(raw);
  const TwoBoneChain arm{s.find("Bip01 R UpperArm"), s.find("Bip01 R Forearm"), s.find("Bip01 R Hand")};
  const float reach = glm::length(s.restOffset(arm.middle)) + glm::length(s.restOffset(arm.end));
  std::mt19937_64 rng(12);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.3f, 0.97f);
  for (int trial = 0; trial < 300; ++trial) {
    Pose pose(s);
    const glm::vec3 shoulder = pose.world[arm.upper].translation;
    const glm::vec3 dir = glm::normalize(glm::vec3(n(rng), n(rng), n(rng)));
    const glm::vec3 target = shoulder + dir * (u(rng) * reach);
    const float residual = solveTwoBoneIkUnconstrained(s, pose, arm, target, {0, 0, 1});
    ASSERT_LT(residual, 1e-5f) << "trial " << trial;
    // Bone lengths are untouched.
    EXPECT_NEAR(glm::distance(pose.world[arm.upper].translation, pose.world[arm.middle].translation), glm::length(s.restOffset(arm.middle)), 1e-5f);
  }
  Pose pose(s);
  const glm::vec3 shoulder = pose.world[arm.upper].translation;
  const float residual = solveTwoBoneIkUnconstrained(s, pose, arm, shoulder + glm::vec3(0, 0, 2.0f * reach), {0, -1, 0});
  EXPECT_NEAR(residual, reach, 1e-3f);
}

}  // namespace
}  // namespace kine
