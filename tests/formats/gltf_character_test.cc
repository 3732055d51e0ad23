// Writing a motion onto the user's own character (formats/gltf_character.h), checked against
// truths independent of the writer: the fixture character comes from a Python generator
// (tests/data/character/make_character.py), the files written are decoded here by hand (GLB
// chunks, base64, accessors with their strides) and compared with the originals, Assimp plays
// the animations, and the generator's own PNG bytes are what the image must still hold.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cstring>
#include <random>
#include <set>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/bvh.h"
#include "formats/gltf.h"
#include "formats/gltf_character.h"
#include "formats/input_error.h"
#include "kine/biped.h"
#include "kine/ik.h"
#include "kine/rig/biped_names.h"
#include "kine/rig/retarget.h"
#include "learn/bake.h"
#include "learn/door_task.h"
#include "kine/rig/roles.h"
#include "tests/base64_text.h"
#include "tests/formats/assimp_world.h"

namespace kine::formats {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCharacter = std::string(KINE_TEST_DATA) + "/character/";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using kine_test::base64Decoded;

// A glTF as its JSON and its buffers' bytes, decoded here (GLB chunks, data URIs, files).
struct Decoded {
  json doc;
  std::vector<std::string> buffers;
};

Decoded decode(const std::string& path) {
  Decoded d;
  const std::string bytes = slurp(path);
  std::string bin;
  if (bytes.compare(0, 4, "glTF") == 0) {
    std::uint32_t jsonLength = 0, binLength = 0;
    std::memcpy(&jsonLength, bytes.data() + 12, 4);
    d.doc = json::parse(bytes.substr(20, jsonLength));
    const std::size_t binChunk = 20 + jsonLength;
    if (binChunk + 8 <= bytes.size()) {
      std::memcpy(&binLength, bytes.data() + binChunk, 4);
      bin = bytes.substr(binChunk + 8, binLength);
    }
  } else {
    d.doc = json::parse(bytes);
  }
  for (const json& b : d.doc.value("buffers", json::array())) {
    std::string data;
    if (!b.contains("uri")) {
      data = bin;
    } else {
      const std::string uri = b["uri"];
      data = uri.rfind("data:", 0) == 0 ? base64Decoded(uri.substr(uri.find(',') + 1))
                                         : slurp((fs::path(path).parent_path() / uri).string());
    }
    EXPECT_GE(data.size(), b["byteLength"].get<std::size_t>()) << path;
    data.resize(b["byteLength"].get<std::size_t>());
    d.buffers.push_back(data);
  }
  return d;
}

// An accessor's elements, each as its bytes (the view's stride followed), with its header.
struct AccessorData {
  json header;  // componentType, count, type, normalized, min, max
  std::vector<std::string> elements;
};

AccessorData accessorData(const Decoded& d, int index) {
  const json& a = d.doc["accessors"][index];
  AccessorData out;
  for (const char* key : {"componentType", "count", "type", "normalized", "min", "max", "sparse"}) {
    if (a.contains(key)) out.header[key] = a[key];
  }
  if (!a.contains("bufferView")) return out;
  const json& v = d.doc["bufferViews"][a["bufferView"].get<int>()];
  const int components = std::map<std::string, int>{{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}}
      .at(a["type"].get<std::string>());
  const int size = std::map<int, int>{{5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}, {5125, 4}, {5126, 4}}.at(a["componentType"].get<int>());
  const std::size_t element = static_cast<std::size_t>(components) * size;
  const std::size_t stride = v.value("byteStride", element);
  const std::size_t start = v.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
  const std::string& buffer = d.buffers[v["buffer"].get<int>()];
  for (std::size_t i = 0; i < a["count"].get<std::size_t>(); ++i) out.elements.push_back(buffer.substr(start + i * stride, element));
  return out;
}

std::string imageBytes(const Decoded& d, int index) {
  const json& image = d.doc["images"][index];
  if (image.contains("uri")) {
    const std::string uri = image["uri"];
    EXPECT_EQ(uri.rfind("data:", 0), 0u);
    return base64Decoded(uri.substr(uri.find(',') + 1));
  }
  const json& v = d.doc["bufferViews"][image["bufferView"].get<int>()];
  return d.buffers[v["buffer"].get<int>()].substr(v.value("byteOffset", std::size_t{0}), v["byteLength"].get<std::size_t>());
}

// The JSON of an object with the spec's defaults made explicit (tinygltf writes some, drops
// others), and its accessor indices replaced by the accessors' decoded data.
json normalised(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = normalised(it.value());
    return out;
  }
  if (j.is_array()) {
    for (json& e : j) e = normalised(e);
  }
  return j;
}

json meshJson(const Decoded& d, json mesh) {
  for (json& p : mesh["primitives"]) {
    if (!p.contains("mode")) p["mode"] = 4;
    for (auto it = p["attributes"].begin(); it != p["attributes"].end(); ++it) {
      const AccessorData a = accessorData(d, it.value().get<int>());
      it.value() = {{"header", a.header}, {"elements", a.elements}};
    }
    if (p.contains("indices")) {
      const AccessorData a = accessorData(d, p["indices"].get<int>());
      p["indices"] = {{"header", a.header}, {"elements", a.elements}};
    }
  }
  return mesh;
}

json animationJson(const Decoded& d, json anim) {
  for (json& s : anim["samplers"]) {
    if (!s.contains("interpolation")) s["interpolation"] = "LINEAR";
    for (const char* key : {"input", "output"}) {
      const AccessorData a = accessorData(d, s[key].get<int>());
      s[key] = {{"header", a.header}, {"elements", a.elements}};
    }
  }
  return anim;
}

json skinJson(const Decoded& d, json skin) {
  if (skin.contains("inverseBindMatrices")) {
    const AccessorData a = accessorData(d, skin["inverseBindMatrices"].get<int>());
    skin["inverseBindMatrices"] = {{"header", a.header}, {"elements", a.elements}};
  }
  return skin;
}

// A motion of the character's own skeleton: every joint turning by its own seeded amount, the
// hips walking forward 0.6 m and bobbing.
MotionClip characterMotion(const Skeleton& s, std::uint32_t seed) {
  RawClip raw = makeRestClip(s, 31, 1.0f / 30.0f);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<glm::vec3> axes(s.jointCount());
  for (glm::vec3& a : axes) a = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.0f, 0.0f, 1e-3f));
  for (int f = 0; f < raw.frames; ++f) {
    const float t = static_cast<float>(f) / static_cast<float>(raw.frames - 1);
    for (int j = 0; j < s.jointCount(); ++j) raw.rotation(f, j) = s.restRotation(j) * glm::angleAxis(0.6f * t, axes[j]);
    raw.translation(f, 0) = s.restOffset(0) + glm::vec3(0.0f, 0.03f * std::sin(6.0f * t), 0.6f * t);
  }
  return buildClip(s, std::move(raw));
}

struct Fixture {
  std::string name;  // textured_character.glb or .gltf
  std::string ext;
};

class CharacterRoundTrip : public testing::TestWithParam<Fixture> {
 protected:
  void SetUp() override {
    in_ = kCharacter + GetParam().name;
    dir_ = fs::path(testing::TempDir()) / ("kine_character_" + std::to_string(::getpid()) + "_" + GetParam().ext);
    fs::create_directories(dir_);
    out_ = (dir_ / ("out." + GetParam().ext)).string();
    rig_ = readGltf(in_);
    clip_ = characterMotion(rig_.skeleton, 7);
    CharacterAnimationOptions o;
    o.name = "open door";
    writeCharacterAnimation(in_, rig_, clip_, out_, o);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string in_, out_;
  fs::path dir_;
  GltfAnimation rig_;
  MotionClip clip_;
};

// Every object of the character `in` kept in `out`, its accessors' decoded data the same.
void expectKept(const std::string& in, const std::string& out) {
  SCOPED_TRACE(in + " -> " + out);
  const Decoded a = decode(in), b = decode(out);
  for (const char* key : {"asset", "scene", "scenes", "nodes", "materials", "textures", "samplers", "cameras", "extensions", "extensionsUsed"}) {
    EXPECT_EQ(normalised(a.doc.value(key, json())), normalised(b.doc.value(key, json()))) << key;
  }
  ASSERT_EQ(a.doc["meshes"].size(), b.doc["meshes"].size());
  for (std::size_t k = 0; k < a.doc["meshes"].size(); ++k) {
    EXPECT_EQ(normalised(meshJson(a, a.doc["meshes"][k])), normalised(meshJson(b, b.doc["meshes"][k]))) << "mesh " << k;
  }
  ASSERT_EQ(a.doc["skins"].size(), b.doc["skins"].size());
  for (std::size_t k = 0; k < a.doc["skins"].size(); ++k) {
    EXPECT_EQ(normalised(skinJson(a, a.doc["skins"][k])), normalised(skinJson(b, b.doc["skins"][k]))) << "skin " << k;
  }
  ASSERT_EQ(a.doc["animations"].size() + 1, b.doc["animations"].size());
  for (std::size_t k = 0; k < a.doc["animations"].size(); ++k) {
    EXPECT_EQ(normalised(animationJson(a, a.doc["animations"][k])), normalised(animationJson(b, b.doc["animations"][k]))) << "animation " << k;
  }
  EXPECT_EQ(b.doc["animations"].back()["name"], "open door");
  // The image: the very PNG bytes the generator wrote, in its buffer view or data URI as before.
  const json truth = json::parse(slurp(kCharacter + "textured_character.truth.json"));
  const std::string png = base64Decoded(truth["image_png_base64"].get<std::string>());
  ASSERT_EQ(b.doc["images"].size(), 1u);
  // Where it was (a buffer view, a data URI), except that a GLB holds it in a buffer view.
  const bool glb = fs::path(out).extension() == ".glb";
  EXPECT_EQ(a.doc["images"][0].contains("bufferView") || glb, b.doc["images"][0].contains("bufferView"));
  EXPECT_EQ(imageBytes(a, 0), png);
  EXPECT_EQ(imageBytes(b, 0), png);
  EXPECT_EQ(b.doc["images"][0]["name"], "skin");
  // A .gltf has one external buffer beside it; a GLB one BIN chunk.
  ASSERT_EQ(b.doc["buffers"].size(), 1u);
  if (fs::path(out).extension() == ".gltf") EXPECT_EQ(b.doc["buffers"][0]["uri"], fs::path(out).stem().string() + ".bin");
  else EXPECT_FALSE(b.doc["buffers"][0].contains("uri"));
}

TEST_P(CharacterRoundTrip, EveryOriginalObjectIsKeptWithItsDecodedData) { expectKept(in_, out_); }

// The output's extension chooses the container: a GLB from the .gltf, a .gltf from the GLB.
TEST_P(CharacterRoundTrip, TheOtherContainerKeepsEverythingToo) {
  const std::string other = (dir_ / (GetParam().ext == "glb" ? "other.gltf" : "other.glb")).string();
  CharacterAnimationOptions o;
  o.name = "open door";
  writeCharacterAnimation(in_, rig_, clip_, other, o);
  expectKept(in_, other);
}

TEST_P(CharacterRoundTrip, NewAnimationViewsAndKeysAreWhatTheValidatorAsks) {
  const Decoded b = decode(out_);
  const json& anim = b.doc["animations"].back();
  std::set<int> nodes;
  for (const json& c : anim["channels"]) {
    if (c["target"]["path"] == "rotation") nodes.insert(c["target"]["node"].get<int>());
  }
  EXPECT_EQ(nodes.size(), static_cast<std::size_t>(rig_.skeleton.jointCount())) << "a rotation channel on every joint node";
  for (const json& s : anim["samplers"]) {
    for (const char* key : {"input", "output"}) {
      const json& a = b.doc["accessors"][s[key].get<int>()];
      const json& v = b.doc["bufferViews"][a["bufferView"].get<int>()];
      EXPECT_FALSE(v.contains("byteStride"));
      EXPECT_FALSE(v.contains("target"));
      EXPECT_EQ(v.value("byteOffset", 0) % 4, 0);
    }
    const AccessorData times = accessorData(b, s["input"].get<int>());
    float lo = 1e30f, hi = -1e30f, previous = -1.0f;
    for (const std::string& e : times.elements) {
      float t;
      std::memcpy(&t, e.data(), 4);
      EXPECT_GT(t, previous);
      previous = t;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    EXPECT_EQ(times.header["min"][0].get<double>(), static_cast<double>(lo));
    EXPECT_EQ(times.header["max"][0].get<double>(), static_cast<double>(hi));
    EXPECT_EQ(lo, 0.0f);
  }
  for (std::size_t c = 0; c < anim["channels"].size(); ++c) {
    if (anim["channels"][c]["target"]["path"] != "rotation") continue;
    const AccessorData q = accessorData(b, anim["samplers"][anim["channels"][c]["sampler"].get<int>()]["output"].get<int>());
    glm::vec4 previous(0.0f);
    for (std::size_t k = 0; k < q.elements.size(); ++k) {
      glm::vec4 v;
      std::memcpy(&v, q.elements[k].data(), 16);
      EXPECT_NEAR(glm::length(v), 1.0f, 1e-6f);
      if (k) {
        EXPECT_GT(glm::dot(v, previous), 0.0f) << "the sign stays continuous";
      }
      previous = v;
    }
  }
}

// Assimp plays the new animation: every joint node (the right hand above all) where kine's FK
// of the clip puts it, within 1 mm.
TEST_P(CharacterRoundTrip, AssimpPlaysTheNewAnimationWhereKineSaysTheJointsAre) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(out_, aiProcess_ValidateDataStructure);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  unsigned index = scene->mNumAnimations;
  for (unsigned k = 0; k < scene->mNumAnimations; ++k) {
    if (std::string(scene->mAnimations[k]->mName.C_Str()) == "open door") index = k;
  }
  ASSERT_LT(index, scene->mNumAnimations);
  const auto world = test::assimpWorld(scene, clip_.frameCount(), clip_.frameTime(), false, index);
  const std::vector<glm::vec3> ours = worldPositions(rig_.skeleton, clip_);
  const Skeleton& s = rig_.skeleton;
  double worst = 0, hand = 0;
  const int rightHand = mapRoles(s).joint(Role::kHand, Side::kRight);
  ASSERT_GE(rightHand, 0);
  for (int j = 0; j < s.jointCount(); ++j) {
    const auto it = world.find(s.name(j));
    ASSERT_NE(it, world.end()) << s.name(j);
    for (int f = 0; f < clip_.frameCount(); ++f) {
      const double e = glm::distance(it->second[f], glm::dvec3(ours[static_cast<std::size_t>(f) * s.jointCount() + j]));
      worst = std::max(worst, e);
      if (j == rightHand) hand = std::max(hand, e);
    }
  }
  RecordProperty("max_joint_error_m", std::to_string(worst));
  RecordProperty("max_right_hand_error_m", std::to_string(hand));
  std::cout << "  " << GetParam().name << ": right hand within " << hand << " m of kine's FK, every joint within " << worst << " m\n";
  EXPECT_LT(hand, 1e-3);
  EXPECT_LT(worst, 1e-3);
  // The hand moved (the check is not of a still pose): over 10 cm from start to end.
  const glm::vec3 start = ours[static_cast<std::size_t>(rightHand)], end = ours[static_cast<std::size_t>(clip_.frameCount() - 1) * s.jointCount() + rightHand];
  EXPECT_GT(glm::distance(start, end), 0.1f);
}

TEST_P(CharacterRoundTrip, TheOldAnimationsPlayAsBefore) {
  Assimp::Importer before, after;
  const aiScene* a = before.ReadFile(in_, aiProcess_ValidateDataStructure);
  const aiScene* b = after.ReadFile(out_, aiProcess_ValidateDataStructure);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->mNumAnimations + 1, b->mNumAnimations);
  for (unsigned k = 0; k < a->mNumAnimations; ++k) {
    EXPECT_EQ(std::string(a->mAnimations[k]->mName.C_Str()), std::string(b->mAnimations[k]->mName.C_Str()));
    const auto wa = test::assimpWorld(a, 21, 0.05, true, k), wb = test::assimpWorld(b, 21, 0.05, true, k);
    ASSERT_EQ(wa.size(), wb.size());
    for (const auto& [node, positions] : wa) {
      const auto it = wb.find(node);
      ASSERT_NE(it, wb.end()) << node;
      for (std::size_t f = 0; f < positions.size(); ++f) EXPECT_LT(glm::distance(positions[f], it->second[f]), 1e-7) << node << " frame " << f;
    }
  }
}

TEST_P(CharacterRoundTrip, KineReadsTheNewAnimationBackByName) {
  GltfReadOptions o;
  o.animation_name = "open door";
  const GltfAnimation back = readGltf(out_, o);
  ASSERT_EQ(back.skeleton.jointCount(), rig_.skeleton.jointCount());
  ASSERT_EQ(back.clip.frameCount(), clip_.frameCount());
  const std::vector<glm::vec3> a = worldPositions(rig_.skeleton, clip_), b = worldPositions(back.skeleton, back.clip);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LT(glm::distance(a[i], b[i]), 1e-4f) << i;
}

TEST_P(CharacterRoundTrip, ReplacingAnAnimationKeepsItsPlaceAndTheOthers) {
  const std::string again = (dir_ / ("again." + GetParam().ext)).string();
  CharacterAnimationOptions o;
  o.name = "Idle";
  o.replace = true;
  writeCharacterAnimation(in_, rig_, clip_, again, o);
  const Decoded a = decode(in_), b = decode(again);
  ASSERT_EQ(a.doc["animations"].size(), b.doc["animations"].size());
  EXPECT_EQ(b.doc["animations"][0]["name"], "Idle");
  EXPECT_EQ(b.doc["animations"][0]["channels"].size(), static_cast<std::size_t>(rig_.skeleton.jointCount()) + 1);
  EXPECT_EQ(normalised(animationJson(a, a.doc["animations"][1])), normalised(animationJson(b, b.doc["animations"][1])));
}

TEST_P(CharacterRoundTrip, NamesThatClashOrAreMissingAreRefusedAndNothingIsWritten) {
  const std::string bad = (dir_ / ("bad." + GetParam().ext)).string();
  CharacterAnimationOptions clash;
  clash.name = "Wave";
  try {
    writeCharacterAnimation(in_, rig_, clip_, bad, clash);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Wave' already there"), std::string::npos) << e.what();
  }
  CharacterAnimationOptions missing;
  missing.name = "Run";
  missing.replace = true;
  try {
    writeCharacterAnimation(in_, rig_, clip_, bad, missing);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found only 'Idle', 'Wave'"), std::string::npos) << e.what();
  }
  CharacterAnimationOptions fine;
  fine.name = "x";
  EXPECT_THROW(writeCharacterAnimation(in_, rig_, clip_, (dir_ / "x.fbx").string(), fine), std::invalid_argument);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(dir_ / "bad.bin"));
}

INSTANTIATE_TEST_SUITE_P(Containers, CharacterRoundTrip,
                         testing::Values(Fixture{"textured_character.glb", "glb"}, Fixture{"textured_character.gltf", "gltf"}),
                         [](const testing::TestParamInfo<Fixture>& i) { return i.param.ext; });

// A motion from elsewhere (a walk in the shape of Bandai Namco's BVH files) retargeted by role onto the character and written
// into it: Assimp's right hand is where kine's FK of the retargeted clip says.
TEST(CharacterRetarget, ABvhMotionOnTheCharacterPlaysWhereKineSays) {
  const BvhFile r = parseBvh(slurp(std::string(KINE_TEST_DATA) + "/world/bandai_like.bvh"), "bandai_like.bvh");
  const BvhAnimation source = toAnimation(r, {});
  const GltfAnimation rig = readGltf(kCharacter + "textured_character.glb");
  const RoleMap sourceRoles = mapRoles(source.skeleton), targetRoles = mapRoles(rig.skeleton);
  RetargetOptions ro;
  ro.motion_joint = rootMotionJoint(rig.skeleton, targetRoles, &rig.clip);
  const MotionClip clip = retargetClip(source.skeleton, sourceRoles, source.clip, rig.skeleton, targetRoles, ro);
  const fs::path out = fs::path(testing::TempDir()) / ("kine_character_bvh_" + std::to_string(::getpid()) + ".glb");
  CharacterAnimationOptions o;
  o.name = "cmu";
  writeCharacterAnimation(kCharacter + "textured_character.glb", rig, clip, out.string(), o);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(out.string(), aiProcess_ValidateDataStructure);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 3u);
  const auto world = test::assimpWorld(scene, clip.frameCount(), clip.frameTime(), false, 2);
  const std::vector<glm::vec3> ours = worldPositions(rig.skeleton, clip);
  const int hand = targetRoles.joint(Role::kHand, Side::kRight);
  double worst = 0;
  for (int f = 0; f < clip.frameCount(); ++f) {
    worst = std::max(worst, glm::distance(world.at(rig.skeleton.name(hand))[f], glm::dvec3(ours[static_cast<std::size_t>(f) * rig.skeleton.jointCount() + hand])));
  }
  std::cout << "  bandai_like.bvh (a walk) on the character: right hand within " << worst << " m of kine's FK over " << clip.frameCount() << " frames\n";
  EXPECT_LT(worst, 1e-3);
  fs::remove(out);
}

// --with-scene: the door action retargeted onto the character with its hand kept on the knob,
// and the door scene added. Assimp (independent) finds the knob where kine's scene has it, the
// character's hand on it at the touch, and the door swung open by the end.
TEST(CharacterWithScene, TheHandMeetsTheKnobWhereTheSceneIsAdded) {
  const learn::DoorTask task(makeBiped(), learn::DoorTaskOptions{});
  const learn::TrainingResult trained = learn::train(task, learn::TrainingOptions{});
  ASSERT_TRUE(trained.solved);
  learn::BakeReport bake;
  const MotionClip baked = learn::bakeSolution(task, trained.solution, {}, &bake);
  ASSERT_GE(bake.touch_frame, 0);
  Pose pose(task.skeleton());
  poseAtFrame(task.skeleton(), baked, bake.touch_frame, pose);
  const glm::vec3 touch = pose.world[task.arm().end].translation;
  const Side side = task.arm().end == armChain(task.skeleton(), Side::kLeft).end ? Side::kLeft : Side::kRight;
  ContactOptions contacts;
  contacts.hands.push_back({side, bake.touch_frame, bake.door_open_frame, touch});

  const GltfAnimation rig = readGltf(kCharacter + "textured_character.glb");
  const RoleMap targetRoles = mapRoles(rig.skeleton);
  RetargetOptions ro;
  ro.motion_joint = rootMotionJoint(rig.skeleton, targetRoles, &rig.clip);
  ro.contacts = &contacts;
  RetargetReport report;
  const MotionClip clip = retargetClip(task.skeleton(), mapRoles(task.skeleton()), baked, rig.skeleton, targetRoles, ro, &report);
  ASSERT_LT(report.max_hand_error_m, 0.02f);
  const fs::path out = fs::path(testing::TempDir()) / ("kine_character_scene_" + std::to_string(::getpid()) + ".glb");
  CharacterAnimationOptions o;
  o.name = "open door";
  o.scene = &task.world().scene();
  writeCharacterAnimation(kCharacter + "textured_character.glb", rig, clip, out.string(), o);

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(out.string(), aiProcess_ValidateDataStructure);
  ASSERT_TRUE(scene) << importer.GetErrorString();
  unsigned index = scene->mNumAnimations;
  for (unsigned k = 0; k < scene->mNumAnimations; ++k) {
    if (std::string(scene->mAnimations[k]->mName.C_Str()) == "open door") index = k;
  }
  ASSERT_LT(index, scene->mNumAnimations);
  const auto world = test::assimpWorld(scene, clip.frameCount(), clip.frameTime(), false, index);
  glm::vec3 knob(0.0f);
  for (const SceneObject& obj : task.world().scene().objects) {
    if (obj.name == "knob") knob = obj.box.center;
  }
  ASSERT_TRUE(world.count("knob"));
  // Closed at the start: the knob where kine's scene has it.
  EXPECT_LT(glm::distance(world.at("knob")[0], glm::dvec3(knob)), 1e-5);
  // At the touch the character's hand joint (the wrist) is where the Biped's was, so it stands
  // off the knob as the Biped's did (its palm on the knob), within the 2 cm promise.
  const int hand = targetRoles.joint(Role::kHand, side);
  const glm::dvec3 handAtTouch = world.at(rig.skeleton.name(hand))[bake.touch_frame];
  EXPECT_LT(glm::distance(handAtTouch, glm::dvec3(touch)), 0.02);
  EXPECT_NEAR(glm::distance(handAtTouch, world.at("knob")[bake.touch_frame]), glm::distance(glm::dvec3(touch), glm::dvec3(knob)), 0.02);
  // The door swings: by the end the knob has moved with it.
  EXPECT_GT(glm::distance(world.at("knob")[clip.frameCount() - 1], glm::dvec3(knob)), 0.2);
  fs::remove(out);
}

}  // namespace
}  // namespace kine::formats
