// GltfScenePose against independent truths: kine's own FK body boxes and door box for a clip
// it exported, readGltf's joint world transforms for a Blender-shaped file, the texels the
// character fixture's generator painted (computed here from its JSON and .bin), hand-made
// files for the sampler and primitive modes, and hostile files that must be InputErrors.
#include "formats/gltf_pose.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/gltf.h"
#include "tests/formats/base64.h"
#include "kine/biped.h"
#include "kine/collision_world.h"
#include "kine/fk.h"
#include "kine/motion_clip.h"
#include "kine/scene.h"
#include "learn/door_scene.h"

#ifndef KINE_TEST_DATA
#error "KINE_TEST_DATA must name tests/data"
#endif

namespace kine::formats {
namespace {

using nlohmann::json;
const std::string kData = KINE_TEST_DATA;

std::string tempDir() {
  const std::string dir = testing::TempDir() + "gltf_pose_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& bytes) {
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

float nearest(const glm::vec3& p, const std::vector<glm::vec3>& points) {
  float best = std::numeric_limits<float>::max();
  for (const glm::vec3& q : points) best = std::min(best, glm::distance(p, q));
  return best;
}

std::vector<glm::vec3> verticesOf(const GltfScenePose& pose, const std::vector<PosedTriangle>& tris, const std::string& node) {
  std::vector<glm::vec3> out;
  for (const PosedTriangle& t : tris) {
    if (pose.nodeName(t.node) == node) out.insert(out.end(), {t.p[0], t.p[1], t.p[2]});
  }
  return out;
}

// ---------- kine's own export: the body boxes and the door ----------

TEST(GltfPose, KineExportMatchesFkBodyBoxesAndTheDoorHinge) {
  const Skeleton s = makeBiped();
  const Scene scene = learn::makeDoorScene();
  const int frames = 5;
  const float frameTime = 0.25f;
  RawClip raw = makeRestClip(s, frames, frameTime, static_cast<int>(scene.hinges.size()));
  const int upperArm = s.find("Bip01 L UpperArm"), forearm = s.find("Bip01 R Forearm"), spine = s.find("Bip01 Spine"), thigh = s.find("Bip01 L Thigh");
  ASSERT_GE(upperArm, 0);
  ASSERT_GE(forearm, 0);
  ASSERT_GE(spine, 0);
  ASSERT_GE(thigh, 0);
  for (int f = 0; f < frames; ++f) {
    const float a = 0.3f * static_cast<float>(f);
    raw.rotation(f, upperArm) = glm::angleAxis(a, glm::vec3(0, 0, 1)) * glm::angleAxis(0.5f * a, glm::vec3(1, 0, 0));
    raw.rotation(f, forearm) = glm::angleAxis(-a, glm::vec3(0, 1, 0));
    raw.rotation(f, spine) = glm::angleAxis(0.2f * a, glm::normalize(glm::vec3(1, 1, 0)));
    raw.rotation(f, thigh) = glm::angleAxis(-0.4f * a, glm::vec3(1, 0, 0));
    raw.rotation(f, 0) = glm::angleAxis(0.1f * a, glm::vec3(0, 1, 0));
    raw.translation(f, 0) += glm::vec3(0.02f * f, 0.0f, 0.1f * f);
    raw.hinge(f, 0) = 0.25f * a;
  }
  const MotionClip clip = buildClip(s, raw);
  const std::string path = tempDir() + "/biped.glb";
  GltfWriteOptions options;
  options.binary = true;
  writeGltf(s, clip, &scene, path, options);

  const GltfScenePose pose(path);
  EXPECT_NEAR(pose.startTime(), 0.0, 1e-9);
  EXPECT_NEAR(pose.duration(), (frames - 1) * frameTime, 1e-6);
  const CollisionWorld world(s, scene);
  CollisionState state(world);
  Pose fk(s);
  std::vector<PosedTriangle> tris;
  const int door = scene.findObject("door");
  ASSERT_GE(door, 0);
  for (int f = 0; f < frames; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    poseAtFrame(s, clip, f, fk);
    updateBodyBoxes(world, fk, state);
    pose.trianglesAt(f * static_cast<double>(frameTime), tris);
    ASSERT_EQ(tris.size(), pose.triangleCount());
    std::vector<glm::vec3> boxCorners;
    for (const Obb& b : state.body) {
      glm::vec3 c[8];
      corners(b, c);
      boxCorners.insert(boxCorners.end(), c, c + 8);
    }
    const std::vector<glm::vec3> body = verticesOf(pose, tris, "body");
    ASSERT_EQ(body.size(), state.body.size() * 36);  // 12 triangles a box
    for (const glm::vec3& c : boxCorners) EXPECT_LT(nearest(c, body), 1e-4f);
    for (const glm::vec3& v : body) EXPECT_LT(nearest(v, boxCorners), 1e-4f);

    const float hinge[1] = {clip.hinge(f, 0)};
    glm::vec3 dc[8];
    corners(worldBox(scene, door, hinge), dc);
    const std::vector<glm::vec3> doorCorners(dc, dc + 8);
    const std::vector<glm::vec3> doorTris = verticesOf(pose, tris, "door");
    ASSERT_EQ(doorTris.size(), 36u);
    for (const glm::vec3& c : doorCorners) EXPECT_LT(nearest(c, doorTris), 1e-4f);
    for (const glm::vec3& v : doorTris) EXPECT_LT(nearest(v, doorCorners), 1e-4f);
    // Counter-clockwise seen from outside: each face normal points away from the box centre.
    const glm::vec3 centre = worldBox(scene, door, hinge).center;
    for (const PosedTriangle& t : tris) {
      if (pose.nodeName(t.node) != "door") continue;
      const glm::vec3 n = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
      EXPECT_GT(glm::dot(n, (t.p[0] + t.p[1] + t.p[2]) / 3.0f - centre), 0.0f);
    }
  }
  // Halfway between frames: the slerped rotations and lerped translations kine samples.
  const float mid = 1.5f * frameTime;
  sampleClip(s, clip, mid, fk);
  updateBodyBoxes(world, fk, state);
  pose.trianglesAt(mid, tris);
  const std::vector<glm::vec3> body = verticesOf(pose, tris, "body");
  for (const Obb& b : state.body) {
    glm::vec3 c[8];
    corners(b, c);
    for (const glm::vec3& p : c) EXPECT_LT(nearest(p, body), 1e-4f);
  }
  // Past the last key: clamped.
  std::vector<PosedTriangle> late, last;
  pose.trianglesAt(100.0, late);
  pose.trianglesAt((frames - 1) * static_cast<double>(frameTime), last);
  ASSERT_EQ(late.size(), last.size());
  for (std::size_t i = 0; i < late.size(); ++i) EXPECT_LT(glm::distance(late[i].p[0], last[i].p[0]), 1e-6f);
}

// ---------- Blender's shape: a vertex bound to a joint follows it ----------

TEST(GltfPose, BlenderLikeSkinnedVerticesFollowTheirJointsAsReadGltfPlacesThem) {
  const std::string path = kData + "/world/blender_like.gltf";
  const GltfAnimation a = readGltf(path);
  const json truth = json::parse(readBytes(kData + "/world/blender_like.truth.json"));
  const GltfScenePose pose(path);
  EXPECT_NEAR(pose.duration(), 8.0 / 24.0, 1e-6);
  // The body mesh's triangle: vertex 0 (0,0,0) and 2 on the hips (joint 0), vertex 1 (0.1,0,0)
  // on the last joint, in armature space (centimetres, Z up) under the armature's -90 X, 0.01.
  const glm::quat armature = glm::angleAxis(-std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  auto bind = [&](const glm::vec3& v) { return armature * (0.01f * v); };
  const auto names = truth["joints"].get<std::vector<std::string>>();
  const int lastJoint = static_cast<int>(names.size()) - 1;
  struct Bound {
    int vertex;
    glm::vec3 position;
    int joint;  // in the file's skin
  };
  const Bound bound[] = {{0, {0, 0, 0}, 0}, {1, {0.1f, 0, 0}, lastJoint}, {2, {0, 0.1f, 0}, 0}};
  Pose fk(a.skeleton);
  std::vector<PosedTriangle> tris;
  for (int f = 0; f < a.clip.frameCount(); f += 2) {
    SCOPED_TRACE("frame " + std::to_string(f));
    poseAtFrame(a.skeleton, a.clip, f, fk);
    pose.trianglesAt(f * static_cast<double>(a.clip.frameTime()), tris);
    const PosedTriangle* body = nullptr;
    for (const PosedTriangle& t : tris) {
      if (pose.nodeName(t.node) == "Body") body = &t;
    }
    ASSERT_NE(body, nullptr);
    for (const Bound& b : bound) {
      const int j = a.skeleton.find(names[b.joint]);
      ASSERT_GE(j, 0) << names[b.joint];
      const auto& rest = truth["rest_world"][b.joint];
      const glm::vec3 restWorld(rest[0].get<float>(), rest[1].get<float>(), rest[2].get<float>());
      // The joint's rest rotation is the armature's; the vertex keeps its offset in the joint's frame.
      const glm::vec3 local = glm::inverse(armature) * (bind(b.position) - restWorld);
      const glm::vec3 expected = fk.world[j].apply(local);
      EXPECT_LT(glm::distance(body->p[b.vertex], expected), 1e-5f) << "vertex " << b.vertex;
    }
  }
}

// ---------- the textured character: texels at the centroid UVs ----------

float srgb(int c) {
  const double x = c / 255.0;
  return static_cast<float>(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

TEST(GltfPose, TexturedCharacterSamplesTheCheckerAtCentroidUvs) {
  // Truth from the JSON and .bin, read here without tinygltf: the body's indices and UVs.
  const json doc = json::parse(readBytes(kData + "/character/textured_character.gltf"));
  const std::string bin = readBytes(kData + "/character/textured_character.bin");
  auto accessorBytes = [&](int index, std::size_t element) {
    const json& acc = doc["accessors"][index];
    const json& view = doc["bufferViews"][acc["bufferView"].get<int>()];
    const std::size_t offset = view.value("byteOffset", 0) + acc.value("byteOffset", 0);
    return std::make_pair(bin.data() + offset, acc["count"].get<std::size_t>() * element);
  };
  int bodyMesh = -1;
  for (std::size_t k = 0; k < doc["meshes"].size(); ++k) {
    if (doc["meshes"][k]["name"] == "Body") bodyMesh = static_cast<int>(k);
  }
  ASSERT_GE(bodyMesh, 0);
  const json& prim = doc["meshes"][bodyMesh]["primitives"][0];
  const auto [ib, ibytes] = accessorBytes(prim["indices"].get<int>(), 2);
  const auto [ub, ubytes] = accessorBytes(prim["attributes"]["TEXCOORD_0"].get<int>(), 8);
  std::vector<std::uint16_t> indices(ibytes / 2);
  std::memcpy(indices.data(), ib, ibytes);
  std::vector<float> uv(ubytes / 4);
  std::memcpy(uv.data(), ub, ubytes);
  // make_character.py: a 4x4 checker, (x + y) odd (200, 60, 40), even (240, 220, 180).
  const glm::vec3 red(srgb(200), srgb(60), srgb(40)), cream(srgb(240), srgb(220), srgb(180));
  std::vector<glm::vec3> expected;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    double u = 0, v = 0;
    for (int k = 0; k < 3; ++k) {
      u += uv[2 * indices[t + k]] / 3.0;
      v += uv[2 * indices[t + k] + 1] / 3.0;
    }
    const int x = static_cast<int>(std::floor(u * 4)) % 4, y = static_cast<int>(std::floor(v * 4)) % 4;
    expected.push_back((x + y) % 2 ? red : cream);
  }

  for (const char* file : {"textured_character.glb", "textured_character.gltf"}) {
    SCOPED_TRACE(file);
    const GltfScenePose pose(kData + "/character/" + file);
    std::vector<PosedTriangle> tris;
    pose.trianglesAt(0.0, tris);
    std::vector<glm::vec3> body, hair;
    for (const PosedTriangle& t : tris) {
      if (pose.nodeName(t.node) == "Body") body.push_back(t.colour);
      if (pose.nodeName(t.node) == "Hair") hair.push_back(t.colour);
    }
    ASSERT_EQ(body.size(), expected.size());
    int reds = 0;
    for (std::size_t i = 0; i < body.size(); ++i) {
      EXPECT_LT(glm::distance(body[i], expected[i]), 1e-5f) << "triangle " << i;
      reds += expected[i] == red;
    }
    EXPECT_GT(reds, 0);
    EXPECT_LT(reds, static_cast<int>(body.size()));
    ASSERT_FALSE(hair.empty());
    for (const glm::vec3& c : hair) EXPECT_LT(glm::distance(c, glm::vec3(0.2f, 0.1f, 0.05f)), 1e-6f);  // factor only
  }
  // Animations by name; a missing name lists those the file has.
  EXPECT_NEAR(GltfScenePose(kData + "/character/textured_character.glb", {0, "Wave"}).duration(), 1.0, 1e-6);
  try {
    GltfScenePose(kData + "/character/textured_character.glb", {0, "Run"});
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Idle', 'Wave'"), std::string::npos) << e.what();
  }
}

// ---------- hand-made files: samplers, modes, hostile input ----------

using kine_test::base64;

struct Buffer {
  std::string bytes;
  json views = json::array(), accessors = json::array();
  int add(const void* data, std::size_t size, int componentType, std::size_t count, const char* type) {
    while (bytes.size() % 4) bytes += '\0';
    const std::size_t offset = bytes.size();
    bytes.append(static_cast<const char*>(data), size);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return static_cast<int>(accessors.size()) - 1;
  }
  int floats(const std::vector<float>& v, std::size_t per, const char* type) { return add(v.data(), v.size() * 4, 5126, v.size() / per, type); }
};

// A rigid triangle under node "spin" (turning 90 degrees about Z over 1 s, LINEAR) and a
// skinned quad (a strip of 4 vertices) on joint "bone" (moving +2 X over 1 s, STEP).
json smallFile() {
  Buffer b;
  const int tri = b.floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, 3, "VEC3");
  const int quad = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, 3, "VEC3");
  const std::uint16_t joints[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const int jts = b.add(joints, sizeof joints, 5123, 4, "VEC4");
  const int wts = b.floats({0.5f, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0}, 4, "VEC4");  // renormalised
  const int times = b.floats({0, 1}, 1, "SCALAR");
  const float h = std::sin(std::numbers::pi_v<float> / 4), c = std::cos(std::numbers::pi_v<float> / 4);
  const int turns = b.floats({0, 0, 0, 1, 0, 0, h, c}, 4, "VEC4");
  const int moves = b.floats({0, 0, 0, 2, 0, 0}, 3, "VEC3");
  const std::uint8_t fan[5] = {0, 1, 3, 2, 0};
  const int fanIndices = b.add(fan, sizeof fan, 5121, 5, "SCALAR");
  json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {0, 1, 2}}}});
  j["nodes"] = json::array({{{"name", "spin"}, {"mesh", 0}, {"translation", {0, 0, 5}}},
                            {{"name", "bone"}},
                            {{"name", "skinned"}, {"mesh", 1}, {"skin", 0}, {"translation", {100, 0, 0}}},
                            {{"name", "unused"}, {"mesh", 0}}});
  j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", tri}}}, {"material", 0}}})}},
                             {{"primitives", json::array({{{"attributes", {{"POSITION", quad}, {"JOINTS_0", jts}, {"WEIGHTS_0", wts}}}, {"mode", 5}},
                                                          {{"attributes", {{"POSITION", quad}}}, {"mode", 1}},
                                                          {{"attributes", {{"POSITION", quad}}}, {"indices", fanIndices}, {"mode", 6}}})}}});
  j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}}}}}});
  j["skins"] = json::array({{{"joints", {1}}}});
  j["animations"] = json::array({{{"name", "move"},
                                  {"samplers", json::array({{{"input", times}, {"output", turns}}, {{"input", times}, {"output", moves}, {"interpolation", "STEP"}}})},
                                  {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                                            {{"sampler", 1}, {"target", {{"node", 1}, {"path", "translation"}}}}})}}});
  j["accessors"] = b.accessors;
  j["bufferViews"] = b.views;
  j["buffers"] = json::array({{{"byteLength", b.bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(b.bytes)}}});
  return j;
}

bool near(const glm::vec3& a, const glm::vec3& b) { return glm::distance(a, b) < 1e-5f; }

TEST(GltfPose, SamplersModesAndSkinningOnAHandMadeFile) {
  GltfScenePose pose(writeFile("small.gltf", smallFile().dump()));
  EXPECT_EQ(pose.triangleCount(), 1u + 2u + 3u);  // triangle, strip of 4, fan of 5 (lines skipped, node 3 not in the scene)
  EXPECT_DOUBLE_EQ(pose.duration(), 1.0);
  std::vector<PosedTriangle> tris;
  pose.trianglesAt(0.5, tris);
  ASSERT_EQ(tris.size(), 6u);
  // Rotated 45 degrees about Z (slerp), then moved 5 along Z.
  const glm::quat q = glm::angleAxis(std::numbers::pi_v<float> / 4, glm::vec3(0, 0, 1));
  EXPECT_TRUE(near(tris[0].p[0], q * glm::vec3(1, 0, 0) + glm::vec3(0, 0, 5)));
  EXPECT_TRUE(near(tris[0].p[2], glm::vec3(0, 0, 6)));
  EXPECT_TRUE(near(tris[0].colour, glm::vec3(0.5f, 0.25f, 1.0f)));
  EXPECT_EQ(pose.nodeName(tris[0].node), "spin");
  // STEP: the joint has not moved at 0.5 s; the skinned node's own +100 X is ignored.
  EXPECT_TRUE(near(tris[1].p[0], glm::vec3(0, 0, 0)));
  EXPECT_TRUE(near(tris[1].p[1], glm::vec3(1, 0, 0)));
  EXPECT_TRUE(near(tris[2].p[0], glm::vec3(0, 1, 0)));  // strip's odd triangle: (v2, v1, v3)
  EXPECT_TRUE(near(tris[2].p[1], glm::vec3(1, 0, 0)));
  EXPECT_TRUE(near(tris[1].colour, glm::vec3(1.0f)));   // no material: white
  pose.trianglesAt(1.0, tris);
  EXPECT_TRUE(near(tris[1].p[0], glm::vec3(2, 0, 0)));
  EXPECT_TRUE(near(tris[0].p[0], glm::vec3(0, 1, 5)));
  // The fan (0, 1, 3, 2, 0): triangles (1, 3, 0), (3, 2, 0), (2, 0, 0), the rigid node at +100 X.
  EXPECT_TRUE(near(tris[3].p[0], glm::vec3(101, 0, 0)));
  EXPECT_TRUE(near(tris[3].p[1], glm::vec3(101, 1, 0)));
  EXPECT_TRUE(near(tris[3].p[2], glm::vec3(100, 0, 0)));
  EXPECT_EQ(pose.nodeName(99), "");
  // Moves keep the pose usable; the output's capacity is reused.
  GltfScenePose moved = std::move(pose);
  const PosedTriangle* before = tris.data();
  moved.trianglesAt(0.25, tris);
  EXPECT_EQ(tris.data(), before);
}

TEST(GltfPose, HostileFilesAreInputErrors) {
  struct Case {
    const char* name;
    std::function<void(json&)> change;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"skin without joints", [](json& j) { j["skins"][0]["joints"] = json::array(); }, "expected joints in skin 0"},
      {"joint node", [](json& j) { j["skins"][0]["joints"] = {11}; }, "expected joint node indices below 4"},
      {"joints as floats", [](json& j) { j["accessors"][2]["componentType"] = 5126; }, "expected unsigned byte, short or int"},
      {"accessor past its buffer", [](json& j) { j["accessors"][0]["count"] = 1000; }, "inside buffer view"},
      {"view past its buffer", [](json& j) { j["bufferViews"][0]["byteLength"] = 1 << 20; }, "past the end"},
      {"indices of vectors", [](json& j) { j["meshes"][1]["primitives"][2]["indices"] = 0; }, "expected 1 components per element"},
      {"mesh index", [](json& j) { j["nodes"][0]["mesh"] = 7; }, "expected a mesh index below 2"},
      {"skin index", [](json& j) { j["nodes"][2]["skin"] = 3; }, "expected a skin index below 1"},
      {"material index", [](json& j) { j["meshes"][0]["primitives"][0]["material"] = 4; }, "expected a material index"},
      {"cycle", [](json& j) { j["nodes"][1]["children"] = {2}; j["nodes"][2]["children"] = {1}; }, "expected a node tree"},
      {"scene node", [](json& j) { j["scenes"][0]["nodes"] = {0, 9}; }, "expected node indices below 4 in scene 0"},
      {"a billion zeros", [](json& j) { j["accessors"][1].erase("bufferView"); j["accessors"][1]["count"] = 1000000000; }, "expected at most 60000000 elements"},
      {"primitive mode", [](json& j) { j["meshes"][0]["primitives"][0]["mode"] = 9; }, "expected a primitive mode"},
      {"animation index", [](json& j) { j["animations"][0]["channels"][0]["sampler"] = 5; }, "expected a sampler index"},
  };
  for (const Case& c : cases) {
    json j = smallFile();
    c.change(j);
    const std::string path = writeFile("hostile.gltf", j.dump());
    try {
      GltfScenePose pose(path);
      ADD_FAILURE() << c.name << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("hostile.gltf"), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

// Hostile bytes inside the buffer: the file is rewritten with a patched buffer.
json withPatchedBuffer(const std::function<void(std::string&, const json&)>& patch) {
  json j = smallFile();
  const std::string uri = j["buffers"][0]["uri"];
  const std::string encoded = uri.substr(uri.find(',') + 1);
  // Decode base64 (the encoder above's inverse).
  std::string bytes;
  unsigned v = 0;
  int bits = 0;
  for (char ch : encoded) {
    const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(k, ch);
    if (ch == '=' || !at) break;
    v = (v << 6) | static_cast<unsigned>(at - k);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((v >> bits) & 0xff);
    }
  }
  patch(bytes, j);
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
  j["buffers"][0]["byteLength"] = bytes.size();
  return j;
}

std::size_t offsetOf(const json& j, int accessor) {
  const json& a = j["accessors"][accessor];
  return j["bufferViews"][a["bufferView"].get<int>()].value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
}

TEST(GltfPose, HostileBufferValuesAreInputErrors) {
  auto expectError = [](const json& j, const std::string& expected, const char* name) {
    const std::string path = writeFile("bytes.gltf", j.dump());
    try {
      GltfScenePose pose(path);
      ADD_FAILURE() << name << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << name << ": " << e.what();
    }
  };
  expectError(withPatchedBuffer([](std::string& b, const json& j) {
                const std::uint16_t joint = 3;  // the skin has one joint; the weight is 0.5
                std::memcpy(&b[offsetOf(j, 2)], &joint, 2);
              }),
              "expected joint indices below the 1 joints of skin 0", "joint index out of range");
  expectError(withPatchedBuffer([](std::string& b, const json& j) {
                const float nan = std::numeric_limits<float>::quiet_NaN();
                std::memcpy(&b[offsetOf(j, 3) + 4], &nan, 4);
              }),
              "expected finite values in mesh 1 primitive 0 WEIGHTS_0", "weights NaN");
  expectError(withPatchedBuffer([](std::string& b, const json& j) {
                const float inf = std::numeric_limits<float>::infinity();
                std::memcpy(&b[offsetOf(j, 0)], &inf, 4);
              }),
              "expected finite values in mesh 0 primitive 0 POSITION", "position infinite");
  expectError(withPatchedBuffer([](std::string& b, const json& j) { b[offsetOf(j, 7) + 1] = 9; }), "expected indices below the 4 positions",
              "index past the vertices");
  // A zero-weight joint slot past the skin is padding, not an error.
  const json padded = withPatchedBuffer([](std::string& b, const json& j) {
    const std::uint16_t joint = 7;
    std::memcpy(&b[offsetOf(j, 2) + 2], &joint, 2);
  });
  EXPECT_NO_THROW(GltfScenePose(writeFile("padded.gltf", padded.dump())));
}

TEST(GltfPose, TruncatedFilesAreInputErrors) {
  const std::string glb = readBytes(kData + "/character/textured_character.glb");
  const std::string gltf = smallFile().dump();
  for (std::size_t cut : {std::size_t{0}, std::size_t{11}, std::size_t{24}, glb.size() / 3, glb.size() / 2, glb.size() - 100, glb.size() - 1}) {
    const std::string path = writeFile("cut.glb", glb.substr(0, cut));
    EXPECT_THROW(GltfScenePose{path}, InputError) << "GLB cut at " << cut;
  }
  for (std::size_t cut : {std::size_t{1}, gltf.size() / 2, gltf.size() - 1}) {
    const std::string path = writeFile("cut.gltf", gltf.substr(0, cut));
    EXPECT_THROW(GltfScenePose{path}, InputError) << "glTF cut at " << cut;
  }
  EXPECT_THROW(GltfScenePose{tempDir() + "/missing.glb"}, InputError);
}

}  // namespace
}  // namespace kine::formats
