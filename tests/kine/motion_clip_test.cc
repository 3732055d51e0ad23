// kine/motion_clip: building, validating and sampling clips, checked against hand-worked
// positions on a two-bone chain.
#include "kine/motion_clip.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

namespace kine {
namespace {

// root at the origin > elbow 1 m along +X > hand 1 m further along +X.
Skeleton chain() {
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, glm::vec3(0.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  raw.joints.push_back({"elbow", 0, glm::vec3(1.0f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  raw.joints.push_back({"hand", 1, glm::vec3(1.0f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0), {}, std::nullopt});
  return buildSkeleton(raw);
}

glm::quat aboutY(float degrees) { return glm::angleAxis(glm::radians(degrees), glm::vec3(0.0f, 1.0f, 0.0f)); }

void expectNear(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Two frames a second apart: the root moves 2 m along +Z and the elbow turns 90 degrees about +Y.
RawClip twoFrames(const Skeleton& s) {
  RawClip raw = makeRestClip(s, 2, 1.0f);
  raw.translation(1, 0) = {0.0f, 0.0f, 2.0f};
  raw.rotation(1, 1) = aboutY(90.0f);
  return raw;
}

TEST(MotionClip, ARestClipHoldsTheRestPoseWithARootTrack) {
  const Skeleton s = chain();
  const RawClip raw = makeRestClip(s, 3, 0.5f, 1, 2);
  EXPECT_EQ(raw.frames, 3);
  EXPECT_EQ(raw.joint_count, 3);
  EXPECT_TRUE(raw.hasTranslation(0));
  EXPECT_FALSE(raw.hasTranslation(1));
  EXPECT_EQ(raw.hinge_angles.size(), 3u);
  EXPECT_EQ(raw.mover_offsets.size(), 6u);
  const MotionClip clip = buildClip(s, raw);
  EXPECT_FLOAT_EQ(clip.duration(), 1.0f);
  // A joint without a track sits at its rest offset.
  expectNear(clip.translation(2, 1), {1.0f, 0.0f, 0.0f});
}

TEST(MotionClip, FramesGiveTheWorldPositionsWorkedByHand) {
  const Skeleton s = chain();
  const MotionClip clip = buildClip(s, twoFrames(s));
  const std::vector<glm::vec3> w = worldPositions(s, clip);
  ASSERT_EQ(w.size(), 6u);
  expectNear(w[2], {2.0f, 0.0f, 0.0f});  // frame 0, the hand at rest
  // Frame 1: root at z = 2, the elbow 1 m along +X, the forearm turned to -Z.
  expectNear(w[3 + 1], {1.0f, 0.0f, 2.0f});
  expectNear(w[3 + 2], {1.0f, 0.0f, 1.0f});
}

TEST(MotionClip, SamplingBetweenFramesMixesTranslationsLinearlyAndRotationsBySlerp) {
  const Skeleton s = chain();
  const MotionClip clip = buildClip(s, twoFrames(s));
  Pose pose(s);
  sampleClip(s, clip, 0.5f, pose);
  // Halfway: root at z = 1, the elbow turned 45 degrees, so the hand is 1 m from the elbow
  // along (cos 45, 0, -sin 45).
  const float h = std::sqrt(0.5f);
  expectNear(pose.world[1].translation, {1.0f, 0.0f, 1.0f});
  expectNear(pose.world[2].translation, {1.0f + h, 0.0f, 1.0f - h});
  // Past the ends it holds the end frames.
  sampleClip(s, clip, 5.0f, pose);
  expectNear(pose.world[2].translation, {1.0f, 0.0f, 1.0f});
}

TEST(MotionClip, PoseAtFrameMatchesSamplingAtThatFramesTime) {
  const Skeleton s = chain();
  const MotionClip clip = buildClip(s, twoFrames(s));
  Pose a(s), b(s);
  poseAtFrame(s, clip, 1, a);
  sampleClip(s, clip, 1.0f, b);
  for (int j = 0; j < 3; ++j) expectNear(a.world[j].translation, b.world[j].translation);
}

TEST(MotionClip, BuildRejectsWhatDoesNotFitTheSkeleton) {
  const Skeleton s = chain();
  RawClip bad = twoFrames(s);
  bad.frame_time = 0.0f;
  EXPECT_THROW(buildClip(s, bad), std::invalid_argument);
  bad = twoFrames(s);
  bad.frame_time = std::numeric_limits<float>::denorm_min();
  EXPECT_THROW(buildClip(s, bad), std::invalid_argument);
  bad = twoFrames(s);
  bad.rotations.pop_back();
  EXPECT_THROW(buildClip(s, bad), std::invalid_argument);
  bad = twoFrames(s);
  bad.translation(1, 0).x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(buildClip(s, bad), std::invalid_argument);
  bad = twoFrames(s);
  bad.rotation(0, 1) = glm::quat(2.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_THROW(buildClip(s, bad), std::invalid_argument);
}

TEST(MotionClip, NearlyUnitRotationsAreNormalised) {
  const Skeleton s = chain();
  RawClip raw = twoFrames(s);
  raw.rotation(0, 1) = glm::quat(1.0005f, 0.0f, 0.0f, 0.0f);  // within 1e-3 of unit length
  const MotionClip clip = buildClip(s, raw);
  EXPECT_NEAR(glm::length(clip.rotation(0, 1)), 1.0f, 1e-6f);
}

TEST(MotionClip, AddingATranslationTrackFillsEveryFrame) {
  const Skeleton s = chain();
  RawClip raw = makeRestClip(s, 4, 0.1f);
  raw.addTranslationTrack(2, {0.5f, 0.0f, 0.0f});
  ASSERT_TRUE(raw.hasTranslation(2));
  for (int f = 0; f < 4; ++f) expectNear(raw.translation(f, 2), {0.5f, 0.0f, 0.0f});
  raw.addTranslationTrack(2, {9.0f, 9.0f, 9.0f});  // has one: unchanged
  expectNear(raw.translation(3, 2), {0.5f, 0.0f, 0.0f});
  const MotionClip clip = buildClip(s, raw);
  const std::vector<glm::vec3> w = worldPositions(s, clip);
  expectNear(w[2], {1.5f, 0.0f, 0.0f});
}

}  // namespace
}  // namespace kine
