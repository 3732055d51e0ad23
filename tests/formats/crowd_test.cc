// The crowd's size estimates (formats/crowd.h), on which kine crowd refuses a crowd too large
// to write, against the bytes the glTF and MAXScript writers really produce: an upper bound,
// and not far above (a refusal must not turn away a crowd that would have fitted).
#include "formats/crowd.h"

#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "formats/crowd_gltf.h"
#include "formats/crowd_maxscript.h"
#include "kine/biped.h"

namespace kine::formats {
namespace {

// Every joint turning at every frame (the writers key only joints that move).
MotionClip everyJointMoving(const Skeleton& s, int frames, std::uint64_t seed) {
  RawClip c = makeRestClip(s, frames, 1.0f / 30.0f);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < s.jointCount(); ++j) {
      c.rotation(f, j) = glm::normalize(glm::quat(glm::vec3(angle(rng), angle(rng), angle(rng))));
    }
    c.translation(f, 0) = glm::vec3(0.01f * f, 0.9f, 0.02f * f);
  }
  return buildClip(s, std::move(c));
}

TEST(CrowdSize, EstimatesBoundTheWrittenFilesFromAbove) {
  const auto biped = [](float height) {
    BipedOptions o;
    o.height = height;
    return o;
  };
  const Skeleton short_ = makeBiped(biped(1.5f)), tall = makeBiped(biped(1.9f));
  const MotionClip a = everyJointMoving(short_, 120, 1), b = everyJointMoving(tall, 75, 2);
  std::vector<CrowdMember> crowd(3);
  const Skeleton* skeletons[] = {&short_, &tall, &short_};
  const MotionClip* clips[] = {&a, &b, &a};
  for (int k = 0; k < 3; ++k) {
    crowd[k].skeleton = skeletons[k];
    crowd[k].clip = clips[k];
    crowd[k].biped = biped(k == 1 ? 1.9f : 1.5f);
    crowd[k].label = "member " + std::to_string(k);
    crowd[k].root_name = "Bip00" + std::to_string(k + 1);
    crowd[k].place = glm::vec3(1.5f * k, 0, 0);
    crowd[k].offset_frames = 20 * k;
  }
  const double ms = static_cast<double>(writeCrowdMaxScript(crowd).size());
  const double msEstimate = static_cast<double>(estimateCrowdMaxScriptBytes(crowd));
  EXPECT_GE(msEstimate, ms);
  EXPECT_LE(msEstimate, 1.6 * ms) << "MAXScript: estimated " << msEstimate << ", written " << ms;

  GltfWriteOptions o;
  o.binary = true;
  const double glb = static_cast<double>(crowdGltfBytes(crowd, "crowd.glb", o).main.size());
  const double glbEstimate = static_cast<double>(estimateCrowdGltfBytes(crowd));
  EXPECT_GE(glbEstimate, glb);
  EXPECT_LE(glbEstimate, 1.6 * glb) << "GLB: estimated " << glbEstimate << ", written " << glb;

  // The MAXScript streamed is the same text as the one built whole.
  std::ostringstream streamed;
  writeCrowdMaxScript(streamed, crowd);
  EXPECT_EQ(streamed.str(), writeCrowdMaxScript(crowd));
}

}  // namespace
}  // namespace kine::formats
