// The world's conventions (tests/data/world, written by a generator independent of kine's
// writers): locomotion below the BVH root with six channels on every joint, bones along X,
// metres and inches, Blender's rotated and scaled armature with two skins and duplicate
// names, FBX2glTF's 100x scale and a robot with no joint called hand. Assimp is the
// independent reader: its world positions (it applies every node transform) must equal ours
// within 1e-4 of the rig's size at every frame; the generator's own numbers are the rest.
#include <fstream>
#include <map>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/bvh.h"
#include "tests/formats/assimp_world.h"
#include "formats/gltf.h"
#include "kine/biped.h"
#include "kine/rig/biped_names.h"
#include "kine/rig/body_measure.h"
#include "kine/rig/retarget.h"
#include "learn/bake.h"
#include "learn/door_task.h"

namespace kine::formats {
namespace {

const std::string kWorld = std::string(KINE_TEST_DATA) + "/world/";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::vector<glm::dvec3>> assimpWorld(const std::string& path, int frames, double frameTime) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  EXPECT_TRUE(scene) << importer.GetErrorString();
  return test::assimpWorld(scene, frames, frameTime, true);
}

// Ours against Assimp's, joint by joint (end sites excepted: Assimp names them its own way),
// within 1e-4 of the rig's size; returns how many joints were compared.
int expectAssimpAgrees(const std::string& file, const Skeleton& s, const MotionClip& clip, double scale = 1.0) {
  const auto theirs = assimpWorld(kWorld + file, clip.frameCount(), clip.frameTime());
  const std::vector<glm::vec3> ours = worldPositions(s, clip);
  const double size = rigSize(s);
  int compared = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (s.children(j).empty() && s.name(j).size() > 4 && s.name(j).substr(s.name(j).size() - 4) == "_End") continue;
    const std::string key = (s.parent(j) >= 0 ? s.name(s.parent(j)) : std::string()) + "/" + s.name(j);
    auto it = theirs.find(key);
    if (it == theirs.end() && s.parent(j) < 0) {
      for (auto k = theirs.begin(); k != theirs.end(); ++k) {
        if (k->first.size() > s.name(j).size() && k->first.substr(k->first.size() - s.name(j).size() - 1) == "/" + s.name(j)) it = k;
      }
    }
    EXPECT_NE(it, theirs.end()) << file << ": Assimp has no node " << key;
    if (it == theirs.end()) continue;
    for (int f = 0; f < clip.frameCount(); ++f) {
      const glm::dvec3 a(ours[static_cast<std::size_t>(f) * s.jointCount() + j]), b = it->second[f] * scale;
      EXPECT_LT(glm::distance(a, b), 1e-4 * size) << file << " " << s.name(j) << " frame " << f << ": ours " << a.x << " " << a.y << " "
                                                  << a.z << ", Assimp " << b.x << " " << b.y << " " << b.z;
      if (glm::distance(a, b) >= 1e-4 * size) return compared;
    }
    ++compared;
  }
  return compared;
}

BvhAnimation readBvhFixture(const std::string& name, double metresPerUnit = 0.0) {
  const BvhFile r = parseBvh(slurp(kWorld + name), name);
  BvhReadOptions o;
  o.metres_per_unit = metresPerUnit;
  return toAnimation(r, o);
}

TEST(WorldBvh, LocomotionBelowTheRootWithSixChannelsOnEveryJoint) {
  const BvhAnimation a = readBvhFixture("bandai_like.bvh");
  EXPECT_DOUBLE_EQ(a.metres_per_unit, 0.01);
  EXPECT_NE(a.units_note.find("units: cm (guessed from a"), std::string::npos) << a.units_note;
  const Skeleton& s = a.skeleton;
  const int hips = s.find("Hips");
  ASSERT_GT(hips, 0);
  EXPECT_TRUE(a.clip.hasTranslation(0));
  EXPECT_TRUE(a.clip.hasTranslation(hips));
  // The generator walks the hips 700 cm forward in one second: 7 m, read as such.
  const std::vector<glm::vec3> w = worldPositions(s, a.clip);
  const int last = a.clip.frameCount() - 1;
  EXPECT_NEAR(w[static_cast<std::size_t>(last) * s.jointCount() + hips].z - w[hips].z, 7.0f, 1e-4f);
  EXPECT_NEAR(w[0].z, 0.0f, 1e-6f);  // joint_Root stays put
  BvhReadOptions own;
  own.metres_per_unit = 1.0;
  const BvhAnimation units = toAnimation(parseBvh(slurp(kWorld + "bandai_like.bvh"), "b"), own);
  EXPECT_EQ(expectAssimpAgrees("bandai_like.bvh", units.skeleton, units.clip), 22);  // every joint but the end sites
  // Retargeting that walk onto the Biped travels the walk, scaled by the legs.
  const Skeleton biped = makeBiped();
  RetargetReport report;
  const MotionClip out = retargetClip(s, mapRoles(s), a.clip, biped, mapRoles(biped), {}, &report);
  const std::vector<glm::vec3> wb = worldPositions(biped, out);
  const int pelvis = biped.find("Bip01 Pelvis");
  EXPECT_NEAR(wb[static_cast<std::size_t>(last) * biped.jointCount() + pelvis].z - wb[pelvis].z, 7.0f * report.root_scale, 1e-3f);
  EXPECT_GT(report.root_scale, 0.8f);
  EXPECT_LT(report.root_scale, 1.2f);
}

TEST(WorldBvh, BonesAlongXMeasureByTheirLengths) {
  const BvhAnimation a = readBvhFixture("bones_along_x.bvh");
  EXPECT_DOUBLE_EQ(a.metres_per_unit, 0.01) << a.units_note;
  BvhReadOptions own;
  own.metres_per_unit = 1.0;
  const BvhAnimation units = toAnimation(parseBvh(slurp(kWorld + "bones_along_x.bvh"), "b"), own);
  EXPECT_EQ(expectAssimpAgrees("bones_along_x.bvh", units.skeleton, units.clip), 21);
  // The generator's bone lengths: thigh 44, shin 41, upper arm 29, forearm 24 (cm).
  const Skeleton& s = a.skeleton;
  const BodyMeasure m = measureBody(s, mapRoles(s));
  EXPECT_FALSE(m.upright);
  EXPECT_NEAR(m.thigh, 0.44f, 1e-5f);
  EXPECT_NEAR(m.shin, 0.41f, 1e-5f);
  EXPECT_NEAR(m.upper_arm, 0.29f, 1e-5f);
  EXPECT_NEAR(m.forearm, 0.24f, 1e-5f);
  const BipedOptions o = bipedLike(s, mapRoles(s));
  EXPECT_NEAR(o.proportions.upper_arm * o.height, 0.29f, 1e-5f);
  EXPECT_NEAR((o.proportions.hip_height - o.proportions.knee_height) * o.height, 0.44f, 1e-5f);
  EXPECT_NEAR(o.height, (0.44f + 0.41f + 0.58f) / (anthropometry::kHeadJointHeight - anthropometry::kAnkleHeight), 1e-4f);  // hips to head 12 + 20 + 16 + 10
}

TEST(WorldBvh, MetresAndInchesAreGuessedAndSaid) {
  const BvhAnimation m = readBvhFixture("metres_rig.bvh");
  EXPECT_DOUBLE_EQ(m.metres_per_unit, 1.0);
  EXPECT_NE(m.units_note.find("units: m (guessed"), std::string::npos) << m.units_note;
  const BvhAnimation in = readBvhFixture("inches_rig.bvh");
  EXPECT_DOUBLE_EQ(in.metres_per_unit, 0.0254);
  EXPECT_NE(in.units_note.find("units: in (guessed"), std::string::npos) << in.units_note;
  // Both are the same body: heights equal once read.
  EXPECT_NEAR(rigSize(m.skeleton), rigSize(in.skeleton), 1e-4);
  EXPECT_EQ(expectAssimpAgrees("metres_rig.bvh", m.skeleton, m.clip), 21);
  EXPECT_EQ(expectAssimpAgrees("inches_rig.bvh", in.skeleton, in.clip, 0.0254), 21);
  // Told, not guessed.
  EXPECT_FALSE(readBvhFixture("inches_rig.bvh", 0.0254).units_guessed);
}

TEST(WorldBvh, AScaleNoUnitExplainsIsAFactorToAHumanHeight) {
  // A CMU-sized rig (about 26 units tall): no standard unit makes it human.
  std::string text = slurp(kWorld + "metres_rig.bvh");
  const BvhFile r = parseBvh(text, "m.bvh");
  BvhFile f = r;
  for (BvhJoint& j : f.joints) j.offset *= 15.0;  // 1.75 m -> about 26 units
  const BvhUnitsGuess g = guessBvhUnits(f);
  EXPECT_NEAR(g.rig_size_units * g.metres_per_unit, 1.75, 1e-9);
  EXPECT_NE(describeUnits(g).find("no standard unit"), std::string::npos) << describeUnits(g);
  BvhFile point = r;
  for (BvhJoint& j : point.joints) j.offset = glm::dvec3(0.0);
  for (double& v : point.values) v = 0.0;
  EXPECT_THROW(guessBvhUnits(point), std::invalid_argument);
}

nlohmann::json truthOf(const std::string& name) { return nlohmann::json::parse(slurp(kWorld + name)); }

TEST(WorldGltf, BlenderArmatureRotatedAndScaledTwoSkinsDuplicateNames) {
  const GltfAnimation a = readGltf(kWorld + "blender_like.gltf");
  const nlohmann::json truth = truthOf("blender_like.truth.json");
  EXPECT_EQ(a.skins, 2);
  EXPECT_EQ(a.skin, 1);  // the cape's skin is listed first and has no body
  EXPECT_NE(a.skin_note.find("the first with the body roles"), std::string::npos) << a.skin_note;
  EXPECT_TRUE(a.animated);
  const Skeleton& s = a.skeleton;
  ASSERT_EQ(s.jointCount(), static_cast<int>(truth["joints"].size()));
  // Rest: the generator's armature world times its armature-space rest (metres, Y up).
  const Pose rest(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    const int k = s.find(truth["joints"][j].get<std::string>());
    ASSERT_GE(k, 0);
    const auto& p = truth["rest_world"][j];
    EXPECT_LT(glm::distance(rest.world[k].translation, glm::vec3(p[0].get<float>(), p[1].get<float>(), p[2].get<float>())), 1e-5f)
        << s.name(k);
  }
  EXPECT_NEAR(rest.world[s.find("Hips")].translation.y, 0.98f, 1e-5f);  // -90 about X turns Z up into Y up
  EXPECT_EQ(expectAssimpAgrees("blender_like.gltf", s, a.clip), 22);  // all but HeadTop_End
  // The helmet mesh node named Head is not a joint; the Head bone is.
  EXPECT_EQ(s.parent(s.find("Head")), s.find("Neck"));
  // The other skin on request.
  GltfReadOptions o;
  o.skin = 0;
  EXPECT_EQ(readGltf(kWorld + "blender_like.gltf", o).skeleton.jointCount(), 2);  // Cape1 and Cape2
  o.skin = 2;
  EXPECT_THROW(readGltf(kWorld + "blender_like.gltf", o), InputError);
}

TEST(WorldGltf, Fbx2GltfScaledRobotWithoutAHandJoint) {
  const GltfAnimation a = readGltf(kWorld + "robot_no_hand.gltf");
  const nlohmann::json truth = truthOf("robot_no_hand.truth.json");
  EXPECT_FALSE(a.animated);
  const Skeleton& s = a.skeleton;
  // The rest is the bind pose (arms out), not the nodes' pose (arms down).
  const Pose rest(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    const auto& p = truth["rest_world"][j];
    const int k = s.find(truth["joints"][j].get<std::string>());
    ASSERT_GE(k, 0) << truth["joints"][j];
    EXPECT_LT(glm::distance(rest.world[k].translation, glm::vec3(p[0].get<float>(), p[1].get<float>(), p[2].get<float>())), 1e-5f)
        << s.name(k);
  }
  // The clip is the node pose, as Assimp shows it.
  EXPECT_EQ(expectAssimpAgrees("robot_no_hand.gltf", s, a.clip), 23);
  const RoleMap roles = mapRoles(s);
  ASSERT_GE(roles.joint(Role::kHand, Side::kLeft), 0);
  EXPECT_EQ(s.name(roles.joint(Role::kHand, Side::kLeft)), "Palm1.L");  // the palm that parents the finger
  EXPECT_TRUE(roles.by_structure[roles.joint(Role::kHand, Side::kLeft)]);
  EXPECT_FALSE(roles.by_structure[roles.joint(Role::kForearm, Side::kLeft)]);
  // The head joint tops the rig: it stands at the skull's pivot, 0.90 of the height.
  EXPECT_NEAR(measureBody(s, roles).height, truth["head_above_feet_m"].get<float>() / anthropometry::kHeadJointHeight, 1e-4f);
}

TEST(WorldRetarget, TheActionOntoALocomotionBelowTheRootRigMovesItsHips) {
  const learn::DoorTask task(makeBiped(), learn::DoorTaskOptions{});
  const learn::TrainingResult r = learn::train(task, learn::TrainingOptions{});
  learn::BakeReport bake;
  const MotionClip clip = learn::bakeSolution(task, r.solution, {}, &bake);
  const BvhAnimation target = readBvhFixture("bandai_like.bvh");
  const RoleMap roles = mapRoles(target.skeleton);
  RetargetOptions o;
  o.motion_joint = rootMotionJoint(target.skeleton, roles, &target.clip);
  EXPECT_EQ(target.skeleton.name(o.motion_joint), "Hips");
  ContactOptions contacts;
  Pose pose(task.skeleton());
  poseAtFrame(task.skeleton(), clip, bake.touch_frame, pose);
  contacts.hands.push_back({Side::kLeft, bake.touch_frame, bake.door_open_frame, pose.world[task.arm().end].translation});
  if (task.arm().end == armChain(task.skeleton(), Side::kRight).end) contacts.hands.back().side = Side::kRight;
  o.contacts = &contacts;
  RetargetReport report;
  const MotionClip out = retargetClip(task.skeleton(), mapRoles(task.skeleton()), clip, target.skeleton, roles, o, &report);
  EXPECT_TRUE(out.hasTranslation(o.motion_joint));
  EXPECT_LT(report.max_hand_error_m, 0.02f);
  // The still root stays where it was; the hips carry the walk through the door.
  const std::vector<glm::vec3> w = worldPositions(target.skeleton, out);
  const int n = target.skeleton.jointCount(), last = out.frameCount() - 1;
  EXPECT_LT(glm::length(w[static_cast<std::size_t>(last) * n] - w[0]), 1e-6f);
  EXPECT_GT(w[static_cast<std::size_t>(last) * n + o.motion_joint].z - w[o.motion_joint].z, 0.5f);
}

}  // namespace
}  // namespace kine::formats
