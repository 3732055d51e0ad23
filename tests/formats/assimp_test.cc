// An independent reader: Assimp imports our BVH and our glTF, and the joint world positions
// it yields (its own node hierarchy and animation keys, composed here) equal our forward
// kinematics.
#include <map>
#include <random>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "formats/bvh.h"
#include "tests/formats/assimp_world.h"
#include "formats/gltf.h"
#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/door_task.h"

namespace kine::formats {
namespace {

// World positions per frame of every node Assimp built, by node name.
std::map<std::string, std::vector<glm::dvec3>> assimpWorld(const std::string& text, int frames, const char* hint = "bvh",
                                                           double frameTime = 1.0 / 30.0) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), aiProcess_ValidateDataStructure, hint);
  EXPECT_TRUE(scene) << importer.GetErrorString();
  return test::assimpWorld(scene, frames, frameTime);
}

void expectSameWorld(const Skeleton& s, const MotionClip& clip, const std::string& label) {
  const std::string text = writeBvh(s, clip);
  const auto theirs = assimpWorld(text, clip.frameCount());
  const std::vector<glm::vec3> ours = worldPositions(s, clip);
  int compared = 0;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (s.children(j).empty()) continue;  // end sites: Assimp names them its own way
    std::string name = s.name(j);
    for (char& c : name) if (c == ' ') c = '_';
    const auto it = theirs.find(name);
    ASSERT_NE(it, theirs.end()) << label << ": Assimp has no node " << name;
    for (int f = 0; f < clip.frameCount(); ++f) {
      const glm::dvec3 a = glm::dvec3(ours[f * s.jointCount() + j]), b = it->second[f] / 100.0;  // the file is in cm
      ASSERT_LT(glm::distance(a, b), 1e-4) << label << " " << name << " frame " << f;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 24) << label;
}

TEST(AssimpReadsOurBvh, BakedDoorClip) {
  const learn::DoorTask task(makeBiped(), learn::DoorTaskOptions{});
  const learn::TrainingResult r = learn::train(task, learn::TrainingOptions{});
  ASSERT_TRUE(r.solved);
  expectSameWorld(task.skeleton(), learn::bakeSolution(task, r.solution), "door clip");
}

TEST(AssimpReadsOurBvh, LargeRotationsOnEveryJoint) {
  const Skeleton s = makeBiped();
  RawClip raw = makeRestClip(s, 40, 1.0f / 30.0f);
  std::mt19937_64 rng(17);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int f = 0; f < raw.frames; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) raw.rotation(f, j) = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
    raw.translation(f, 0) = glm::vec3(n(rng), 1.0f + 0.1f * n(rng), n(rng));
  }
  const MotionClip clip = buildClip(s, raw);
  expectSameWorld(s, clip, "large rotations");
}

void expectSameWorldInGltf(const Skeleton& s, const MotionClip& clip, const Scene* scene, const std::string& label) {
  GltfWriteOptions o;
  o.binary = true;
  const GltfBytes glb = gltfBytes(s, clip, scene, "door.glb", o);
  const auto theirs = assimpWorld(glb.main, clip.frameCount(), "glb", clip.frameTime());
  const std::vector<glm::vec3> ours = worldPositions(s, clip);
  for (int j = 0; j < s.jointCount(); ++j) {
    const auto it = theirs.find(s.name(j));
    ASSERT_NE(it, theirs.end()) << label << ": Assimp has no node " << s.name(j);
    ASSERT_EQ(static_cast<int>(it->second.size()), clip.frameCount());
    for (int f = 0; f < clip.frameCount(); ++f) {
      ASSERT_LT(glm::distance(glm::dvec3(ours[f * s.jointCount() + j]), it->second[f]), 1e-4) << label << " " << s.name(j) << " frame " << f;
    }
  }
}

TEST(AssimpReadsOurGltf, BakedDoorClip) {
  const learn::DoorTask task(makeBiped(), learn::DoorTaskOptions{});
  const learn::TrainingResult r = learn::train(task, learn::TrainingOptions{});
  expectSameWorldInGltf(task.skeleton(), learn::bakeSolution(task, r.solution), &task.world().scene(), "door clip");
}

TEST(AssimpReadsOurGltf, LargeRotationsOnEveryJoint) {
  const Skeleton s = makeBiped();
  RawClip raw = makeRestClip(s, 30, 1.0f / 30.0f);
  std::mt19937_64 rng(23);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int f = 0; f < raw.frames; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) raw.rotation(f, j) = glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
    raw.translation(f, 0) = glm::vec3(n(rng), 1.0f, n(rng));
  }
  const MotionClip clip = buildClip(s, raw);
  expectSameWorldInGltf(s, clip, nullptr, "large rotations");
}

}  // namespace
}  // namespace kine::formats
