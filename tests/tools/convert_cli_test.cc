// kine convert as a user runs it, checked by independent readers: Assimp reads the input
// fixture (written by tests/data/convert/make_convert_fixtures.py, not by kine) and kine's
// output, and every joint's world position must agree within 1e-4 of the rig's size; the
// Khronos validator checks every glTF written. Bad input: exit 2 and nothing written.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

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

namespace {

// 120 fps to 30 fps: every fourth source frame, as Assimp reads both files.
TEST(ConvertCli, ResamplingTo30FpsMatchesTheSourceAtSharedInstants) {
  const std::string dir = tempDir("fps");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/w30.glb --fps 30").status, 0);
  const World in = assimpRead(kData + "walk_120.bvh", 31, 1.0 / 30, 0.01);  // sampled at the shared instants
  const World out = assimpRead(dir + "/w30.glb", 31, 1.0 / 30, 1.0);
  EXPECT_EQ(expectSameMotion(in, out, kCmuJoints, "--fps 30"), 21);
}

TEST(ConvertCli, TrimmedClipsStartAtTimeZero) {
  const std::string dir = tempDir("trim");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/part.bvh --from f60 --to f120").status, 0);
  const World all = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  const World part = assimpRead(dir + "/part.bvh", 61, 1.0 / 120, 0.01);
  for (const std::string& name : kCmuJoints) {
    ASSERT_EQ(part.at(name).size(), 61u);
    for (int f = 0; f <= 60; ++f) ASSERT_LT(glm::length(part.at(name)[f] - all.at(name)[f + 60]), 1e-4 * kRigSize) << name << " " << f;
  }
  EXPECT_NE(kine_test::slurpFile(dir + "/part.bvh").find("Frames: 61"), std::string::npos);
}

TEST(ConvertCli, MirrorTwiceIsTheIdentity) {
  const std::string dir = tempDir("mirror");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/m.bvh --mirror").status, 0);
  ASSERT_EQ(runKine("convert " + dir + "/m.bvh -o " + dir + "/mm.glb --mirror --units cm").status, 0);
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  const World once = assimpRead(dir + "/m.bvh", 121, 1.0 / 120, 0.01);
  EXPECT_EQ(expectSameMotion(in, assimpRead(dir + "/mm.glb", 121, 1.0 / 120, 1.0), kCmuJoints, "mirror twice"), 21);
  // Once: the left hand goes where the right hand was, reflected across x = 0 (the rest is symmetric about it).
  const glm::dvec3 right = in.at("RightHand")[50], left = once.at("LeftHand")[50];
  EXPECT_LT(glm::length(left - glm::dvec3(-right.x, right.y, right.z)), 1e-4 * kRigSize);
}

TEST(ConvertCli, CharacterStudioNamesForBipedLoadMocapFile) {
  const std::string dir = tempDir("cs");
  const auto r = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/cs.bvh --names cs");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = kine_test::slurpFile(dir + "/cs.bvh");
  EXPECT_EQ(text.find("ROOT Hips"), std::string("HIERARCHY\n").size());
  for (const char* word : {"LeftHip", "LeftKnee", "LeftAnkle", "Chest", "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist", "Head"}) {
    EXPECT_NE(text.find(std::string("JOINT ") + word + "\n"), std::string::npos) << word;
  }
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  const World out = assimpRead(dir + "/cs.bvh", 121, 1.0 / 120, 0.01);
  EXPECT_LT(glm::length(in.at("LeftHand")[80] - out.at("LeftWrist")[80]), 1e-4 * kRigSize);
  EXPECT_LT(glm::length(in.at("RightFoot")[80] - out.at("RightAnkle")[80]), 1e-4 * kRigSize);
  EXPECT_LT(glm::length(in.at("Hips")[80] - out.at("Hips")[80]), 1e-4 * kRigSize);
}

TEST(ConvertCli, CharacterStudioNamesFromAGltfWithAScaledArmature) {
  // walk_30.gltf: a skin no mesh uses, under a 0.01-scaled armature node. The Character Studio
  // BVH takes its offsets from the rest: they must come out at the world's size.
  const std::string dir = tempDir("cs_gltf");
  const auto r = runKine("convert " + kData + "walk_30.gltf -o " + dir + "/cs.bvh --names cs");
  ASSERT_EQ(r.status, 0) << r.err;
  const World in = assimpRead(kData + "walk_30.gltf", 31, 1.0 / 30, 1.0);
  const World out = assimpRead(dir + "/cs.bvh", 31, 1.0 / 30, 0.01);
  for (int f : {0, 15, 30}) {
    EXPECT_LT(glm::length(in.at("mixamorig:LeftHand")[f] - out.at("LeftWrist")[f]), 1e-4 * kRigSize) << f;
    EXPECT_LT(glm::length(in.at("mixamorig:RightFoot")[f] - out.at("RightAnkle")[f]), 1e-4 * kRigSize) << f;
    EXPECT_LT(glm::length(in.at("mixamorig:Head")[f] - out.at("Head")[f]), 1e-4 * kRigSize) << f;
    EXPECT_LT(glm::length(in.at("mixamorig:Hips")[f] - out.at("Hips")[f]), 1e-4 * kRigSize) << f;
  }
}

// The rest pose as Assimp reads it (the nodes' own transforms, no animation), in metres.
World assimpRest(const std::string& path, double metresPerUnit) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
  World w = kine::test::assimpWorld(scene, 1, 1.0, false, 1000);  // no animation 1000: the nodes' rest
  for (auto& [name, positions] : w) {
    for (glm::dvec3& p : positions) p *= metresPerUnit;
  }
  return w;
}

// A glTF's bind pose as Assimp reads it: each bone's world position, the inverse of its offset
// matrix (the inverse bind matrix), in metres.
World assimpBind(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
  World w;
  for (unsigned m = 0; scene && m < scene->mNumMeshes; ++m) {
    for (unsigned b = 0; b < scene->mMeshes[m]->mNumBones; ++b) {
      const aiBone* bone = scene->mMeshes[m]->mBones[b];
      aiMatrix4x4 bind = bone->mOffsetMatrix;
      bind.Inverse();
      w[bone->mName.C_Str()] = {glm::dvec3(bind.a4, bind.b4, bind.c4)};
    }
  }
  return w;
}

// The input's world with each name as `rename` spells it.
World renamed(const World& w, const std::string& prefix) {
  World out;
  for (const auto& [name, positions] : w) out[prefix + name] = positions;
  return out;
}

// --up z: Z-up is (x, y, z) -> (x, -z, y), as 3ds Max and Blender's glTF importer take a Y-up file.
TEST(ConvertCli, ZUpBvhIsTheYUpMotionTurnedAndItsZeroPoseStandsAlongZ) {
  const std::string dir = tempDir("up");
  const auto r = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/z.bvh --up z");
  ASSERT_EQ(r.status, 0) << r.err;
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  World turned = in;
  for (auto& [name, positions] : turned) {
    for (glm::dvec3& p : positions) p = glm::dvec3(p.x, -p.z, p.y);
  }
  EXPECT_EQ(expectSameMotion(turned, assimpRead(dir + "/z.bvh", 121, 1.0 / 120, 0.01), kCmuJoints, "--up z"), 21);
  // The file's zero pose (offsets alone) is the rest standing along +Z, facing -Y.
  const World restIn = assimpRest(kData + "walk_120.bvh", 0.01), restOut = assimpRest(dir + "/z.bvh", 0.01);
  for (const std::string& name : kCmuJoints) {
    const glm::dvec3 a = restIn.at(name)[0] - restIn.at("Hips")[0], b = restOut.at(name)[0] - restOut.at("Hips")[0];
    EXPECT_LT(glm::length(glm::dvec3(a.x, -a.z, a.y) - b), 1e-4 * kRigSize) << name;
  }
  EXPECT_GT(restOut.at("Head")[0].z - restOut.at("Hips")[0].z, 0.4);
  // MAXScript is Z-up already: --up z is what it writes anyway; --up y is refused.
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/a.ms").status, 0);
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/b.ms --up z").status, 0);
  EXPECT_EQ(kine_test::slurpFile(dir + "/a.ms"), kine_test::slurpFile(dir + "/b.ms"));
  const auto y = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/c.ms --up y");
  EXPECT_EQ(y.status, 2);
  EXPECT_NE(y.err.find("--up: expected z for MAXScript"), std::string::npos) << y.err;
  EXPECT_FALSE(fs::exists(dir + "/c.ms"));
}

// --names mixamo: the CMU words map one to one onto Mixamo's (LeftShoulder is the clavicle in
// both), so each output joint "mixamorig:X" must move as the input's "X". Assimp reads the
// ':' in BVH names (as Blender's importer does: a name is the rest of the line).
TEST(ConvertCli, MixamoNamesKeepEveryJointsMotion) {
  const std::string dir = tempDir("mixamo");
  const World in = renamed(assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01), "mixamorig:");
  for (const std::string format : {"bvh", "glb"}) {
    const std::string out = dir + "/m." + format;
    const auto r = runKine("convert " + kData + "walk_120.bvh -o " + out + " --names mixamo");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(expectSameMotion(in, assimpRead(out, 121, 1.0 / 120, format == "bvh" ? 0.01 : 1.0), mixamo(kCmuJoints), "mixamo " + format), 21);
  }
  EXPECT_NE(kine_test::slurpFile(dir + "/m.bvh").find("ROOT mixamorig:Hips\n"), std::string::npos);
  std::string report;
  EXPECT_TRUE(validatorAccepts(dir + "/m.glb", report)) << report;
}

// --rest-from: the world motion is the input's at every frame, and the output's rest (a BVH's
// zero pose; a glTF's bind pose) is the input's pose at the chosen frame.
TEST(ConvertCli, RestFromAFrameKeepsTheMotionAndMakesThatPoseTheRest) {
  const std::string dir = tempDir("rest");
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  for (const std::string format : {"bvh", "glb"}) {
    const std::string out = dir + "/r." + format;
    const double mpu = format == "bvh" ? 0.01 : 1.0;
    const auto r = runKine("convert " + kData + "walk_120.bvh -o " + out + " --rest-from f60");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(expectSameMotion(in, assimpRead(out, 121, 1.0 / 120, mpu), kCmuJoints, "--rest-from " + format), 21);
    const World rest = format == "bvh" ? assimpRest(out, mpu) : assimpBind(out);
    for (const std::string& name : kCmuJoints) {
      const glm::dvec3 expected = in.at(name)[60] - in.at("Hips")[60], actual = rest.at(name)[0] - rest.at("Hips")[0];
      EXPECT_LT(glm::length(expected - actual), 1e-4 * kRigSize) << format << " " << name;
    }
  }
  // The input's own rest is not frame 60's pose (else the test above could not fail).
  const World restIn = assimpRest(kData + "walk_120.bvh", 0.01);
  EXPECT_GT(glm::length((restIn.at("LeftHand")[0] - restIn.at("Hips")[0]) - (in.at("LeftHand")[60] - in.at("Hips")[60])), 0.05);
}

struct BadCase {
  const char* name;
  std::string args;
  const char* says;
};

TEST(ConvertCli, BadInputIsExit2AndNothingIsWritten) {
  const std::string dir = tempDir("bad");
  const std::string out = dir + "/out.glb";
  const std::string walk = kData + "walk_120.bvh";
  {
    std::ofstream stick(dir + "/stick.bvh");
    stick << "HIERARCHY\nROOT a\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
             "\tEnd Site\n\t{\n\t\tOFFSET 0 150 0\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 0 0\n";
  }
  const std::vector<BadCase> cases = {
      {"fps 0", walk + " --fps 0", "--fps"},
      {"from after to", walk + " --from 0.8 --to 0.2", "--from"},
      {"frames backwards", walk + " --from f90 --to f10", "--from"},
      {"past the end", walk + " --to 5", "--to"},
      {"frame past the end", walk + " --to f500", "--to"},
      {"bad time", walk + " --from abc", "--from"},
      {"cs without body roles", dir + "/stick.bvh --names cs", "missing roles"},
      {"unknown names", walk + " --names maya", "--names: expected keep, biped, cs or mixamo"},
      {"up z for glTF", walk + " --up z", "glTF is always +Y up"},
      {"up x", walk + " --up x", "--up: expected y or z"},
      {"rest past the end", walk + " --rest-from f500", "--rest-from"},
      {"rest not a time", walk + " --rest-from T", "--rest-from: expected seconds"},
      {"malformed BVH", kData + "not_a_rig.bvh", "not_a_rig.bvh:4:"},
      {"FBX", dir + "/walk.fbx", "walk.fbx: not a file kine convert reads"},
  };
  for (const BadCase& c : cases) {
    const auto r = runKine("convert " + c.args + " -o " + out);
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

TEST(ConvertCli, ExportOfABvhSaysToUseConvert) {
  const std::string dir = tempDir("export");
  fs::copy_file(kData + "walk_120.bvh", dir + "/walk.bvh");
  const auto r = runKine("export " + dir + "/walk.bvh --format glb -o " + dir + "/w.glb");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("walk.bvh: a BVH; kine export takes an action.json, use kine convert"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("JSON"), std::string::npos) << r.err;
}

TEST(ConvertCli, AFolderIsConvertedAndABadFileSkippedWithExit1) {
  const std::string dir = tempDir("many");
  fs::create_directories(dir + "/in");
  for (int k = 0; k < 5; ++k) fs::copy_file(kData + "walk_120.bvh", dir + "/in/walk" + std::to_string(k) + ".bvh");
  fs::copy_file(kData + "not_a_rig.bvh", dir + "/in/broken.bvh");
  const auto r = runKine("convert " + dir + "/in -o " + dir + "/out/ --format glb");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("broken.bvh:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("wrote 5 of 6 files"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("\r"), std::string::npos) << "a progress line on a pipe";
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(fs::exists(dir + "/out/walk" + std::to_string(k) + ".glb")) << k;
  EXPECT_FALSE(fs::exists(dir + "/out/broken.glb"));
  // A quoted glob, all good: exit 0.
  const auto g = runKine("convert '" + dir + "/in/walk*.bvh' -o " + dir + "/glob --format bvh --units cm");
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_TRUE(fs::exists(dir + "/glob/walk4.bvh"));
}

// A link in a folder of inputs is not followed (it may point at a secret, and a reader's error
// quotes what it found): only the folder's own regular files are converted.
std::vector<std::string> temporariesIn(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".kine-") != std::string::npos) found.push_back(e.path().filename().string());
  }
  return found;
}

// `count` copies of the walk, DIR/walk0.bvh ..., last written an hour ago: an output written
// now is newer, whatever the filesystem's clock resolution.
void walksOfAnHourAgo(const std::string& dir, int count) {
  fs::create_directories(dir);
  const auto anHourAgo = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (int k = 0; k < count; ++k) {
    const std::string in = dir + "/walk" + std::to_string(k) + ".bvh";
    fs::copy_file(kData + "walk_120.bvh", in);
    fs::last_write_time(in, anHourAgo);
  }
}

// A rerun redoes only what is out of date, as make does; the times are set, not waited for.
TEST(ConvertCli, AFolderRerunSkipsOutputsNewerThanTheirInputsUnlessForced) {
  const std::string dir = tempDir("rerun");
  walksOfAnHourAgo(dir + "/in", 3);
  const auto convert = [&](const std::string& more) {
    const auto r = runKine("convert " + dir + "/in -o " + dir + "/out --format gltf" + more);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  };
  const std::string first = convert("");
  EXPECT_NE(first.find("wrote 3 of 3 files"), std::string::npos) << first;
  EXPECT_EQ(first.find("skipped"), std::string::npos) << first;
  const std::string again = convert("");
  EXPECT_NE(again.find("wrote 0 of 3 files"), std::string::npos) << again;
  EXPECT_NE(again.find("kine convert: skipped 3 up to date (each output newer than its input; --force redoes them)"), std::string::npos) << again;
  // An input changed since (newer than its output), and a .gltf's .bin gone: both redone.
  fs::last_write_time(dir + "/in/walk1.bvh", fs::file_time_type::clock::now() + std::chrono::hours(1));
  fs::remove(dir + "/out/walk2.bin");
  const std::string changed = convert("");
  EXPECT_NE(changed.find("wrote 2 of 3 files"), std::string::npos) << changed;
  EXPECT_NE(changed.find("skipped 1 up to date"), std::string::npos) << changed;
  EXPECT_TRUE(fs::exists(dir + "/out/walk2.bin"));
  const std::string forced = convert(" --force");
  EXPECT_NE(forced.find("wrote 3 of 3 files"), std::string::npos) << forced;
  EXPECT_EQ(forced.find("skipped"), std::string::npos) << forced;
}

// Temporaries a killed run left (a process that no longer runs) go when kine next writes in
// that folder; one of a process still running (this test's) stays.
TEST(ConvertCli, StaleTemporariesOfAKilledRunAreRemovedWhenTheNextRunStarts) {
  const std::string dir = tempDir("stale");
  fs::create_directories(dir + "/out");
  const pid_t gone = [] {  // a process id that was used and is now free
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
  }();
  const std::string stale = dir + "/out/.walk.glb.kine-tmp-" + std::to_string(gone) + "-0";
  const std::string live = dir + "/out/.walk.glb.kine-tmp-" + std::to_string(::getpid()) + "-0";
  const std::string users = dir + "/out/.notes.kine-tmp";  // not a name kine writes
  for (const std::string& f : {stale, live, users}) std::ofstream(f) << "half";
  const auto r = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/out/walk.glb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(users));
}

// Ctrl-C (a real SIGINT) in the middle of a folder convert: the process ends by the signal,
// every output there is complete (readable), and no temporary is left; the rerun converts the
// rest and skips what was done.
TEST(ConvertCli, AFolderConvertInterruptedByCtrlCLeavesNoTemporaries) {
  const std::string dir = tempDir("interrupted");
  constexpr int kFiles = 400;
  walksOfAnHourAgo(dir + "/in", kFiles);
  int done = 0;
  {
    kine_test::BackgroundKine convert("convert " + dir + "/in -o " + dir + "/out --format glb");
    // Interrupted once some outputs are there and a temporary is being written.
    const bool midway = convert.waitFor([&] {
      std::error_code ec;
      if (!fs::is_directory(dir + "/out", ec)) return false;
      int outputs = 0, temporaries = 0;
      for (const auto& e : fs::directory_iterator(dir + "/out", ec)) {
        (e.path().filename().string()[0] == '.' ? temporaries : outputs) += 1;
      }
      return outputs >= 4 && temporaries > 0;
    });
    if (!midway) GTEST_SKIP() << "the convert finished before it could be interrupted midway: " << convert.err();
    const int status = convert.interrupt(SIGINT);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status << ": " << convert.err();
  }
  EXPECT_EQ(temporariesIn(dir + "/out"), std::vector<std::string>{});
  // Each output complete: the newest (the likeliest to be cut short) and a few others read back.
  std::vector<fs::path> outputs;
  for (const auto& e : fs::directory_iterator(dir + "/out")) outputs.push_back(e.path());
  done = static_cast<int>(outputs.size());
  std::sort(outputs.begin(), outputs.end(), [](const fs::path& a, const fs::path& b) { return fs::last_write_time(a) > fs::last_write_time(b); });
  for (std::size_t k = 0; k < outputs.size() && k < 4; ++k) {
    const auto inspect = runKine("inspect --json " + outputs[k].string());
    EXPECT_EQ(inspect.status, 0) << outputs[k] << ": " << inspect.err;
  }
  EXPECT_LT(done, kFiles);
  const auto rerun = runKine("convert " + dir + "/in -o " + dir + "/out --format glb");
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  EXPECT_NE(rerun.out.find("wrote " + std::to_string(kFiles - done) + " of " + std::to_string(kFiles) + " files"), std::string::npos) << rerun.out;
  EXPECT_NE(rerun.out.find("skipped " + std::to_string(done) + " up to date"), std::string::npos) << rerun.out;
}

TEST(ConvertCli, AFolderConvertNeverFollowsALinkOutOfIt) {
  const std::string dir = tempDir("links");
  fs::create_directories(dir + "/in");
  fs::copy_file(kData + "walk_120.bvh", dir + "/in/walk.bvh");
  { std::ofstream(dir + "/secret.txt") << "SECRETLINE-abcdefghijklmnop\n"; }
  fs::create_symlink(dir + "/secret.txt", dir + "/in/a.bvh");
  const auto r = runKine("convert " + dir + "/in -o " + dir + "/out --format glb");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("SECRET"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("wrote 1 of 1 files"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out/a.glb"));
  const auto g = runKine("convert '" + dir + "/in/*.bvh' -o " + dir + "/glob --format bvh");
  EXPECT_EQ(g.err.find("SECRET"), std::string::npos) << g.err;
  EXPECT_FALSE(fs::exists(dir + "/glob/a.bvh"));
  // A link in the folder is still guarded: an output there would write through it.
  fs::create_directories(dir + "/precious");
  fs::copy_file(kData + "walk_120.bvh", dir + "/precious/w.glb");
  fs::create_symlink(dir + "/precious/w.glb", dir + "/in/walk.glb");
  const std::string before = kine_test::slurpFile(dir + "/precious/w.glb");
  const auto into = runKine("convert " + dir + "/in -o " + dir + "/in --format glb");
  EXPECT_EQ(into.status, 2) << into.err;
  EXPECT_TRUE(kine_test::slurpFile(dir + "/precious/w.glb") == before) << "a file outside the folder was written through a link";
}

// A folder converted into itself: a.bvh's output a.glb is the input a.glb (and b.gltf's
// b.bvh the input b.bvh). Refused before any job runs, exit 2, every input byte for byte.
TEST(ConvertCli, AFolderIntoItselfNeverWritesOverAnInput) {
  const std::string dir = tempDir("into_itself");
  fs::copy_file(kData + "walk_120.bvh", dir + "/a.bvh");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/a.glb").status, 0);
  fs::copy_file(kData + "walk_30.gltf", dir + "/b.gltf");
  ASSERT_EQ(runKine("convert " + kData + "walk_30.gltf -o " + dir + "/b.bvh").status, 0);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(dir)) before[e.path().filename().string()] = kine_test::slurpFile(e.path().string());
  for (const char* format : {"glb", "bvh"}) {
    const auto r = runKine("convert " + dir + " -o " + dir + " --format " + format);
    EXPECT_EQ(r.status, 2) << format << ": " << r.err;
    EXPECT_NE(r.err.find("expected an output that is not an input"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    std::map<std::string, std::string> after;
    for (const auto& e : fs::directory_iterator(dir)) after[e.path().filename().string()] = kine_test::slurpFile(e.path().string());
    EXPECT_TRUE(after == before) << format << ": an input changed, or a file was added";
  }
}

}  // namespace
