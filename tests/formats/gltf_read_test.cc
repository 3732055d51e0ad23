// The glTF reader on hand-made files: a small valid skin and animation, then one change at a
// time that a hostile or broken exporter could make. Each must be refused with an InputError
// naming the file and what was expected (never a crash); the valid ones must read right.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/gltf.h"
#include "formats/input_error.h"
#include "tests/formats/base64.h"

namespace kine::formats {
namespace {

using nlohmann::json;

using kine_test::base64;

struct Buffer {
  std::string bytes;
  json views = json::array(), accessors = json::array();
  int add(const std::vector<float>& values, const char* type) {
    const std::size_t offset = bytes.size();
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
    const int per = std::string(type) == "MAT4" ? 16 : std::string(type) == "VEC4" ? 4 : std::string(type) == "VEC3" ? 3 : 1;
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", values.size() / per}, {"type", type}});
    return static_cast<int>(accessors.size()) - 1;
  }
};

// Three joints in a chain, 1 m apart along +Y, under an "Armature" node; joint "a" turns 90
// degrees about Z over one second, the armature moves 2 m along +X.
json validFile(std::string* bufferBytes = nullptr) {
  Buffer b;
  std::vector<float> ibm;
  for (int k = 0; k < 3; ++k) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -static_cast<float>(k), 0, 1};
    ibm.insert(ibm.end(), m, m + 16);
  }
  const int ibmAcc = b.add(ibm, "MAT4");
  const int times = b.add({0.0f, 1.0f}, "SCALAR");
  const float h = std::sin(std::numbers::pi_v<float> / 4), c = std::cos(std::numbers::pi_v<float> / 4);
  const int turns = b.add({0, 0, 0, 1, 0, 0, h, c}, "VEC4");
  const int moves = b.add({0, 0, 0, 2, 0, 0}, "VEC3");
  b.add({1.0f, 0.0f}, "SCALAR");  // accessor 4: times running backwards, for the hostile cases
  json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {3}}}});
  j["nodes"] = json::array({{{"name", "root"}, {"children", {1}}},
                            {{"name", "a"}, {"translation", {0, 1, 0}}, {"children", {2}}},
                            {{"name", "b"}, {"translation", {0, 1, 0}}},
                            {{"name", "Armature"}, {"children", {0}}}});
  j["skins"] = json::array({{{"joints", {0, 1, 2}}, {"inverseBindMatrices", ibmAcc}}});
  j["animations"] = json::array({{{"samplers", json::array({{{"input", times}, {"output", turns}}, {{"input", times}, {"output", moves}}})},
                                  {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 1}, {"path", "rotation"}}}},
                                                            {{"sampler", 1}, {"target", {{"node", 3}, {"path", "translation"}}}}})}}});
  j["bufferViews"] = b.views;
  j["accessors"] = b.accessors;
  j["buffers"] = json::array({{{"byteLength", b.bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(b.bytes)}}});
  if (bufferBytes) *bufferBytes = b.bytes;
  return j;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string dir = testing::TempDir() + "gltf_read_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(GltfRead, AValidFileReadsWithItsAncestorsAndKeys) {
  const std::string path = writeFile("valid.gltf", validFile().dump());
  const GltfAnimation a = readGltf(path);
  ASSERT_EQ(a.skeleton.jointCount(), 3);
  ASSERT_TRUE(a.animated);
  const std::vector<glm::vec3> w = worldPositions(a.skeleton, a.clip);
  const int last = a.clip.frameCount() - 1;
  // At the end: the armature 2 m along X, "a" turned 90 degrees about Z, so "b" lies along -X.
  EXPECT_LT(glm::distance(w[static_cast<std::size_t>(last) * 3 + 1], glm::vec3(2, 1, 0)), 1e-5f);
  EXPECT_LT(glm::distance(w[static_cast<std::size_t>(last) * 3 + 2], glm::vec3(1, 1, 0)), 1e-5f);
  EXPECT_TRUE(a.clip.hasTranslation(0));  // the root joint moves with its animated parent
}

TEST(GltfRead, CubicSplineSamplersUseTheirTangents) {
  // Keys at 0 and 1 s for the armature's x with tangents m0 = 3 and m1 = -1 m/s; a second
  // channel with keys every 0.5 s makes a frame at 0.5 s, where the Hermite curve gives
  // p(0.5) = 0.5 p0 + 0.125 m0 + 0.5 p1 - 0.125 m1 with p0 = 0, p1 = 2 (linear would give 1).
  json j = validFile();
  std::vector<float> extraTimes = {0.0f, 0.5f, 1.0f};
  std::vector<float> cubic = {0, 0, 0, 0, 0, 0, 3, 0, 0,  // in, value, out at t = 0
                              -1, 0, 0, 2, 0, 0, 0, 0, 0};  // at t = 1
  json views = j["bufferViews"], accessors = j["accessors"];
  std::string bytes;
  {
    // The old data URI's bytes, decoded, then the new accessors after them.
    const std::string uri = j["buffers"][0]["uri"];
    const std::string b64 = uri.substr(uri.find(',') + 1);
    static const std::string k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    unsigned v = 0;
    int bits = 0;
    for (char ch : b64) {
      if (ch == '=') break;
      v = (v << 6) | static_cast<unsigned>(k.find(ch));
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        bytes += static_cast<char>((v >> bits) & 255);
      }
    }
  }
  auto add = [&](const std::vector<float>& values, const char* type, int per) {
    const std::size_t offset = bytes.size();
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", values.size() / per}, {"type", type}});
    return static_cast<int>(accessors.size()) - 1;
  };
  const int t3 = add(extraTimes, "SCALAR", 1);
  const int q3 = add({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC4", 4);
  const int cub = add(cubic, "VEC3", 3);
  j["bufferViews"] = views;
  j["accessors"] = accessors;
  j["buffers"][0] = {{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}};
  j["animations"][0]["samplers"][1] = {{"input", 1}, {"output", cub}, {"interpolation", "CUBICSPLINE"}};
  j["animations"][0]["samplers"].push_back({{"input", t3}, {"output", q3}});
  j["animations"][0]["channels"].push_back({{"sampler", 2}, {"target", {{"node", 2}, {"path", "rotation"}}}});
  const GltfAnimation a = readGltf(writeFile("cubic.gltf", j.dump()));
  ASSERT_EQ(a.clip.frameCount(), 3);
  const std::vector<glm::vec3> w = worldPositions(a.skeleton, a.clip);
  const float expected = 0.5f * 0 + 0.125f * 3 + 0.5f * 2 - 0.125f * -1;  // 1.5
  EXPECT_NEAR(w[1 * 3 + 0].x, expected, 1e-5f);
}

struct Hostile {
  const char* name;
  std::function<void(json&)> change;
  const char* expected;
};

TEST(GltfRead, HostileFilesAreRefusedWithWhatWasExpected) {
  const Hostile cases[] = {
      {"child index past the nodes", [](json& j) { j["nodes"][1]["children"] = {99}; }, "expected child indices below 4 in node 1, found 99"},
      {"a node its own child", [](json& j) { j["nodes"][2]["children"] = {2}; }, "found node 2 its own child"},
      {"a node with two parents", [](json& j) { j["nodes"][3]["children"] = {0, 2}; }, "found node 2 a child of both node 1 and node 3"},
      {"a cycle", [](json& j) { j["nodes"][2]["children"] = {3}; j["scenes"][0]["nodes"] = json::array(); },
       "expected a node tree, found a cycle"},
      {"skin joint past the nodes", [](json& j) { j["skins"][0]["joints"] = {0, 1, 7}; }, "expected joint node indices below 4 in skin 0, found 7"},
      {"a joint listed twice", [](json& j) { j["skins"][0]["joints"] = {0, 1, 1}; }, "found node 1 twice"},
      {"no joints", [](json& j) { j["skins"][0]["joints"] = json::array(); }, "expected joints in skin 0, found none"},
      {"no skin", [](json& j) { j.erase("skins"); }, "expected a skin with joints (a skinned skeleton), found none"},
      {"accessor past the list", [](json& j) { j["skins"][0]["inverseBindMatrices"] = 42; }, "expected an accessor index for the inverse bind matrices"},
      {"too few inverse bind matrices", [](json& j) { j["accessors"][0]["count"] = 2; j["bufferViews"][0]["byteLength"] = 128; },
       "expected 3 inverse bind matrices in skin 0, found 2"},
      {"an accessor longer than its view", [](json& j) { j["accessors"][2]["count"] = 50; }, "inside buffer view 2 of 32 bytes"},
      {"a view past its buffer", [](json& j) { j["bufferViews"][1]["byteOffset"] = 100000; }, "inside its buffer of"},
      {"a bad stride", [](json& j) { j["bufferViews"][2]["byteStride"] = 8; }, "expected a byte stride of at least 16"},
      {"sampler past the list", [](json& j) { j["animations"][0]["channels"][0]["sampler"] = 5; }, "expected a sampler index below 2 in animation 0 channel 0, found 5"},
      {"target past the nodes", [](json& j) { j["animations"][0]["channels"][0]["target"]["node"] = 9; }, "expected a target node below 4"},
      {"no key times", [](json& j) { j["accessors"][1]["count"] = 0; }, "expected at least one key time"},
      {"times running backwards", [](json& j) { j["animations"][0]["samplers"][0]["input"] = 4; },
       "expected increasing key times in animation 0 sampler 0, found 0.000000 after 1.000000"},
      {"values short of the keys", [](json& j) { j["accessors"][2]["count"] = 1; }, "expected 2 values for the 2 key times"},
      {"cubic spline without tangents", [](json& j) { j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"; },
       "expected 6 values for the 2 key times"},
      {"an unknown interpolation", [](json& j) { j["animations"][0]["samplers"][0]["interpolation"] = "BEZIER"; }, "expected LINEAR, STEP or CUBICSPLINE"},
      {"a matrix on an animated node", [](json& j) { j["nodes"][1]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1, 0, 1}; j["nodes"][1].erase("translation"); },
       "expected an animated node without a matrix"},
      {"integer data where floats belong", [](json& j) { j["accessors"][1]["componentType"] = 5125; }, "expected float or normalised integer data"},
      {"non-finite node values", [](json& j) { j["nodes"][1]["translation"] = {0, 1e300, 0}; }, "expected finite numbers in node 1's translation"},
      {"a buffer outside the folder", [](json& j) { j["buffers"][0]["uri"] = "../../../../etc/passwd"; j["buffers"][0]["byteLength"] = 10; },
       "expected buffer 0's URI '../../../../etc/passwd' to name a regular file inside the glTF's folder, found a path that leaves the folder ('..')"},
      {"a buffer by absolute path", [](json& j) { j["buffers"][0]["uri"] = "/etc/passwd"; j["buffers"][0]["byteLength"] = 10; },
       "expected buffer 0's URI '/etc/passwd' to name a regular file inside the glTF's folder, found an absolute path"},
      {"not glTF at all", [](json& j) { j = json::array(); }, "expected a glTF 2.0 file"},
  };
  for (const Hostile& c : cases) {
    json j = validFile();
    c.change(j);
    const std::string path = writeFile("hostile.gltf", j.dump());
    try {
      readGltf(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << c.name << ": " << m;
      EXPECT_NE(m.find(c.expected), std::string::npos) << c.name << ": " << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << c.name << ": one line: " << m;
    }
  }
}

// A .gltf's external buffer is read by the one rule for its external files (the one `kine
// view` applies): a regular file inside the glTF's folder, reached through no symbolic link,
// even one that stays inside. Every refusal names the file and the URI.
TEST(GltfRead, ExternalBuffersAreRegularFilesInsideTheFolderWithoutLinks) {
  namespace fs = std::filesystem;
  std::string bytes;
  const json valid = validFile(&bytes);
  const std::string root = testing::TempDir() + "gltf_read_buffers_" + std::to_string(::getpid());
  fs::remove_all(root);
  fs::create_directories(root + "/outside/folder");
  std::ofstream(root + "/outside/body.bin", std::ios::binary) << bytes;
  std::ofstream(root + "/outside/folder/body.bin", std::ios::binary) << bytes;
  struct Case {
    const char* name;
    const char* uri;
    std::function<void(const std::string& dir)> make;
    const char* found;  // empty: read
  };
  const Case cases[] = {
      {"a file beside it", "body.bin", [&](const std::string& dir) { std::ofstream(dir + "/body.bin", std::ios::binary) << bytes; }, ""},
      {"a file in a subfolder", "sub/body%20one.bin",
       [&](const std::string& dir) {
         fs::create_directories(dir + "/sub");
         std::ofstream(dir + "/sub/body one.bin", std::ios::binary) << bytes;
       },
       ""},
      {"a link out of the folder", "body.bin", [&](const std::string& dir) { fs::create_symlink(root + "/outside/body.bin", dir + "/body.bin"); },
       "found that 'body.bin' is a symbolic link"},
      {"a link inside the folder", "body.bin",
       [&](const std::string& dir) {
         std::ofstream(dir + "/real.bin", std::ios::binary) << bytes;
         fs::create_symlink("real.bin", dir + "/body.bin");
       },
       "found that 'body.bin' is a symbolic link"},
      {"a linked folder", "linked/body.bin", [&](const std::string& dir) { fs::create_directory_symlink(root + "/outside/folder", dir + "/linked"); },
       "found that 'linked' is a symbolic link"},
      {"up and out", "../outside/body.bin", [](const std::string&) {}, "found a path that leaves the folder ('..')"},
      {"a folder", "sub", [](const std::string& dir) { fs::create_directories(dir + "/sub"); }, "found that 'sub' is a directory"},
      {"nothing there", "none.bin", [](const std::string&) {}, "found no 'none.bin' there"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string dir = root + "/case" + std::to_string(k++);
    fs::create_directories(dir);
    c.make(dir);
    json j = valid;
    j["buffers"][0]["uri"] = c.uri;
    const std::string path = dir + "/model.gltf";
    std::ofstream(path, std::ios::binary) << j.dump();
    if (std::string(c.found).empty()) {
      EXPECT_NO_THROW(readGltf(path)) << c.name;
      continue;
    }
    try {
      readGltf(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      const std::string expected = path + ": expected buffer 0's URI '" + c.uri + "' to name a regular file inside the glTF's folder, ";
      EXPECT_EQ(m.rfind(expected, 0), 0u) << c.name << ": " << m;
      EXPECT_NE(m.find(c.found), std::string::npos) << c.name << ": " << m;
    }
  }
}

TEST(GltfRead, GlbContainerErrorsAreOneLine) {
  const std::string json = validFile().dump();
  std::string glb = "glTF";
  auto u32 = [&](std::uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 1000));  // a length past the bytes
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534A);
  glb += json;
  const std::string path = writeFile("bad.glb", glb);
  try {
    readGltf(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a glTF 2.0 file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kine::formats
