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
#include "formats/gltf.h"
#include "kine/biped.h"
#include "learn/bake.h"

namespace kine::formats {
namespace {

// The key in effect at `time` (ticks): keys sit on frame times, so no interpolation is needed.
template <typename Key>
const Key& keyAt(const Key* keys, unsigned count, double time, double slack) {
  unsigned k = 0;
  while (k + 1 < count && keys[k + 1].mTime <= time + slack) ++k;
  return keys[k];
}

// World positions per frame of every node Assimp built, by node name.
std::map<std::string, std::vector<glm::dvec3>> assimpWorld(const std::string& text, int frames, const char* hint = "bvh",
                                                           double frameTime = 1.0 / 30.0) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), aiProcess_ValidateDataStructure, hint);
  EXPECT_TRUE(scene) << importer.GetErrorString();
  std::map<std::string, std::vector<glm::dvec3>> out;
  if (!scene || scene->mNumAnimations == 0) return out;
  const aiAnimation* anim = scene->mAnimations[0];
  std::map<std::string, const aiNodeAnim*> channels;
  for (unsigned c = 0; c < anim->mNumChannels; ++c) channels[anim->mChannels[c]->mNodeName.C_Str()] = anim->mChannels[c];
  for (int f = 0; f < frames; ++f) {
    std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, aiMatrix4x4()}};
    while (!stack.empty()) {
      auto [node, parent] = stack.back();
      stack.pop_back();
      aiMatrix4x4 local = node->mTransformation;
      const auto it = channels.find(node->mName.C_Str());
      if (it != channels.end()) {
        const aiNodeAnim* ch = it->second;
        const double ticks = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1.0;
        const double time = f * frameTime * ticks;
        aiVector3D scaling(1, 1, 1), p;
        aiQuaternion q;
        node->mTransformation.Decompose(scaling, q, p);
        if (ch->mNumPositionKeys) p = keyAt(ch->mPositionKeys, ch->mNumPositionKeys, time, 0.25 * frameTime * ticks).mValue;
        if (ch->mNumRotationKeys) q = keyAt(ch->mRotationKeys, ch->mNumRotationKeys, time, 0.25 * frameTime * ticks).mValue;
        local = aiMatrix4x4(scaling, q, p);
      }
      const aiMatrix4x4 world = parent * local;
      out[node->mName.C_Str()].push_back(glm::dvec3(world.a4, world.b4, world.c4));
      for (unsigned k = 0; k < node->mNumChildren; ++k) stack.push_back({node->mChildren[k], world});
    }
  }
  return out;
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
