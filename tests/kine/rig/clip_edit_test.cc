#include "kine/rig/clip_edit.h"

#include <numbers>
#include <random>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/fk.h"

namespace kine {
namespace {

constexpr unsigned kSeed = 20240614;

// A Biped walking along +Z with every joint turning at random (seeded), `frames` frames at `fps`.
MotionClip randomWalk(const Skeleton& s, int frames, double fps, unsigned seed = kSeed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f);
  RawClip raw = makeRestClip(s, frames, static_cast<float>(1.0 / fps));
  std::vector<glm::vec3> phase(s.jointCount());
  for (glm::vec3& p : phase) p = {angle(rng), angle(rng), angle(rng)};
  for (int f = 0; f < frames; ++f) {
    const float t = static_cast<float>(f / fps);
    for (int j = 0; j < s.jointCount(); ++j) {
      const glm::vec3 e = phase[j] * std::sin(6.0f * t + phase[j].x * 5.0f);
      raw.rotation(f, j) = glm::normalize(glm::quat(e));
    }
    raw.translation(f, 0) = s.restOffset(0) + glm::vec3(0.1f * std::sin(3.0f * t), 0.02f * std::cos(9.0f * t), 1.2f * t);
  }
  return buildClip(s, std::move(raw));
}

double worstDifference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, static_cast<double>(glm::length(a[k] - b[k])));
  return worst;
}

// Placing a clip in a room moves every joint rigidly: each world position p becomes
// turn * p + position, at every frame; a mover track turns with it.
TEST(PlaceClip, EveryJointMovesRigidlyAndMoversTurn) {
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 20, 30.0);
  RawClip withMover = c.raw();
  withMover.mover_count = 1;
  withMover.mover_offsets.assign(static_cast<std::size_t>(withMover.frames), glm::vec3(0.0f));
  for (int f = 0; f < withMover.frames; ++f) withMover.mover(f, 0) = glm::vec3(0.1f * f, 0.2f, 0.0f);
  const MotionClip m = buildClip(s, std::move(withMover));
  const glm::quat turn = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  const glm::vec3 at(3.0f, 0.5f, -2.0f);
  const MotionClip placed = placeClip(s, m, turn, at);
  const std::vector<glm::vec3> a = worldPositions(s, m), b = worldPositions(s, placed);
  ASSERT_EQ(a.size(), b.size());
  std::vector<glm::vec3> want(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) want[k] = glm::vec3(3.0f + a[k].z, 0.5f + a[k].y, -2.0f - a[k].x);  // analytic: 90 degrees about +Y
  EXPECT_LT(worstDifference(b, want), 1e-5);
  for (int f = 0; f < placed.frameCount(); ++f) {
    EXPECT_NEAR(placed.mover(f, 0).x, 0.0f, 1e-6f);
    EXPECT_NEAR(placed.mover(f, 0).z, -0.1f * f, 1e-5f);
    EXPECT_NEAR(placed.mover(f, 0).y, 0.2f, 1e-6f);
  }
}

TEST(ResampleClip, From120To30MatchesTheSourceAtSharedInstants) {
  const Skeleton s = makeBiped();
  const MotionClip source = randomWalk(s, 121, 120.0);
  const MotionClip out = resampleClip(s, source, 30.0);
  ASSERT_EQ(out.frameCount(), 31);
  EXPECT_FLOAT_EQ(out.frameTime(), 1.0f / 30.0f);
  const std::vector<glm::vec3> a = worldPositions(s, source), b = worldPositions(s, out);
  for (int f = 0; f < 31; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      EXPECT_LT(glm::length(a[static_cast<std::size_t>(4 * f) * s.jointCount() + j] - b[static_cast<std::size_t>(f) * s.jointCount() + j]), 1e-5f)
          << "frame " << f << " joint " << s.name(j) << " seed " << kSeed;
    }
  }
}

TEST(ResampleClip, BetweenFramesSlerpsAndKeepsTheLastFrame) {
  const Skeleton s = makeBiped();
  const MotionClip source = randomWalk(s, 11, 10.0);  // 1 s
  const MotionClip out = resampleClip(s, source, 24.0);
  ASSERT_EQ(out.frameCount(), 25);
  // Frame 6 of 24 fps is 0.25 s: halfway between source frames 2 and 3.
  const glm::quat expected = glm::slerp(source.rotation(2, 5), source.rotation(3, 5), 0.5f);
  EXPECT_GT(std::fabs(glm::dot(out.rotation(6, 5), expected)), 1.0f - 1e-6f);
  EXPECT_NEAR(out.translation(6, 0).z, 0.5f * (source.translation(2, 0).z + source.translation(3, 0).z), 1e-6f);
  for (int j = 0; j < s.jointCount(); ++j) EXPECT_GT(std::fabs(glm::dot(out.rotation(24, j), source.rotation(10, j))), 1.0f - 1e-6f);
  // 1.1 s at 7 fps is 7.7 frames: the last frame is still the source's last pose.
  const MotionClip odd = resampleClip(s, randomWalk(s, 12, 10.0), 7.0);
  EXPECT_EQ(odd.frameCount(), 9);  // round(1.1 * 7) + 1
  EXPECT_NEAR(odd.translation(8, 0).z, randomWalk(s, 12, 10.0).translation(11, 0).z, 1e-6f);
}

TEST(ResampleClip, RefusesRatesOutsideTheRange) {
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 5, 30.0);
  for (double fps : {0.0, -1.0, std::nan(""), 1e9}) EXPECT_THROW(resampleClip(s, c, fps), std::invalid_argument) << fps;
}

TEST(TrimClip, KeepsTheSpanFromTimeZero) {
  const Skeleton s = makeBiped();
  const MotionClip source = randomWalk(s, 121, 120.0);
  const MotionClip out = trimClip(s, source, 10.0 / 120.0, 50.0 / 120.0);
  ASSERT_EQ(out.frameCount(), 41);
  EXPECT_NEAR(out.duration(), 40.0 / 120.0, 1e-6);
  for (int f = 0; f < 41; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      ASSERT_GT(std::fabs(glm::dot(out.rotation(f, j), source.rotation(f + 10, j))), 1.0f - 1e-6f) << f;
    }
    ASSERT_NEAR(glm::length(out.translation(f, 0) - source.translation(f + 10, 0)), 0.0f, 1e-6f);
  }
  // Between frames: the last frame is the pose at --to.
  const MotionClip part = trimClip(s, source, 0.0, 0.1 + 0.5 / 120.0);
  EXPECT_EQ(part.frameCount(), 14);
  EXPECT_NEAR(part.translation(13, 0).z, 0.5f * (source.translation(12, 0).z + source.translation(13, 0).z), 1e-6f);
}

TEST(TrimClip, RefusesBackwardsNegativeAndPastTheEnd) {
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 31, 30.0);  // 1 s
  EXPECT_THROW(trimClip(s, c, 0.5, 0.2), std::invalid_argument);
  EXPECT_THROW(trimClip(s, c, -0.1, 0.2), std::invalid_argument);
  EXPECT_THROW(trimClip(s, c, 0.0, 1.5), std::invalid_argument);
  EXPECT_THROW(trimClip(s, c, 2.0, 3.0), std::invalid_argument);
  EXPECT_EQ(trimClip(s, c, 0.5, 0.5).frameCount(), 1);
  EXPECT_EQ(trimClip(s, c, 0.0, 1.0).frameCount(), 31);
}

TEST(MirrorClip, TwiceIsTheIdentity) {
  const Skeleton s = makeBiped();
  const RoleMap roles = mapRoles(s);
  for (unsigned seed : {kSeed, kSeed + 1, kSeed + 2}) {
    const MotionClip c = randomWalk(s, 20, 30.0, seed);
    const MotionClip twice = mirrorClip(s, roles, mirrorClip(s, roles, c));
    EXPECT_LT(worstDifference(worldPositions(s, c), worldPositions(s, twice)), 1e-4 * 1.75) << "seed " << seed;
  }
}

TEST(MirrorClip, EveryJointGoesToItsPartnersReflection) {
  const Skeleton s = makeBiped();  // a symmetric rest, facing +Z: the plane is x = 0
  const RoleMap roles = mapRoles(s);
  const std::vector<int> partner = mirrorPartners(s, roles);
  const int lHand = s.find("Bip01 L Hand"), rHand = s.find("Bip01 R Hand");
  EXPECT_EQ(partner[lHand], rHand);
  EXPECT_EQ(partner[s.find("Bip01 L Finger0")], s.find("Bip01 R Finger0"));  // by structure
  EXPECT_EQ(partner[s.find("Bip01 Head")], s.find("Bip01 Head"));
  const MotionClip c = randomWalk(s, 20, 30.0);
  const MotionClip m = mirrorClip(s, roles, c);
  const std::vector<glm::vec3> a = worldPositions(s, c), b = worldPositions(s, m);
  const int n = s.jointCount();
  for (int f = 0; f < 20; ++f) {
    for (int j = 0; j < n; ++j) {
      glm::vec3 expected = a[static_cast<std::size_t>(f) * n + partner[j]];
      expected.x = -expected.x;
      ASSERT_LT(glm::length(b[static_cast<std::size_t>(f) * n + j] - expected), 1e-4f) << s.name(j) << " frame " << f << " seed " << kSeed;
    }
  }
}

TEST(RemoveRootMotion, TheHipsStayAboveTheirStartAndKeepTheirHeight) {
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 30, 30.0);
  const MotionClip still = removeRootMotion(s, c, 0);
  Pose a(s), b(s);
  poseAtFrame(s, c, 0, a);
  const glm::vec3 start = a.world[0].translation;
  for (int f = 0; f < 30; ++f) {
    poseAtFrame(s, c, f, a);
    poseAtFrame(s, still, f, b);
    EXPECT_NEAR(b.world[0].translation.x, start.x, 1e-6f);
    EXPECT_NEAR(b.world[0].translation.z, start.z, 1e-6f);
    EXPECT_NEAR(b.world[0].translation.y, a.world[0].translation.y, 1e-6f);
  }
}

TEST(RenameByRole, BipedAndCharacterStudioNames) {
  const Skeleton s = makeBiped();
  const RoleMap roles = mapRoles(s);
  const Skeleton cs = renameByRole(s, roles, NameProfile::kCharacterStudio);
  EXPECT_EQ(cs.name(s.find("Bip01 Pelvis")), "Hips");
  EXPECT_EQ(cs.name(s.find("Bip01 L UpperArm")), "LeftShoulder");
  EXPECT_EQ(cs.name(s.find("Bip01 L Thigh")), "LeftHip");
  EXPECT_EQ(renameByRole(cs, mapRoles(cs), NameProfile::kBiped).name(s.find("Bip01 L UpperArm")), "Bip01 L UpperArm");
  EXPECT_THROW(parseNameProfile("maya"), std::invalid_argument);
  // A rig without the body roles has no Character Studio names.
  RawSkeleton two;
  two.joints.push_back({"root", -1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  two.joints.push_back({"tip", 0, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton stick = buildSkeleton(two);
  EXPECT_THROW(renameByRole(stick, mapRoles(stick), NameProfile::kCharacterStudio), std::invalid_argument);
}

// Mixamo's words, spelled here as the Mixamo rig spells them (hierarchy Hips > Spine > Spine1 >
// Spine2 > Neck > Head; LeftShoulder > LeftArm > LeftForeArm > LeftHand; LeftUpLeg > LeftLeg >
// LeftFoot > LeftToeBase), for the Biped's joints.
TEST(RenameByRole, MixamoNamesByRoleAndTheOthersKept) {
  const Skeleton s = makeBiped();
  const RoleMap roles = mapRoles(s);
  const Skeleton m = renameByRole(s, roles, NameProfile::kMixamo);
  EXPECT_EQ(parseNameProfile("mixamo"), NameProfile::kMixamo);
  const std::vector<std::pair<const char*, const char*>> cases = {
      {"Bip01 Pelvis", "mixamorig:Hips"},          {"Bip01 Spine", "mixamorig:Spine"},
      {"Bip01 Spine1", "mixamorig:Spine1"},        {"Bip01 Neck", "mixamorig:Neck"},
      {"Bip01 Head", "mixamorig:Head"},            {"Bip01 L Clavicle", "mixamorig:LeftShoulder"},
      {"Bip01 L UpperArm", "mixamorig:LeftArm"},   {"Bip01 L Forearm", "mixamorig:LeftForeArm"},
      {"Bip01 L Hand", "mixamorig:LeftHand"},      {"Bip01 R Clavicle", "mixamorig:RightShoulder"},
      {"Bip01 R UpperArm", "mixamorig:RightArm"},  {"Bip01 R Forearm", "mixamorig:RightForeArm"},
      {"Bip01 R Hand", "mixamorig:RightHand"},     {"Bip01 L Thigh", "mixamorig:LeftUpLeg"},
      {"Bip01 L Calf", "mixamorig:LeftLeg"},       {"Bip01 L Foot", "mixamorig:LeftFoot"},
      {"Bip01 L Toe0", "mixamorig:LeftToeBase"},   {"Bip01 R Thigh", "mixamorig:RightUpLeg"},
      {"Bip01 R Calf", "mixamorig:RightLeg"},      {"Bip01 R Foot", "mixamorig:RightFoot"},
      {"Bip01 R Toe0", "mixamorig:RightToeBase"},
      // No role: the name stays.
      {"Bip01", "Bip01"},                          {"Bip01 L Finger0", "Bip01 L Finger0"},
  };
  for (const auto& [biped, mixamo] : cases) {
    const int j = s.find(biped);
    ASSERT_GE(j, 0) << biped;
    EXPECT_EQ(m.name(j), mixamo) << biped;
  }
  // The roles recogniser (written for real Mixamo files) finds every role again in the new names.
  const RoleMap again = mapRoles(m);
  for (int j = 0; j < s.jointCount(); ++j) {
    ASSERT_EQ(again.role_of_joint[j].has_value(), roles.role_of_joint[j].has_value()) << s.name(j) << " -> " << m.name(j);
    if (roles.role_of_joint[j]) {
      EXPECT_EQ(roleName(*again.role_of_joint[j]), roleName(*roles.role_of_joint[j])) << m.name(j);
    }
  }
}

// (x, y, z) -> (x, -z, y): the Z-up mapping written out, independent of the quaternion.
glm::vec3 zUp(const glm::vec3& p) { return {p.x, -p.z, p.y}; }

TEST(TurnWorld, ZUpMapsEveryWorldPositionAndKeepsTheZeroPoseStanding) {
  // Analytic: a root 1 m up with a child 0.5 m in front (+Z).
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"nose", 0, {0, 0, 0.5f}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton two = buildSkeleton(raw);
  const Motion z = turnWorld(two, buildClip(two, makeRestClip(two, 1, 0.1f)), yUpToZUp());
  const std::vector<glm::vec3> p = worldPositions(z.skeleton, z.clip);
  EXPECT_LT(glm::length(p[0] - glm::vec3(0, 0, 1)), 1e-6f);      // up is +Z
  EXPECT_LT(glm::length(p[1] - glm::vec3(0, -0.5f, 1)), 1e-6f);   // forward is -Y
  EXPECT_LT(glm::length(z.skeleton.restOffset(1) - glm::vec3(0, -0.5f, 0)), 1e-6f);
  // A Biped's walk: every joint at every frame, the rest rotations still identity, the boxes along.
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 20, 30.0);
  const Motion t = turnWorld(s, c, yUpToZUp());
  const std::vector<glm::vec3> a = worldPositions(s, c), b = worldPositions(t.skeleton, t.clip);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_LT(glm::length(zUp(a[k]) - b[k]), 1e-5f) << k << " seed " << kSeed;
  const Pose restA(s), restB(t.skeleton);
  for (int j = 0; j < s.jointCount(); ++j) {
    EXPECT_GT(std::fabs(t.skeleton.restRotation(j).w), 1.0f - 1e-6f) << s.name(j);
    if (!s.box(j)) continue;
    const glm::vec3 centreA = restA.world[j].apply(s.box(j)->center), centreB = restB.world[j].apply(t.skeleton.box(j)->center);
    EXPECT_LT(glm::length(zUp(centreA) - centreB), 1e-5f) << s.name(j);
    EXPECT_LT(glm::length(zUp(glm::mat3_cast(restA.world[j].rotation) * s.box(j)->axes[2]) -
                          glm::mat3_cast(restB.world[j].rotation) * t.skeleton.box(j)->axes[2]), 1e-5f) << s.name(j);
  }
}

TEST(RestFromTime, AnalyticChainTheFramesPoseBecomesTheRest) {
  // Rest along +X; at frame 1 the root turns 90 degrees about Z, so the bone points up (+Y).
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, {0, 0, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"tip", 0, {1, 0, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton s = buildSkeleton(raw);
  RawClip clip = makeRestClip(s, 2, 0.5f);
  clip.rotation(1, 0) = glm::angleAxis(static_cast<float>(std::numbers::pi / 2), glm::vec3(0, 0, 1));
  const MotionClip c = buildClip(s, clip);
  const Motion r = restFromTime(s, c, 0.5);
  EXPECT_LT(glm::length(r.skeleton.restOffset(1) - glm::vec3(0, 1, 0)), 1e-6f);
  const Pose rest(r.skeleton);
  EXPECT_LT(glm::length(rest.world[1].translation - glm::vec3(0, 1, 0)), 1e-6f);
  // Frame 1 is now the rest (identity); frame 0 turns the bone back down to +X: -90 degrees about Z.
  EXPECT_GT(std::fabs(r.clip.rotation(1, 0).w), 1.0f - 1e-6f);
  const glm::quat back = glm::angleAxis(static_cast<float>(-std::numbers::pi / 2), glm::vec3(0, 0, 1));
  EXPECT_GT(std::fabs(glm::dot(r.clip.rotation(0, 0), back)), 1.0f - 1e-6f);
  const std::vector<glm::vec3> p = worldPositions(r.skeleton, r.clip);
  EXPECT_LT(glm::length(p[1] - glm::vec3(1, 0, 0)), 1e-6f);
  EXPECT_LT(glm::length(p[3] - glm::vec3(0, 1, 0)), 1e-6f);
  // Halfway between the frames: the bone at 45 degrees.
  const Motion half = restFromTime(s, c, 0.25);
  const float h = std::sqrt(0.5f);
  EXPECT_LT(glm::length(half.skeleton.restOffset(1) - glm::vec3(h, h, 0)), 1e-6f);
  EXPECT_THROW(restFromTime(s, c, 0.6), std::invalid_argument);
  EXPECT_THROW(restFromTime(s, c, -0.1), std::invalid_argument);
}

TEST(RestFromTime, EveryWorldPositionIsKeptAndTheRestIsTheChosenFramesPose) {
  // A Biped with crooked rest rotations (as a glTF bind pose has) and a walking root track.
  RawSkeleton raw = describeSkeleton(makeBiped());
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<float> angle(-1.0f, 1.0f);
  for (RawJoint& j : raw.joints) j.rest_rotation = glm::normalize(glm::quat(glm::vec3(angle(rng), angle(rng), angle(rng))));
  const Skeleton s = buildSkeleton(raw);
  const MotionClip c = randomWalk(s, 30, 30.0);
  for (int frame : {0, 7, 29}) {
    const Motion r = restFromTime(s, c, frame / 30.0);
    const std::vector<glm::vec3> a = worldPositions(s, c), b = worldPositions(r.skeleton, r.clip);
    EXPECT_LT(worstDifference(a, b), 1e-5) << "frame " << frame << " seed " << kSeed;
    const Pose rest(r.skeleton);
    const int n = s.jointCount();
    for (int j = 0; j < n; ++j) {
      EXPECT_LT(glm::length(rest.world[j].translation - a[static_cast<std::size_t>(frame) * n + j]), 1e-5f) << s.name(j) << " frame " << frame;
      EXPECT_GT(std::fabs(r.skeleton.restRotation(j).w), 1.0f - 1e-6f) << s.name(j);
      EXPECT_GT(std::fabs(r.clip.rotation(frame, j).w), 1.0f - 1e-5f) << s.name(j) << " frame " << frame;
      EXPECT_TRUE(r.skeleton.dofs(j).empty());
      // Bone lengths are kept (a joint without a translation track).
      if (j > 0 && !c.hasTranslation(j)) {
        EXPECT_NEAR(glm::length(r.skeleton.restOffset(j)), glm::length(s.restOffset(j)), 1e-5f) << s.name(j);
      }
    }
  }
}

TEST(ScaleAndRoot, UnitsScaleEveryLengthAndANewRootKeepsTheMotion) {
  const Skeleton s = makeBiped();
  const MotionClip c = randomWalk(s, 10, 30.0);
  const Motion cm = scaleMotion(s, c, 100.0);
  const std::vector<glm::vec3> a = worldPositions(s, c), b = worldPositions(cm.skeleton, cm.clip);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_LT(glm::length(a[k] * 100.0f - b[k]), 1e-3f);
  const Motion grown = addRootAbove(s, c, "Root");
  EXPECT_EQ(grown.skeleton.jointCount(), s.jointCount() + 1);
  const std::vector<glm::vec3> g = worldPositions(grown.skeleton, grown.clip);
  for (int f = 0; f < 10; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      ASSERT_LT(glm::length(g[static_cast<std::size_t>(f) * (s.jointCount() + 1) + j + 1] - a[static_cast<std::size_t>(f) * s.jointCount() + j]), 1e-6f);
    }
  }
}

TEST(WithBoneBoxes, GivesEveryBoneABoxOnlyWhenTheRigHasNone) {
  RawSkeleton raw;
  raw.joints.push_back({"hips", -1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"knee", 0, {0, -0.5f, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"ankle", 1, {0, -0.4f, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton boxed = withBoneBoxes(buildSkeleton(raw));
  ASSERT_TRUE(boxed.box(0) && boxed.box(1));
  EXPECT_FALSE(boxed.box(2));
  EXPECT_NEAR(boxed.box(1)->center.y, -0.2f, 1e-6f);
  EXPECT_NEAR(boxed.box(1)->half_extents.x, 0.2f, 1e-6f);
  const Skeleton biped = makeBiped();
  EXPECT_EQ(withBoneBoxes(biped).box(5).has_value(), biped.box(5).has_value());
}

}  // namespace
}  // namespace kine
