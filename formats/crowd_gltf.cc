#include "formats/crowd_gltf.h"

#include <cstdio>
#include <stdexcept>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/atomic_file.h"
#include "formats/detail/gltf_body.h"
#include "formats/detail/gltf_pack.h"

namespace kine::formats {

namespace {

// Body colours that tell neighbours apart, cycled by place.
const glm::vec4 kPalette[] = {{0.55f, 0.62f, 0.75f, 1.0f}, {0.78f, 0.52f, 0.42f, 1.0f}, {0.48f, 0.70f, 0.50f, 1.0f},
                              {0.80f, 0.72f, 0.40f, 1.0f}, {0.62f, 0.50f, 0.75f, 1.0f}, {0.42f, 0.68f, 0.72f, 1.0f},
                              {0.75f, 0.50f, 0.62f, 1.0f}, {0.60f, 0.60f, 0.58f, 1.0f}};

std::string numbered(std::size_t k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02zu", k + 1);
  return buf;
}

}  // namespace

GltfBytes crowdGltfBytes(const std::vector<CrowdMember>& crowd, const std::string& fileName, const GltfWriteOptions& o) {
  checkCrowd(crowd);
  for (const CrowdMember& c : crowd) {
    if (c.skeleton->jointCount() > 255) throw std::invalid_argument("glTF: expected at most 255 joints, got " + std::to_string(c.skeleton->jointCount()));
  }
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = o.generator;
  detail::GltfPacker pack(m);
  m.scenes.resize(1);
  m.scenes[0].name = "crowd";
  m.defaultScene = 0;

  std::vector<int> firstJoints;
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const CrowdMember& c = crowd[k];
    const std::string n = numbered(k);
    tinygltf::Node place;
    place.name = "crowd " + n + ": " + c.label;
    if (c.place != glm::vec3(0.0f)) place.translation = {c.place.x, c.place.y, c.place.z};
    m.nodes.push_back(place);
    const int placeNode = static_cast<int>(m.nodes.size()) - 1;
    m.scenes[0].nodes.push_back(placeNode);
    detail::GltfCharacterStyle style;
    style.parent = placeNode;
    style.joint_names = crowdJointNames(c);
    style.skin_name = "body " + n;
    style.mesh_name = "body boxes " + n;
    style.body_node_name = "body " + n;
    style.material = detail::addMaterial(m, "body " + n, kPalette[k % (sizeof kPalette / sizeof kPalette[0])], 0.0, 0.7);
    firstJoints.push_back(detail::addCharacter(m, pack, *c.skeleton, *c.clip, style).first_joint);
  }

  // One animation, one timeline: every character keyed at every crowd frame.
  const int frames = crowdFrameCount(crowd);
  if (frames > 1) {
    tinygltf::Animation anim;
    anim.name = "crowd";
    const double frameTime = crowd[0].clip->frameTime();
    std::vector<float> times(frames);
    for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(static_cast<double>(f) * frameTime);
    const int input = pack.floats(times, 1, TINYGLTF_TYPE_SCALAR, 0, true);
    for (std::size_t k = 0; k < crowd.size(); ++k) {
      detail::addCharacterChannels(anim, pack, input, *crowd[k].skeleton, *crowd[k].clip, firstJoints[k], crowdKeyFrames(crowd[k], frames));
    }
    m.animations.push_back(anim);
  }

  return detail::serialiseModel(m, fileName, o.binary);
}

void writeCrowdGltf(const std::vector<CrowdMember>& crowd, const std::string& path, const GltfWriteOptions& o) {
  const std::string target = resolveOutputPath(path);
  detail::writeGltfBytes(crowdGltfBytes(crowd, target, o), path, o.binary);
}

}  // namespace kine::formats
