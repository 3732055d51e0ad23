// The glTF we write, read back as JSON and bytes: what the validator also checks, asserted
// here so a failure says exactly what broke.
#include "formats/gltf.h"

#include <cstring>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kine/biped.h"
#include "learn/bake.h"
#include "learn/door_task.h"

namespace kine::formats {
namespace {

struct Written {
  learn::DoorTask task{makeBiped(), learn::DoorTaskOptions{}};
  learn::TrainingResult result = learn::train(task, learn::TrainingOptions{});
  MotionClip clip = learn::bakeSolution(task, result.solution);
  GltfBytes bytes = gltfBytes(task.skeleton(), clip, &task.world().scene(), "door.gltf");
  nlohmann::json json = nlohmann::json::parse(bytes.main);

  std::vector<float> floats(int accessor) const {
    const auto& a = json["accessors"][accessor];
    const auto& v = json["bufferViews"][a["bufferView"].get<int>()];
    const std::size_t offset = v.value("byteOffset", 0) + a.value("byteOffset", 0);
    const int components = a["type"] == "SCALAR" ? 1 : a["type"] == "VEC3" ? 3 : a["type"] == "VEC4" ? 4 : 16;
    std::vector<float> out(a["count"].get<std::size_t>() * components);
    std::memcpy(out.data(), bytes.bin.data() + offset, out.size() * sizeof(float));
    return out;
  }
};

TEST(Gltf, AccessorsAreAlignedAndMinMaxAreTheWrittenValues) {
  const Written w;
  EXPECT_EQ(w.json["asset"]["version"], "2.0");
  EXPECT_EQ(w.json["buffers"][0]["uri"], "door.bin");
  EXPECT_EQ(w.json["buffers"][0]["byteLength"].get<std::size_t>(), w.bytes.bin.size());
  for (std::size_t k = 0; k < w.json["accessors"].size(); ++k) {
    const auto& a = w.json["accessors"][k];
    const auto& v = w.json["bufferViews"][a["bufferView"].get<int>()];
    EXPECT_EQ((v.value("byteOffset", 0) + a.value("byteOffset", 0)) % 4, 0) << "accessor " << k;
    if (a.contains("min")) {
      ASSERT_EQ(a["componentType"], 5126);
      const std::vector<float> values = w.floats(static_cast<int>(k));
      const std::size_t n = a["min"].size();
      for (std::size_t c = 0; c < n; ++c) {
        float lo = values[c], hi = values[c];
        for (std::size_t i = c; i < values.size(); i += n) {
          lo = std::min(lo, values[i]);
          hi = std::max(hi, values[i]);
        }
        EXPECT_EQ(a["min"][c].get<double>(), static_cast<double>(lo)) << "accessor " << k;
        EXPECT_EQ(a["max"][c].get<double>(), static_cast<double>(hi)) << "accessor " << k;
      }
    }
  }
}

TEST(Gltf, AnimationAndInverseBindViewsCarryNoStrideOrTarget) {
  const Written w;
  std::vector<int> views;
  for (const auto& s : w.json["animations"][0]["samplers"]) {
    views.push_back(w.json["accessors"][s["input"].get<int>()]["bufferView"]);
    views.push_back(w.json["accessors"][s["output"].get<int>()]["bufferView"]);
  }
  views.push_back(w.json["accessors"][w.json["skins"][0]["inverseBindMatrices"].get<int>()]["bufferView"]);
  for (int v : views) {
    EXPECT_FALSE(w.json["bufferViews"][v].contains("byteStride")) << "view " << v;
    EXPECT_FALSE(w.json["bufferViews"][v].contains("target")) << "view " << v;
  }
}

TEST(Gltf, TimesStartAtZeroAndRotationsStayUnitAndSignContinuous) {
  const Written w;
  const auto& anim = w.json["animations"][0];
  const std::vector<float> times = w.floats(anim["samplers"][0]["input"]);
  ASSERT_EQ(static_cast<int>(times.size()), w.clip.frameCount());
  EXPECT_EQ(times.front(), 0.0f);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GT(times[k], times[k - 1]);
  int rotations = 0;
  bool door = false;
  for (const auto& c : anim["channels"]) {
    if (c["target"]["path"] != "rotation") continue;
    ++rotations;
    door = door || w.json["nodes"][c["target"]["node"].get<int>()]["name"] == "door hinge";
    const std::vector<float> q = w.floats(anim["samplers"][c["sampler"].get<int>()]["output"]);
    for (std::size_t i = 0; i < q.size(); i += 4) {
      EXPECT_NEAR(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] + q[i + 3] * q[i + 3], 1.0f, 1e-5f);
      if (i >= 4) {
        EXPECT_GE(q[i] * q[i - 4] + q[i + 1] * q[i - 3] + q[i + 2] * q[i - 2] + q[i + 3] * q[i - 1], 0.0f);
      }
    }
  }
  EXPECT_GT(rotations, 3);
  EXPECT_TRUE(door);  // the door swings
}

TEST(Gltf, SkinnedBodyAtTheSceneRootWithoutTransformAndSceneObjectsAsMeshes) {
  const Written w;
  std::vector<std::string> names;
  for (const auto& n : w.json["nodes"]) names.push_back(n.value("name", ""));
  const auto body = std::find(names.begin(), names.end(), "body") - names.begin();
  ASSERT_LT(body, static_cast<long>(names.size()));
  const auto& node = w.json["nodes"][body];
  EXPECT_EQ(node["skin"], 0);
  EXPECT_FALSE(node.contains("translation") || node.contains("rotation") || node.contains("scale") || node.contains("matrix"));
  const auto& roots = w.json["scenes"][0]["nodes"];
  EXPECT_NE(std::find(roots.begin(), roots.end(), body), roots.end());
  for (const char* object : {"wall left", "wall right", "lintel", "door", "knob"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), object), names.end()) << object;
  }
  EXPECT_EQ(w.json["skins"][0]["joints"].size(), static_cast<std::size_t>(w.task.skeleton().jointCount()));
}

TEST(Gltf, GlbIsOneAlignedFile) {
  const Written w;
  GltfWriteOptions o;
  o.binary = true;
  const GltfBytes glb = gltfBytes(w.task.skeleton(), w.clip, &w.task.world().scene(), "door.glb", o);
  ASSERT_GE(glb.main.size(), 20u);
  EXPECT_EQ(glb.main.substr(0, 4), "glTF");
  std::uint32_t length = 0, jsonLength = 0;
  std::memcpy(&length, glb.main.data() + 8, 4);
  std::memcpy(&jsonLength, glb.main.data() + 12, 4);
  EXPECT_EQ(length, glb.main.size());
  EXPECT_EQ(jsonLength % 4, 0u);
  EXPECT_TRUE(glb.bin.empty());
}

TEST(Gltf, ReadingBackGivesTheSameSkeletonAndMotion) {
  const Written w;
  for (const bool binary : {false, true}) {
    const std::string path = testing::TempDir() + (binary ? "roundtrip.glb" : "roundtrip.gltf");
    GltfWriteOptions o;
    o.binary = binary;
    writeGltf(w.task.skeleton(), w.clip, &w.task.world().scene(), path, o);
    const GltfAnimation back = readGltf(path);
    EXPECT_TRUE(back.animated);
    const Skeleton& s = w.task.skeleton();
    ASSERT_EQ(back.skeleton.jointCount(), s.jointCount());
    ASSERT_EQ(back.clip.frameCount(), w.clip.frameCount());
    EXPECT_NEAR(back.clip.frameTime(), w.clip.frameTime(), 1e-6f);
    const std::vector<glm::vec3> ours = worldPositions(s, w.clip), theirs = worldPositions(back.skeleton, back.clip);
    for (int j = 0; j < s.jointCount(); ++j) {
      const int k = back.skeleton.find(s.name(j));
      ASSERT_GE(k, 0) << s.name(j);
      for (int f = 0; f < w.clip.frameCount(); ++f) {
        ASSERT_LT(glm::distance(ours[f * s.jointCount() + j], theirs[f * s.jointCount() + k]), 1e-5f) << s.name(j) << " frame " << f;
      }
    }
  }
}

TEST(Gltf, AFileThatIsNotASkinnedAnimationSaysWhatIsMissing) {
  const std::string path = testing::TempDir() + "plain.gltf";
  std::ofstream(path) << R"({"asset": {"version": "2.0"}, "nodes": [{"name": "box"}], "scenes": [{"nodes": [0]}]})";
  try {
    readGltf(path);
    ADD_FAILURE() << "accepted a glTF without a skin";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": expected a skin with joints (a skinned skeleton), found none"), std::string::npos) << e.what();
  }
  const std::string bad = testing::TempDir() + "bad.gltf";
  std::ofstream(bad) << "{ not json";
  EXPECT_THROW(readGltf(bad), InputError);
}

}  // namespace
}  // namespace kine::formats
