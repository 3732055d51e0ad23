// The commands that read a rig, on the world's conventions (tests/data/world): what was
// guessed is said, a role found by structure is marked, a contact that misses is exit 1.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/cli_run.h"

namespace {

using kine_test::runKine;
using kine_test::slurpFile;

const std::string kWorld = std::string(KINE_TEST_DATA) + "/world/";

std::string learnedAction() {
  static const std::string dir = [] {
    const std::string d = testing::TempDir() + "rig_cli_action_" + std::to_string(::getpid());
    EXPECT_EQ(runKine("learn --out " + d).status, 0);
    return d;
  }();
  return dir + "/action.json";
}

TEST(RigCli, InspectSaysTheGuessedUnitsAndWhereTheLocomotionIs) {
  const auto r = runKine("inspect " + kWorld + "bandai_like.bvh");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("units: cm (guessed from a 173.0-unit tall rig; --units to set)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("moving: Hips\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("hips (Hips) over the ground: path 7.00 m, net displacement 7.00 m"), std::string::npos) << r.out;
  const auto in = runKine("inspect --json " + kWorld + "inches_rig.bvh");
  ASSERT_EQ(in.status, 0) << in.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(in.out)["metres_per_unit"].get<double>(), 0.0254);
  const auto told = runKine("inspect --json --units cm " + kWorld + "inches_rig.bvh");
  EXPECT_NE(told.out.find("\"units\": \"units: cm (--units)\""), std::string::npos) << told.out;
}

TEST(RigCli, BadUnitsAndSkinsAreClearErrors) {
  auto r = runKine("inspect --units furlongs " + kWorld + "bandai_like.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--units: expected m, cm, mm, in or metres per unit"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got 'furlongs'"), std::string::npos) << r.err;
  r = runKine("inspect --skin 3 " + kWorld + "blender_like.gltf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--skin: expected a skin index from 0 to 1, found 3"), std::string::npos) << r.err;
  r = runKine("retarget " + learnedAction() + " --to " + kWorld + "bandai_like.bvh --units 0 -o " + testing::TempDir() + "x.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("got '0'"), std::string::npos) << r.err;
}

TEST(RigCli, SeveralSkinsSayWhichWasRead) {
  const auto r = runKine("inspect " + kWorld + "blender_like.gltf");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("skin 1 of 2: 23 joints (root Hips), 9 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("skin 1 of 2 (\"Body\"), the first with the body roles; --skin to choose"), std::string::npos) << r.err;
  const auto cape = runKine("inspect --skin 0 " + kWorld + "blender_like.gltf");
  EXPECT_NE(cape.out.find("skin 0 of 2: 2 joints (root Cape1)"), std::string::npos) << cape.out;
}

TEST(RigCli, RolesFoundByStructureAreMarked) {
  const auto r = runKine("inspect --roles " + kWorld + "robot_no_hand.gltf");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Palm1.L -> left hand (by structure)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LowerArm.L -> left forearm (by name)"), std::string::npos) << r.out;
}

TEST(RigCli, AContactMissedBeyondItsPromiseIsExitOneAndSaid) {
  // The 3.45 m robot cannot bend down to a knob placed for a 1.75 m Biped.
  const std::string out = testing::TempDir() + "robot_door.glb";
  const auto r = runKine("retarget " + learnedAction() + " --to " + kWorld + "robot_no_hand.gltf --contacts --json -o " + out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));  // written all the same, for a look
  EXPECT_NE(r.err.find("hand missed its contact by"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["errors"].empty());
  bool handMissed = false;
  for (const auto& c : j["contacts"]) {
    if (c["kind"] == "hand") handMissed = !c["kept"].get<bool>() && c["max_error_m"].get<double>() > 0.02;
  }
  EXPECT_TRUE(handMissed) << r.out;
  EXPECT_EQ(j["root_motion_joint"], "Hips");
  // A rig that can reach keeps its contacts: exit 0, no errors.
  const auto ok = runKine("retarget " + learnedAction() + " --to " + kWorld + "blender_like.gltf --contacts --json -o " + testing::TempDir() +
                          "blender_door.glb");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(nlohmann::json::parse(ok.out)["errors"].empty()) << ok.out;
}

// cmu_like.bvh's rig (centimetres) with the hips moved through the given ground points (x, z
// in cm), one frame each, every rotation zero: the hips' world position is the root's.
std::string hipsThrough(const std::string& name, const std::vector<std::pair<double, double>>& ground) {
  std::istringstream in(slurpFile(std::string(KINE_TEST_DATA) + "/cmu_like.bvh"));
  std::string text, line, frame;
  while (std::getline(in, line) && line.rfind("MOTION", 0) != 0) text += line + "\n";
  while (std::getline(in, line)) frame = line;  // the last line: one frame of every channel
  std::istringstream values(frame);
  int channels = 0;
  for (std::string v; values >> v;) ++channels;
  text += "MOTION\nFrames: " + std::to_string(ground.size()) + "\nFrame Time: 0.04\n";
  for (const auto& [x, z] : ground) {
    text += std::to_string(x) + " 92 " + std::to_string(z);
    for (int c = 3; c < channels; ++c) text += " 0";
    text += "\n";
  }
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RigCli, InspectNamesTheHipsPathAndTheirNetDisplacement) {
  // Forward 46 cm and back: a path of 0.92 m, a net displacement of 0.
  const std::string there = hipsThrough("hips_there_and_back.bvh", {{0, 0}, {0, 23}, {0, 46}, {0, 23}, {0, 0}});
  const auto r = runKine("inspect --units cm " + there);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("hips (Hips) over the ground: path 0.92 m, net displacement 0.00 m (first frame to last)\n"), std::string::npos) << r.out;
  // 30 cm sideways, then 40 cm forward: a path of 0.70 m, 0.50 m from the start (3-4-5).
  const std::string corner = hipsThrough("hips_round_a_corner.bvh", {{0, 0}, {15, 0}, {30, 0}, {30, 20}, {30, 40}});
  const auto j = runKine("inspect --json --units cm " + corner);
  ASSERT_EQ(j.status, 0) << j.err;
  const nlohmann::json hips = nlohmann::json::parse(j.out)["hips"];
  EXPECT_EQ(hips["joint"], "Hips");
  EXPECT_NEAR(hips["path_m"].get<double>(), 0.70, 1e-5);
  EXPECT_NEAR(hips["net_displacement_m"].get<double>(), 0.50, 1e-5);
  // Metres said as metres: the same file read in metres travels 100 times as far.
  const auto m = runKine("inspect --json --units m " + corner);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NEAR(nlohmann::json::parse(m.out)["hips"]["path_m"].get<double>(), 70.0, 1e-3);
}

TEST(RigCli, RetargetingAWalkBelowTheRootTravels) {
  const std::string out = testing::TempDir() + "walk_cmu.bvh";
  const auto r = runKine("retarget " + kWorld + "bandai_like.bvh --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("bandai_like.bvh: units: cm (guessed"), std::string::npos) << r.err;
  const auto back = runKine("inspect " + out);
  EXPECT_NE(back.out.find("net displacement 7.0"), std::string::npos) << back.out;  // 7 m times the legs' ratio, 1.012
}

TEST(RigCli, LearningOnARigThatIsNotAHumanHeightScalesItAndSaysSo) {
  const std::string dir = testing::TempDir() + "robot_learn";
  const auto r = runKine("learn --character " + kWorld + "robot_no_hand.gltf --out " + dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("a 3.33 m tall rig is not a human height (1.0 to 2.3 m): learning on it scaled to 1.75 m"), std::string::npos)
      << r.err;
  EXPECT_NEAR(nlohmann::json::parse(slurpFile(dir + "/action.json"))["character"]["height"].get<double>(), 1.75, 1e-6);
  // Bones along X: measured along the bones, not as heights at rest.
  const auto x = runKine("learn --character " + kWorld + "bones_along_x.bvh --out " + dir + "x");
  EXPECT_EQ(x.status, 0) << x.err;
  const nlohmann::json c = nlohmann::json::parse(slurpFile(dir + "x/action.json"))["character"];
  EXPECT_NEAR(c["proportions"]["upper_arm"].get<double>() * c["height"].get<double>(), 0.29, 1e-4);
}

// Nonsense is refused, not written: a centimetre rig read as metres (--units m) is a 180 m
// target, a root scale of about 100 between two human rigs: exit 1 with the figure, no file;
// --force writes it, still exit 1.
TEST(RigCli, ANonsenseScaleIsRefusedWithItsFigureUnlessForced) {
  const std::string out = testing::TempDir() + "nonsense_" + std::to_string(::getpid()) + ".bvh";
  std::filesystem::remove(out);
  const auto r = runKine("retarget " + learnedAction() + " --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh --units m -o " + out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("a root scale of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 0.2 to 5 between two human rigs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing written (--force writes it anyway)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto f = runKine("retarget " + learnedAction() + " --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh --units m -o " + out + " --force");
  EXPECT_EQ(f.status, 1) << f.err;
  EXPECT_NE(f.err.find("(written: --force)"), std::string::npos) << f.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(RigCli, WithSceneNeedsAnActionAndAGltfTarget) {
  const std::string out = testing::TempDir() + "with_scene.glb";
  const auto r = runKine("retarget " + kWorld + "bandai_like.bvh --to " + std::string(KINE_TEST_DATA) + "/character/textured_character.glb --with-scene -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--with-scene: expected an action.json source (it has the scene) and a glTF --to target"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto e = runKine("export " + learnedAction() + " --with-scene -o " + out);
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("--with-scene: expected --character with it"), std::string::npos) << e.err;
}

TEST(RigCli, ARigWithNoHumanReadingIsRefusedWithWhatWasMeasured) {
  // Every joint at one point: no size to guess units from.
  const std::string dir = testing::TempDir() + "no_body_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::string point = slurpFile(kWorld + "metres_rig.bvh");
  std::string flat;
  std::istringstream in(point);
  for (std::string line; std::getline(in, line);) {
    const std::size_t at = line.find("OFFSET");
    flat += (at == std::string::npos ? line : line.substr(0, at) + "OFFSET 0 0 0") + "\n";
  }
  std::ofstream(dir + "/point.bvh") << flat;
  auto r = runKine("inspect " + dir + "/point.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("point.bvh: BVH: expected a rig with a size, found all joints at one point"), std::string::npos) << r.err;
  // Units told, but the legs have no length: learning refuses with the measurement.
  r = runKine("learn --character " + dir + "/point.bvh --units cm --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expected legs that make a rig taller than 5 cm, measured 0"), std::string::npos) << r.err;
  // Too few roles: the missing ones, and what was below where each was expected.
  std::ofstream(dir + "/stub.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n"
                                      "    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\n"
                                      "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 0 0\n";
  r = runKine("learn --character " + dir + "/stub.bvh --units cm --out " + dir + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing roles a body motion needs: left upper arm"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
