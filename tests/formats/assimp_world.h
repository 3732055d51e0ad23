// Assimp, the independent reader, as the tests use it: the world position of every node at
// evenly spaced times, composed here from Assimp's own node hierarchy and animation keys
// (interpolated as Assimp's evaluator does: linear positions and scales, slerp rotations).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

namespace kine::test {

// Times within `slack` ticks of a key take that key exactly (float frame times drift).
inline aiVector3D vectorAt(const aiVectorKey* keys, unsigned n, double ticks, double slack) {
  if (n == 1 || ticks <= keys[0].mTime + slack) return keys[0].mValue;
  for (unsigned k = 0; k + 1 < n; ++k) {
    if (std::fabs(ticks - keys[k + 1].mTime) <= slack) return keys[k + 1].mValue;
    if (ticks <= keys[k + 1].mTime) {
      const double u = (ticks - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime);
      return keys[k].mValue + (keys[k + 1].mValue - keys[k].mValue) * static_cast<float>(u);
    }
  }
  return keys[n - 1].mValue;
}

inline aiQuaternion rotationAt(const aiQuatKey* keys, unsigned n, double ticks, double slack) {
  if (n == 1 || ticks <= keys[0].mTime + slack) return keys[0].mValue;
  for (unsigned k = 0; k + 1 < n; ++k) {
    if (std::fabs(ticks - keys[k + 1].mTime) <= slack) return keys[k + 1].mValue;
    if (ticks <= keys[k + 1].mTime) {
      aiQuaternion q;
      aiQuaternion::Interpolate(q, keys[k].mValue, keys[k + 1].mValue,
                                static_cast<float>((ticks - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime)));
      return q;
    }
  }
  return keys[n - 1].mValue;
}

// World positions per frame (frame f at f * frame_time seconds) of every node under one of the
// scene's animations (the first unless `animation` says), keyed by node name, or by
// "parent/name" when `parent_keys` (names repeat in real files: a helmet mesh node named like
// its bone).
inline std::map<std::string, std::vector<glm::dvec3>> assimpWorld(const aiScene* scene, int frames, double frameTime,
                                                                  bool parentKeys = false, unsigned animation = 0) {
  std::map<std::string, std::vector<glm::dvec3>> out;
  if (!scene) return out;
  const aiAnimation* anim = scene->mNumAnimations > animation ? scene->mAnimations[animation] : nullptr;
  std::map<std::string, const aiNodeAnim*> channels;
  for (unsigned c = 0; anim && c < anim->mNumChannels; ++c) channels[anim->mChannels[c]->mNodeName.C_Str()] = anim->mChannels[c];
  for (int f = 0; f < frames; ++f) {
    std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, aiMatrix4x4()}};
    while (!stack.empty()) {
      auto [node, parent] = stack.back();
      stack.pop_back();
      aiMatrix4x4 local = node->mTransformation;
      const auto it = channels.find(node->mName.C_Str());
      if (it != channels.end()) {
        const aiNodeAnim* ch = it->second;
        const double perSecond = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1.0;
        const double ticks = f * frameTime * perSecond, slack = 1e-3 * frameTime * perSecond;
        aiVector3D scaling(1, 1, 1), p;
        aiQuaternion q;
        node->mTransformation.Decompose(scaling, q, p);
        if (ch->mNumPositionKeys) p = vectorAt(ch->mPositionKeys, ch->mNumPositionKeys, ticks, slack);
        if (ch->mNumRotationKeys) q = rotationAt(ch->mRotationKeys, ch->mNumRotationKeys, ticks, slack);
        if (ch->mNumScalingKeys) scaling = vectorAt(ch->mScalingKeys, ch->mNumScalingKeys, ticks, slack);
        local = aiMatrix4x4(scaling, q, p);
      }
      const aiMatrix4x4 world = parent * local;
      const std::string key = parentKeys ? std::string(node->mParent ? node->mParent->mName.C_Str() : "") + "/" + node->mName.C_Str()
                                         : std::string(node->mName.C_Str());
      out[key].push_back(glm::dvec3(world.a4, world.b4, world.c4));
      for (unsigned k = 0; k < node->mNumChildren; ++k) stack.push_back({node->mChildren[k], world});
    }
  }
  return out;
}

}  // namespace kine::test
