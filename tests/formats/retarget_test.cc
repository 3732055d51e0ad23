// Retargeting the baked door action onto a scaled Biped and onto the fixture rigs in
// tests/data (a CMU-like rig, a Mixamo-like rig in an A-pose, a rig with bones along X).
#include "kine/rig/retarget.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "formats/bvh.h"
#include "formats/gltf.h"
#include "kine/biped.h"
#include "kine/ik.h"
#include "learn/bake.h"
#include "learn/door_task.h"

namespace kine {
namespace {

struct Source {
  learn::DoorTask task{makeBiped(), learn::DoorTaskOptions{}};
  learn::TrainingResult result = learn::train(task, learn::TrainingOptions{});
  MotionClip clip = learn::bakeSolution(task, result.solution);
  const Skeleton& skeleton() const { return task.skeleton(); }
};

struct Target {
  Skeleton skeleton;
  std::string label;
};

Target loadFixture(const std::string& name) {
  const std::string path = std::string(KINE_TEST_DATA) + "/" + name;
  if (name.size() > 4 && name.substr(name.size() - 4) == ".glb") return {formats::readGltf(path).skeleton, name};
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const formats::BvhFile r = formats::parseBvh(ss.str(), path);
  return {formats::toAnimation(r, {0.01, false}).skeleton, name};
}

TEST(Retarget, OntoAUniformlyScaledBipedReproducesTheScaledMotion) {
  const Source src;
  BipedOptions tall;
  tall.height = 1.75f * 1.3f;
  const Skeleton target = makeBiped(tall);
  RetargetReport report;
  const MotionClip out = retargetClip(src.skeleton(), mapRoles(src.skeleton()), src.clip, target, mapRoles(target), {}, &report);
  EXPECT_NEAR(report.root_scale, 1.3f, 1e-5f);
  const std::vector<glm::vec3> a = worldPositions(src.skeleton(), src.clip), b = worldPositions(target, out);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_LT(glm::distance(1.3f * a[k], b[k]), 1e-5f) << "joint-frame " << k;
}

// The bend plane normal of a limb (upper > middle > end) in the world, if the limb is bent.
std::optional<glm::vec3> bendNormal(const std::vector<glm::vec3>& w, int n, int f, int upper, int middle, int end) {
  const glm::vec3 a = glm::normalize(w[f * n + middle] - w[f * n + upper]), b = glm::normalize(w[f * n + end] - w[f * n + middle]);
  const glm::vec3 c = glm::cross(a, b);
  if (glm::length(c) < std::sin(glm::radians(10.0f))) return std::nullopt;
  return glm::normalize(c);
}

TEST(Retarget, FixtureRigsKeepTheirBoneLengthsAndBendTheirLimbsInTheSourcesPlanes) {
  const Source src;
  const RoleMap srcRoles = mapRoles(src.skeleton());
  const std::vector<glm::vec3> ws = worldPositions(src.skeleton(), src.clip);
  const int ns = src.skeleton().jointCount();
  for (const char* fixture : {"cmu_like.bvh", "mixamo_apose.bvh", "bones_along_x.glb"}) {
    const Target t = loadFixture(fixture);
    const RoleMap roles = mapRoles(t.skeleton);
    const MotionClip out = retargetClip(src.skeleton(), srcRoles, src.clip, t.skeleton, roles);
    const std::vector<glm::vec3> wt = worldPositions(t.skeleton, out);
    const int nt = t.skeleton.jointCount();
    // Bone lengths: every joint stays its rest offset away from its parent.
    for (int f = 0; f < out.frameCount(); ++f) {
      for (int j = 1; j < nt; ++j) {
        const float length = glm::distance(wt[f * nt + j], wt[f * nt + t.skeleton.parent(j)]);
        ASSERT_NEAR(length, glm::length(t.skeleton.restOffset(j)), 1e-5f) << fixture << " " << t.skeleton.name(j) << " frame " << f;
      }
    }
    // Elbows and knees bend in the source's planes (no twisted limbs), and the upper arms and
    // thighs point where the source's do.
    int bent = 0;
    for (const Side side : {Side::kLeft, Side::kRight}) {
      for (const auto& limb : {std::array<Role, 3>{Role::kUpperArm, Role::kForearm, Role::kHand}, std::array<Role, 3>{Role::kThigh, Role::kCalf, Role::kFoot}}) {
        const int su = srcRoles.joint(limb[0], side), sm = srcRoles.joint(limb[1], side), se = srcRoles.joint(limb[2], side);
        const int tu = roles.joint(limb[0], side), tm = roles.joint(limb[1], side), te = roles.joint(limb[2], side);
        for (int f = 0; f < out.frameCount(); ++f) {
          const glm::vec3 ds = glm::normalize(ws[f * ns + sm] - ws[f * ns + su]), dt = glm::normalize(wt[f * nt + tm] - wt[f * nt + tu]);
          ASSERT_GT(glm::dot(ds, dt), 1.0f - 1e-4f) << fixture << " " << t.skeleton.name(tu) << " frame " << f;
          const auto a = bendNormal(ws, ns, f, su, sm, se), b = bendNormal(wt, nt, f, tu, tm, te);
          if (a && b) {
            ASSERT_GT(glm::dot(*a, *b), 1.0f - 1e-3f) << fixture << " " << t.skeleton.name(tm) << " frame " << f;
            ++bent;
          }
          // And by the same angle.
          const glm::vec3 sd = glm::normalize(ws[f * ns + se] - ws[f * ns + sm]), td = glm::normalize(wt[f * nt + te] - wt[f * nt + tm]);
          ASSERT_GT(glm::dot(sd, td), 1.0f - 1e-4f) << fixture << " " << t.skeleton.name(tm) << " frame " << f;
        }
      }
    }
    EXPECT_GT(bent, 40) << fixture;  // the walk bends the knees
  }
}

TEST(Retarget, ContactsKeepTheHandOnTheKnobAndTheStanceFeetPlanted) {
  const Source src;
  learn::BakeReport bake;
  const MotionClip clip = learn::bakeSolution(src.task, src.result.solution, {}, &bake);
  Pose pose(src.skeleton());
  poseAtFrame(src.skeleton(), clip, bake.touch_frame, pose);
  ContactOptions contacts;
  contacts.hands.push_back({Side::kRight, bake.touch_frame, bake.door_open_frame, pose.world[src.task.arm().end].translation});
  for (const char* fixture : {"cmu_like.bvh", "mixamo_apose.bvh", "bones_along_x.glb"}) {
    const Target t = loadFixture(fixture);
    const RoleMap roles = mapRoles(t.skeleton);
    RetargetReport report;
    const MotionClip out = retargetClip(src.skeleton(), mapRoles(src.skeleton()), clip, t.skeleton, roles, RetargetOptions{-1, &contacts}, &report);
    EXPECT_GE(report.stances, 4) << fixture;  // standing, then a stance per half step
    EXPECT_LE(report.max_foot_slide_m, 0.01f) << fixture;
    EXPECT_LE(report.max_hand_error_m, 0.02f) << fixture;
    // Measured independently of the report: the hand at the touch frame.
    Pose p(t.skeleton);
    poseAtFrame(t.skeleton, out, bake.touch_frame, p);
    const float e = glm::distance(p.world[roles.joint(Role::kHand, Side::kRight)].translation, contacts.hands[0].point);
    EXPECT_LE(e, 0.02f) << fixture;
    std::printf("[ contacts ] %s: hand %.4f m from the knob contact, foot slide %.4f m over %d stances\n", fixture, e,
                report.max_foot_slide_m, report.stances);
    // Bone lengths still hold after the IK.
    const std::vector<glm::vec3> w = worldPositions(t.skeleton, out);
    const int n = t.skeleton.jointCount();
    for (int f = 0; f < out.frameCount(); ++f)
      for (int j = 1; j < n; ++j)
        ASSERT_NEAR(glm::distance(w[f * n + j], w[f * n + t.skeleton.parent(j)]), glm::length(t.skeleton.restOffset(j)), 1e-5f);
  }
}

TEST(Retarget, SkeletonsWithoutTheBodyRolesAreRejected) {
  const Source src;
  RawSkeleton raw;
  raw.joints.push_back({"Hips", -1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"Spine", 0, {0, 0.1f, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  const Skeleton stub = buildSkeleton(raw);
  EXPECT_THROW(retargetClip(src.skeleton(), mapRoles(src.skeleton()), src.clip, stub, mapRoles(stub)), std::invalid_argument);
}

}  // namespace
}  // namespace kine
