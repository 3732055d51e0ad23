// kine convert to FBX (formats/fbx.h, through Assimp's exporter), read back by two independent
// readers: Assimp (always) and Blender 3.4's FBX importer (when `blender` is on PATH; the test
// says it skipped otherwise: Blender is too big a dependency for CI). The reference is Assimp's
// reading of the input fixture (tests/data/convert, written by a script, not by kine): every
// joint's world position at every frame must agree within 1e-4 of the rig's size.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "tests/formats/assimp_world.h"
#include "tests/tools/cli_run.h"

namespace {

namespace fs = std::filesystem;
using kine_test::runKine;
using World = std::map<std::string, std::vector<glm::dvec3>>;

const std::string kData = std::string(KINE_TEST_DATA) + "/convert/";
constexpr double kRigSize = 1.8;  // metres: both fixtures are about this tall with arms out

const std::vector<std::string> kCmuJoints = {"Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg",
                                             "RightFoot", "RightToeBase", "Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm",
                                             "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm", "RightHand"};

std::string tempDir(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_fbx_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Assimp's world positions in metres. FBX: without Assimp's pivot helper nodes, so every
// joint is one node as in the file.
World assimpRead(const std::string& path, int frames, double frameTime, double metresPerUnit) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* scene = importer.ReadFile(path, 0);
  EXPECT_NE(scene, nullptr) << path << ": " << importer.GetErrorString();
  EXPECT_TRUE(scene && scene->mNumAnimations == 1) << path << ": expected one animation";
  World w = kine::test::assimpWorld(scene, frames, frameTime);
  for (auto& [name, positions] : w) {
    for (glm::dvec3& p : positions) p *= metresPerUnit;
  }
  return w;
}

// The worst distance over `joints` and every frame of `expected`; a joint missing is a failure.
double worstDistance(const World& expected, const World& actual, const std::vector<std::string>& joints, const std::string& what) {
  double worst = 0;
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
    for (std::size_t f = 0; f < e->second.size(); ++f) worst = std::max(worst, glm::length(e->second[f] - a->second[f]));
  }
  return worst;
}

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    std::error_code ec;
    if (!dir.empty() && fs::exists(fs::path(dir) / program, ec)) return true;
  }
  return false;
}

// Blender's FBX importer, run headless: every pose bone's world head at the given frames of the
// clip, turned back from Blender's Z-up world to ours, (x, y, z)_blender = (x, -z, y)_ours.
// The importer puts FBX time 0 at Blender frame 1 (its anim_offset) and takes the scene's rate
// from the file's TimeMode; the armature object carries the cm -> m scale (0.01).
World blenderRead(const std::string& fbx, const std::string& dir, int frames) {
  const std::string script = dir + "/read_fbx.py", out = dir + "/blender.txt";
  std::ofstream(script) << R"(import bpy, sys
args = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.fbx(filepath=args[0])
scene = bpy.context.scene
with open(args[1], "w") as out:
    out.write("fps %r\n" % (scene.render.fps / scene.render.fps_base))
    for f in range(int(args[2])):
        scene.frame_set(f + 1)
        for ob in bpy.data.objects:
            if ob.type == "ARMATURE":
                for pb in ob.pose.bones:
                    h = ob.matrix_world @ pb.head
                    out.write("%d %s %.9f %.9f %.9f\n" % (f, pb.name, h.x, h.y, h.z))
)";
  const std::string command = "blender -b --factory-startup --python " + script + " -- " + fbx + " " + out + " " +
                              std::to_string(frames) + " > " + dir + "/blender.log 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n" << kine_test::slurpFile(dir + "/blender.log");
  World w;
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "fps 120.0") << "Blender's scene rate from the file's TimeMode";
  for (int f; in >> f >> line;) {
    double x, y, z;
    in >> x >> y >> z;
    auto& track = w[line];
    if (static_cast<int>(track.size()) == f) track.emplace_back(x, z, -y);
  }
  return w;
}

TEST(ConvertFbx, AssimpReadsTheSameWorldPositionsAsFromTheBvh) {
  const std::string dir = tempDir("bvh");
  const auto r = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/walk.fbx --units cm");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + dir + "/walk.fbx: 26 joints, 121 frames at 120 fps"), std::string::npos) << r.out;
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  const World out = assimpRead(dir + "/walk.fbx", 121, 1.0 / 120, 0.01);  // FBX: centimetres
  EXPECT_LT(worstDistance(in, out, kCmuJoints, "BVH -> FBX"), 1e-4 * kRigSize);
}

TEST(ConvertFbx, FromAGltfWithItsNamesAndAtItsRate) {
  const std::string dir = tempDir("gltf");
  const auto r = runKine("convert " + kData + "walk_30.gltf -o " + dir + "/walk.fbx");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> joints;
  for (const std::string& n : kCmuJoints) joints.push_back("mixamorig:" + n);
  const World in = assimpRead(kData + "walk_30.gltf", 31, 1.0 / 30, 1.0);
  const World out = assimpRead(dir + "/walk.fbx", 31, 1.0 / 30, 0.01);
  EXPECT_LT(worstDistance(in, out, joints, "glTF -> FBX"), 1e-4 * kRigSize);
}

TEST(ConvertFbx, SameInputSameBytes) {
  const std::string dir = tempDir("bytes");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/a.fbx --units cm").status, 0);
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/b.fbx --units cm").status, 0);
  const std::string a = kine_test::slurpFile(dir + "/a.fbx");
  EXPECT_EQ(a.compare(0, 18, "Kaydara FBX Binary"), 0);
  EXPECT_TRUE(a == kine_test::slurpFile(dir + "/b.fbx"));
}

TEST(ConvertFbx, BlenderReadsTheSameWorldPositions) {
  if (!onPath("blender")) GTEST_SKIP() << "blender is not on PATH: the FBX is checked by Assimp only (apt-get install blender to run this)";
  const std::string dir = tempDir("blender");
  ASSERT_EQ(runKine("convert " + kData + "walk_120.bvh -o " + dir + "/walk.fbx --units cm").status, 0);
  const World in = assimpRead(kData + "walk_120.bvh", 121, 1.0 / 120, 0.01);
  const World out = blenderRead(dir + "/walk.fbx", dir, 121);
  EXPECT_LT(worstDistance(in, out, kCmuJoints, "Blender"), 1e-4 * kRigSize);
}

TEST(ConvertFbx, BadOptionsAreExit2AndNothingIsWritten) {
  const std::string dir = tempDir("bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--up z", "--up: expected y for FBX output"},
      {"--out-units m", "--out-units: expected BVH output (FBX is in centimetres), got fbx"},
  };
  for (const auto& [options, message] : cases) {
    const auto r = runKine("convert " + kData + "walk_120.bvh -o " + dir + "/x.fbx " + options);
    EXPECT_EQ(r.status, 2) << options;
    EXPECT_NE(r.err.find(message), std::string::npos) << options << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x.fbx")) << options;
  }
  std::ofstream(dir + "/walk.fbx") << "Kaydara FBX Binary";
  const auto r = runKine("convert " + dir + "/walk.fbx -o " + dir + "/y.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("FBX is written, not read"), std::string::npos) << r.err;
}

}  // namespace
