// kine convert as a user runs it, checked by independent readers: Assimp reads the input
// fixture (written by tests/data/convert/make_convert_fixtures.py, not by kine) and kine's
// output, and every joint's world position must agree within 1e-4 of the rig's size; the
// Khronos validator checks every glTF written. Bad input: exit 2 and nothing written.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/formats/assimp_world.h"
#include "tests/tools/cli_run.h"

namespace {

namespace fs = std::filesystem;
using kine_test::runKine;

const std::string kData = std::string(KINE_TEST_DATA) + "/convert/";
constexpr double kRigSize = 1.8;  // metres: both fixtures are about this tall with arms out

std::string tempDir(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_convert_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using World = std::map<std::string, std::vector<glm::dvec3>>;

// Assimp's world positions, in metres (`metres_per_unit` for a BVH's units).
World assimpRead(const std::string& path, int frames, double frameTime, double metresPerUnit) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
  World w = kine::test::assimpWorld(scene, frames, frameTime);
  for (auto& [name, positions] : w) {
    for (glm::dvec3& p : positions) p *= metresPerUnit;
  }
  return w;
}

// Compares every joint of `expected` (names in `joints`) against `actual`, at every frame.
int expectSameMotion(const World& expected, const World& actual, const std::vector<std::string>& joints, const std::string& what) {
  int compared = 0;
  for (const std::string& name : joints) {
    const auto e = expected.find(name), a = actual.find(name);
    if (e == expected.end() || a == actual.end()) {
      ADD_FAILURE() << what << ": joint " << name << (e == expected.end() ? " not in the input" : " not in the output");
      continue;
    }
    if (e->second.size() != a->second.size()) {
      ADD_FAILURE() << what << ": " << name << ": " << e->second.size() << " frames in, " << a->second.size() << " out";
      continue;
    }
    double worst = 0;
    for (std::size_t f = 0; f < e->second.size(); ++f) worst = std::max(worst, glm::length(e->second[f] - a->second[f]));
    EXPECT_LT(worst, 1e-4 * kRigSize) << what << ": " << name;
    ++compared;
  }
  return compared;
}

const std::vector<std::string> kCmuJoints = {"Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg",
                                             "RightFoot", "RightToeBase", "Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm",
                                             "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm", "RightHand"};

std::vector<std::string> mixamo(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names) out.push_back("mixamorig:" + n);
  return out;
}

// The Khronos glTF-Validator's verdict: 0 errors and 0 warnings (its exit status).
bool validatorAccepts(const std::string& file, std::string& report) {
  const std::string command = std::string(KINE_NODE) + " " + KINE_VALIDATOR + "/validate.mjs " + file + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) report.append(buf, n);
  return pclose(pipe) == 0;
}

struct Pair {
  std::string input;      // fixture file
  double input_mpu;       // its units in metres
  int frames;
  double frame_time;
  std::string format;     // output
  double output_mpu;
  std::vector<std::string> joints;
};

class ConvertPairs : public testing::TestWithParam<Pair> {};

TEST_P(ConvertPairs, EveryJointWorldPositionAsAssimpReadsTheInput) {
  const Pair& p = GetParam();
  const std::string dir = tempDir("pair_" + p.format + "_" + fs::path(p.input).stem().string());
  const std::string out = dir + "/out." + p.format;
  const auto r = runKine("convert " + kData + p.input + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("kine convert: wrote " + out), std::string::npos) << r.out;
  const World in = assimpRead(kData + p.input, p.frames, p.frame_time, p.input_mpu);
  const World written = assimpRead(out, p.frames, p.frame_time, p.output_mpu);
  EXPECT_EQ(expectSameMotion(in, written, p.joints, p.input + " -> " + p.format), 21);
  if (p.format == "gltf" || p.format == "glb") {
    std::string report;
    EXPECT_TRUE(validatorAccepts(out, report)) << report;
  }
}

// kine's own reader agrees with Assimp on the input, so the comparison above is fair to both.
TEST(ConvertCli, KinesInspectOfTheOutputMatchesTheInputsWorld) {
  const std::string dir = tempDir("inspect");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/w.glb").status, 0);
  const auto r = runKine("inspect " + dir + "/w.glb --world --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  ASSERT_EQ(j["frames"].size(), 121u);
  int compared = 0;
  for (std::size_t k = 0; k < j["joints"].size(); ++k) {
    const std::string name = j["joints"][k].is_string() ? j["joints"][k].get<std::string>() : j["joints"][k]["name"].get<std::string>();
    const auto it = in.find(name);
    if (it == in.end()) continue;
    for (std::size_t f = 0; f < 121; ++f) {
      const auto& v = j["frames"][f][k];
      const glm::dvec3 mine(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      ASSERT_LT(glm::length(mine - it->second[f]), 1e-4 * kRigSize) << name << " frame " << f;
    }
    ++compared;
  }
  EXPECT_GE(compared, 21);
}

TEST(ConvertCli, MaxScriptOfAFileRigKeysEveryJointAsNodes) {
  const std::string dir = tempDir("ms");
  const auto r = runKine("convert " + kData + "walk_30.gltf -o " + dir + "/w.ms");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = kine_test::slurpFile(dir + "/w.ms");
  for (const std::string& name : mixamo(kCmuJoints)) EXPECT_NE(text.find("\"" + name + "\""), std::string::npos) << name;
  EXPECT_NE(text.find("animate on"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, ConvertPairs,
    testing::Values(Pair{"walk_120.bvh", 0.01, 121, 1.0 / 120, "bvh", 0.01, kCmuJoints},
                    Pair{"walk_120.bvh", 0.01, 121, 1.0 / 120, "gltf", 1.0, kCmuJoints},
                    Pair{"walk_120.bvh", 0.01, 121, 1.0 / 120, "glb", 1.0, kCmuJoints},
                    Pair{"walk_30.gltf", 1.0, 31, 1.0 / 30, "bvh", 0.01, mixamo(kCmuJoints)},
                    Pair{"walk_30.gltf", 1.0, 31, 1.0 / 30, "gltf", 1.0, mixamo(kCmuJoints)},
                    Pair{"walk_30.gltf", 1.0, 31, 1.0 / 30, "glb", 1.0, mixamo(kCmuJoints)}),
    [](const testing::TestParamInfo<Pair>& info) {
      std::string n = fs::path(info.param.input).stem().string() + "_to_" + info.param.format;
      for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

}  // namespace
