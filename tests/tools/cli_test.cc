// The kine executable as a user runs it: exit status, stdout and stderr.
#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/cli_run.h"

namespace {

using kine_test::CommandResult;
CommandResult run(const std::string& args) { return kine_test::runKine(args); }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, Version) {
  const CommandResult r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string("kine ") + KINE_VERSION + "\n");
}

TEST(Cli, SkeletonTreeListsTheBiped) {
  const CommandResult r = run("skeleton");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Bip01 L UpperArm"), std::string::npos);
  EXPECT_NE(r.out.find("29 joints"), std::string::npos);
  EXPECT_NE(r.out.find("flexion 0..150"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(Cli, SkeletonJsonFollowsTheContract) {
  const CommandResult r = run("skeleton --height 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["height"].get<double>(), 2.0);
  ASSERT_EQ(j["joints"].size(), 29u);
  for (std::size_t i = 0; i < j["joints"].size(); ++i) {
    const auto& joint = j["joints"][i];
    EXPECT_LT(joint["parent"].get<int>(), static_cast<int>(i));
    EXPECT_EQ(joint["offset"].size(), 3u);
    EXPECT_TRUE(joint.contains("dofs"));
    EXPECT_TRUE(joint.contains("box"));
  }
  // The head's top sits at the height.
  double y = 0;
  for (int k = static_cast<int>(j["joints"].size()) - 1, idx = -1; k >= 0; --k) {
    if (j["joints"][k]["name"] == "Bip01 HeadNub") idx = k;
    if (idx == k) {
      y += j["joints"][k]["offset"][1].get<double>();
      idx = j["joints"][k]["parent"].get<int>();
      if (idx < 0) break;
      k = idx + 1;
    }
  }
  EXPECT_NEAR(y, 2.0, 1e-5);
}

struct BadCase {
  const char* args;
  const char* fragment;
};

TEST(Cli, BadOptionsGiveOneLineAndExitTwo) {
  const BadCase cases[] = {
      {"skeleton --height 0", "--height"},
      {"skeleton --height 3.5", "from 0.5 to 3"},
      {"skeleton --height 0.001", "from 0.5 to 3"},
      {"skeleton --height tall", "tall"},
      {"skeleton --spine-links 7", "--spine-links"},
      {"skeleton --fingers 6", "--fingers"},
      {"skeleton --bogus", "--bogus"},
      {"skeleton --root-name 'Bip 01'", "root_name"},
      {"frobnicate", "frobnicate"},
      {"learn --control fk7", "fk7"},
      {"learn --epochs 0", "epochs"},
      {"learn --variants 0", "--variants"},
      {"learn --out /proc/kine-cannot-exist", "cannot write to /proc/kine-cannot-exist"},
      {"learn --character /nonexistent.json", "/nonexistent.json"},
      {"learn --door ajar", "ajar"},
      {"export /nonexistent/action.json --format bvh -o x.bvh", "/nonexistent/action.json: cannot open"},
      {"inspect /nonexistent.bvh", "/nonexistent.bvh: cannot open"},
      {"inspect notes.txt", "expected a .bvh, .gltf, .glb or action .json file"},
      {"", "subcommand"},
      // Limits on options, checked before any work: a regression that ran the job instead
      // would fail on the unwritable --out and name it, not the option.
      {"learn --variants 300000000 --out /proc/kine-cannot-exist", "--variants: expected an integer from 1 to 1000, got 300000000"},
      {"learn --variants 1001 --epochs 1 --out /proc/kine-cannot-exist", "--variants: expected an integer from 1 to 1000, got 1001"},
      {"learn --variants -1 --out /proc/kine-cannot-exist", "--variants: expected an integer from 1 to 1000, got -1"},
      {"learn --seed -1 --out /proc/kine-cannot-exist", "--seed: expected an integer from 0 to 18446744073709551615, got -1"},
      {"learn --seed 18446744073709551616 --out /proc/kine-cannot-exist", "got 18446744073709551616"},
      {"learn --seed 1.5 --out /proc/kine-cannot-exist", "--seed: expected an integer"},
      {"learn --epochs 100000001 --out /proc/kine-cannot-exist", "--epochs: expected an integer from 1 to 100000000, got 100000001"},
      {"learn --epochs 30000000000 --out /proc/kine-cannot-exist", "got 30000000000"},
      {"learn --epochs -5 --out /proc/kine-cannot-exist", "--epochs: expected an integer from 1 to 100000000, got -5"},
      {"learn --random-starts -5 --out /proc/kine-cannot-exist", "--random-starts: expected an integer from -1 to 100000000, got -5"},
      {"learn --gamma 1 --out /proc/kine-cannot-exist", "--gamma: expected a discount factor in [0, 1), got 1"},
      {"learn --alpha nan --out /proc/kine-cannot-exist", "--alpha: expected a learning rate in (0, 1], got nan"},
      {"reproduce --seed -1 --out /proc/kine-cannot-exist", "--seed: expected an integer from 0 to 18446744073709551615, got -1"},
      {"skeleton --spine-links 4294967298", "--spine-links: expected an integer from 1 to 4, got 4294967298"},
      {"skeleton --toes -1", "--toes: expected an integer from 0 to 5, got -1"},
      // Output paths, checked before the input is read (none of these inputs exist).
      {"export /nonexistent.json --format bvh -o x.glb", "-o: expected a .bvh file for --format bvh, got 'x.glb'"},
      {"export /nonexistent.json --format glb -o x.gltf", "-o: expected a .glb file for --format glb, got 'x.gltf'"},
      {"export /nonexistent.json -o x.txt", "-o: expected a file ending in .bvh, .gltf, .glb or .ms (or --format), got 'x.txt'"},
      {"export /nonexistent.json --format fbx -o x.fbx", "--format: expected bvh, gltf, glb or ms, got 'fbx'"},
      {"export /nonexistent.json -o /dev/null", "--format: expected bvh, gltf, glb or ms for the device or FIFO '/dev/null'"},
      {"export /nonexistent.json --format gltf -o /dev/null", "-o: expected a regular file for --format gltf"},
      {"export /nonexistent.json -o /tmp", "-o: expected a file, got the folder '/tmp'"},
      {"export /nonexistent.json -o x.bvh --fps 0", "--fps: expected frames per second in [1, 1000], got 0"},
      {"export /nonexistent.json -o x.bvh --fps 0.0001", "--fps: expected frames per second in [1, 1000], got 0.0001"},
      {"export /nonexistent.json -o x.bvh --fps 1e9", "--fps: expected frames per second in [1, 1000], got 1e9"},
      {"crowd /nonexistent -n 2 -o c.glb --fps 0.5", "--fps: expected frames per second in [1, 1000], got 0.5"},
      {"crowd /nonexistent -n 2 -o c.glb --spacing 0.001", "--spacing: expected metres in [0.1, 100], got 0.001"},
      {"convert /nonexistent.bvh -o c.glb --fps 0.01", "--fps: expected frames per second in [1, 1000], got 0.01"},
      {"view /nonexistent.json -o /tmp/kine-view-never --fps 0.01", "--fps: expected frames per second in [1, 1000], got 0.01"},
      {"convert /nonexistent.bvh -o c.bvh --out-units 1e-300", "--out-units: expected m, cm, mm, in or metres per unit"},
  };
  for (const BadCase& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Cli, LearnWritesTheSameBytesForTheSameSeed) {
  const std::string a = testing::TempDir() + "learn_a", b = testing::TempDir() + "learn_b";
  const CommandResult ra = run("learn --seed 3 --variants 2 --out " + a);
  const CommandResult rb = run("learn --seed 3 --variants 2 --out " + b);
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  for (const char* f : {"/action.json", "/action-2.json", "/curve.svg"}) {
    const std::string x = slurp(a + f), y = slurp(b + f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, y) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(a + "/action.json"));
  EXPECT_EQ(j["format"], "kine-action");
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_NE(ra.out.find("solved in"), std::string::npos) << ra.out;
  // The CSV differs only in its elapsed-time column.
  EXPECT_EQ(slurp(a + "/curve.csv").substr(0, 40), slurp(b + "/curve.csv").substr(0, 40));
}

TEST(Cli, LearnJsonSummaryHasTheContractKeys) {
  const CommandResult r = run("learn --control ik --json --out " + testing::TempDir() + "learn_ik");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"states", "actions_per_state", "epochs_to_solution", "solution_length", "wall_seconds", "solved"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["states"], 32768);
  EXPECT_EQ(j["actions_per_state"], 8);
  EXPECT_TRUE(j["solved"].get<bool>());
}

TEST(Cli, UnsolvedExitsOneAndStillWritesTheBestAttempt) {
  const std::string dir = testing::TempDir() + "learn_unsolved";
  const CommandResult r = run("learn --epochs 3 --out " + dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not solved within 3 epochs"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/action.json"));
  EXPECT_FALSE(j["solved"].get<bool>());
  EXPECT_FALSE(slurp(dir + "/curve.svg").empty());
}

// An unsolved greedy attempt often ends by moving a joint past its range (a forbidden state
// of the table, not a pose). The best attempt written ends on the last pose it reached, so
// kine's own readers take the file: before, export and inspect refused it (exit 2, a joint
// outside its limits) and the user could not look at what was learned.
TEST(Cli, AnUnsolvedBestAttemptReadsBackAndExports) {
  const std::string dir = testing::TempDir() + "learn_unsolved_fk6";
  const CommandResult r = run("learn --task grab --scene " + std::string(KINE_TEST_DATA) + "/../../scenes/grab.json --control fk6 --out " + dir);
  ASSERT_EQ(r.status, 1) << r.err;
  const CommandResult e = run("export " + dir + "/action.json --format bvh -o " + dir + "/attempt.bvh");
  EXPECT_NE(e.status, 2) << e.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/attempt.bvh")) << e.err;
  const CommandResult v = run("inspect " + dir + "/action.json --verify");
  EXPECT_NE(v.status, 2) << v.err;
}

// --arm both: both arms under fk6 (4.5 x 10^11 states, 22 actions) learn the door with a
// fixed seed in more epochs; action.json records both arms' joints at every step and reads
// back, verifies and exports. ik or the grab task with both arms, or another --arm, is bad usage.
TEST(Cli, LearnWithBothArmsRecordsBothArmsJoints) {
  const std::string dir = testing::TempDir() + "learn_two_arms";
  const CommandResult r = run("learn --arm both --control fk6 --seed 2 --epochs 200000 --json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["states"], 446054400000);
  EXPECT_EQ(summary["actions_per_state"], 22);
  EXPECT_EQ(summary["q_table"]["kind"], "sparse");
  EXPECT_EQ(summary["memo"]["kind"], "sparse");
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/action.json"));
  EXPECT_EQ(j["character"]["arm"], "both");
  EXPECT_FALSE(j.contains("fixed_joints"));
  for (const nlohmann::json& step : j["actions"]) {
    for (const char* joint : {"Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand", "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand"}) {
      EXPECT_TRUE(step["joints"].contains(joint)) << step["name"] << " " << joint;
    }
  }
  const CommandResult v = run("inspect --verify " + dir + "/action.json");
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(run("export " + dir + "/action.json --format bvh -o " + dir + "/a.bvh").status, 0);
  const CommandResult ik = run("learn --arm both --control ik --out " + dir + "/ik");
  EXPECT_EQ(ik.status, 2);
  EXPECT_NE(ik.err.find("both_arms (--arm both): expected fk or fk6 control, got ik"), std::string::npos) << ik.err;
  const CommandResult left = run("learn --arm left --out " + dir + "/left");
  EXPECT_EQ(left.status, 2);
  EXPECT_NE(left.err.find("--arm: expected knob or both, got 'left'"), std::string::npos) << left.err;
}

TEST(Cli, ReproduceReportsOursBesideThePapers) {
  const CommandResult r = run("reproduce --json --out " + testing::TempDir() + "reproduce");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 3u);
  for (const auto& row : j["rows"]) {
    for (const char* key : {"control", "states", "actions_per_state", "epochs_to_solution", "solution_length", "wall_seconds"}) {
      EXPECT_TRUE(row.contains(key)) << key;
      EXPECT_TRUE(row["paper"].contains(key) || std::string(key) == "control") << key;
    }
  }
  EXPECT_EQ(j["rows"][2]["control"], "fk6");
  EXPECT_GE(j["rows"][2]["states"].get<int>(), 2000000);
}

TEST(Cli, ExportedBvhHasTheBakedActionsWorldPositions) {
  const std::string dir = testing::TempDir() + "export";
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  const CommandResult e = run("export " + dir + "/action.json --format bvh -o " + dir + "/door.bvh");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("collision-free"), std::string::npos) << e.out;
  const CommandResult ours = run("inspect " + dir + "/action.json --world --json");
  const CommandResult bvh = run("inspect " + dir + "/door.bvh --world --json");
  ASSERT_EQ(ours.status, 0) << ours.err;
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  const nlohmann::json a = nlohmann::json::parse(ours.out), b = nlohmann::json::parse(bvh.out);
  ASSERT_EQ(a["frames"].size(), b["frames"].size());
  EXPECT_NEAR(a["frame_time"].get<double>(), b["frame_time"].get<double>(), 1e-6);
  // Joints by name (the BVH has underscores; end sites are named after their parent).
  std::map<std::string, std::size_t> bvhIndex;
  for (std::size_t k = 0; k < b["joints"].size(); ++k) bvhIndex[b["joints"][k].get<std::string>()] = k;
  int compared = 0;
  for (std::size_t j = 0; j < a["joints"].size(); ++j) {
    std::string name = a["joints"][j].get<std::string>();
    for (char& c : name) if (c == ' ') c = '_';
    if (!bvhIndex.count(name)) continue;
    for (std::size_t f = 0; f < a["frames"].size(); ++f) {
      for (int c = 0; c < 3; ++c) {
        // The BVH is in centimetres.
        ASSERT_NEAR(a["frames"][f][j][c].get<double>() * 100.0, b["frames"][f][bvhIndex[name]][c].get<double>(), 1e-2)
            << name << " frame " << f;
      }
    }
    ++compared;
  }
  EXPECT_EQ(compared, 24);
}

TEST(Cli, EveryFormatExportsAndGltfInspectsBackToTheSamePositions) {
  const std::string dir = testing::TempDir() + "formats";
  ASSERT_EQ(run("learn --control ik --out " + dir).status, 0);
  for (const char* format : {"gltf", "glb", "ms"}) {
    const std::string file = dir + "/door." + format;
    const CommandResult r = run("export " + dir + "/action.json --format " + format + " -o " + file);
    ASSERT_EQ(r.status, 0) << format << ": " << r.err;
    EXPECT_FALSE(slurp(file).empty()) << format;
  }
  EXPECT_FALSE(slurp(dir + "/door.bin").empty());
  EXPECT_NE(slurp(dir + "/door.ms").find("biped.createNew"), std::string::npos);
  const nlohmann::json ours = nlohmann::json::parse(run("inspect " + dir + "/action.json --world --json").out);
  const nlohmann::json glb = nlohmann::json::parse(run("inspect " + dir + "/door.glb --world --json").out);
  ASSERT_EQ(ours["frames"].size(), glb["frames"].size());
  ASSERT_EQ(ours["joints"], glb["joints"]);
  for (std::size_t f = 0; f < ours["frames"].size(); ++f)
    for (std::size_t j = 0; j < ours["joints"].size(); ++j)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(ours["frames"][f][j][c].get<double>(), glb["frames"][f][j][c].get<double>(), 1e-5);
}

TEST(Cli, RetargetWritesTheTargetsOwnBvhShape) {
  const std::string dir = testing::TempDir() + "retarget";
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  const std::string fixture = std::string(KINE_TEST_DATA) + "/cmu_like.bvh";
  const CommandResult r = run("retarget " + dir + "/action.json --to " + fixture + " -o " + dir + "/cmu.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("mapped by role"), std::string::npos) << r.out;
  const std::string out = slurp(dir + "/cmu.bvh"), original = slurp(fixture);
  // The hierarchy (names, offsets, channels) is the fixture's, the motion is new.
  EXPECT_EQ(out.substr(0, out.find("MOTION")), original.substr(0, original.find("MOTION")));
  EXPECT_NE(out.find("Frames: 105"), std::string::npos);
  const CommandResult glb = run("retarget " + dir + "/action.json --to " + std::string(KINE_TEST_DATA) + "/bones_along_x.glb -o " + dir + "/x.glb");
  EXPECT_EQ(glb.status, 0) << glb.err;
  const CommandResult contacts = run("retarget " + dir + "/action.json --to " + fixture + " --contacts -o " + dir + "/cmu-contacts.bvh");
  ASSERT_EQ(contacts.status, 0) << contacts.err;
  EXPECT_NE(contacts.out.find("foot stances held"), std::string::npos) << contacts.out;
  const CommandResult roles = run("inspect " + fixture + " --roles");
  EXPECT_EQ(roles.status, 0);
  EXPECT_NE(roles.out.find("LeftUpLeg -> left thigh"), std::string::npos) << roles.out;
  EXPECT_NE(roles.out.find("left over: LHipJoint"), std::string::npos) << roles.out;
}

TEST(Cli, RetargetBadInputsSayWhatIsWrong) {
  const std::string dir = testing::TempDir() + "retarget_bad";
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  std::ofstream(dir + "/stub.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 0 0\n";
  CommandResult r = run("retarget " + dir + "/action.json --to " + dir + "/stub.bvh -o " + dir + "/o.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(dir + "/stub.bvh: the target skeleton is missing roles a body motion needs: left upper arm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joints seen: Hips, Spine, Spine_End"), std::string::npos) << r.err;
  // The same rig as the source: named as the source.
  r = run("retarget " + dir + "/stub.bvh --units cm --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh -o " + dir + "/o.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(dir + "/stub.bvh: the source skeleton is missing roles a body motion needs: left upper arm"), std::string::npos) << r.err;
  std::ofstream(dir + "/map.json") << R"({"NoSuchJoint": "hips"})";
  r = run("retarget " + dir + "/action.json --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh --map " + dir + "/map.json -o " + dir + "/o.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mapping file names joints the skeleton does not have: 'NoSuchJoint'"), std::string::npos) << r.err;
  r = run("retarget " + dir + "/action.json --to " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh -o " + dir + "/o.fbx");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-o: expected a file ending in .bvh, .glb or .gltf"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(dir + "/o.bvh").empty());
}

TEST(Cli, LearningPerCharacterUsesThatBodysProportions) {
  const std::string dir = testing::TempDir() + "character";
  const CommandResult r = run("learn --character " + std::string(KINE_TEST_DATA) + "/cmu_like.bvh --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/action.json"));
  const double height = j["character"]["height"].get<double>();
  EXPECT_NEAR(height, 1.58, 1e-3);  // head top 1.60 m, toes 2 cm up
  EXPECT_NEAR(j["character"]["proportions"]["upper_arm"].get<double>() * height, 0.25, 1e-4);
  EXPECT_NEAR(j["character"]["proportions"]["forearm"].get<double>() * height, 0.22, 1e-4);
  // The file round-trips through export, which rebuilds the same body.
  EXPECT_EQ(run("export " + dir + "/action.json --format bvh -o " + dir + "/door.bvh").status, 0);
  // A much smaller character needs another way through the door.
  std::ofstream(dir + "/small.json") << R"({"height": 1.2})";
  const CommandResult small = run("learn --character " + dir + "/small.json --out " + dir + "/small");
  ASSERT_EQ(small.status, 0) << small.err;
  const nlohmann::json a = nlohmann::json::parse(slurp(dir + "/small/action.json"));
  const nlohmann::json b = nlohmann::json::parse(run("learn --json --out " + dir + "/default").out);
  EXPECT_NE(a["actions"].size(), 0u);
  EXPECT_NE(static_cast<int>(a["actions"].size()), b["solution_length"].get<int>());
  bool opens = false;
  for (const auto& act : a["actions"]) opens = opens || act["door"] == "opens";
  EXPECT_TRUE(opens);
  const CommandResult stub = run("learn --character " + std::string(KINE_TEST_DATA) + "/README.md --out " + dir + "/x");
  EXPECT_EQ(stub.status, 2);
}

TEST(Cli, MalformedBvhIsRejectedWithLineAndColumn) {
  const std::string path = testing::TempDir() + "bad.bvh";
  std::ofstream(path) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Xposition\n}\nMOTION\nFrames: 1\nFrame Time: 0\n1\n";
  const CommandResult r = run("inspect " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(path + ":9:13: expected a Frame Time > 0"), std::string::npos) << r.err;
}

TEST(Cli, FailedExportLeavesNoFile) {
  const std::string dir = testing::TempDir() + "export_fail";
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  const CommandResult r = run("export " + dir + "/action.json --format bvh --rotation-order XXZ -o " + dir + "/bad.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(slurp(dir + "/bad.bvh").empty());
  EXPECT_NE(r.err.find("rotation order"), std::string::npos) << r.err;
}

TEST(Cli, LibraryMessagesAndOddArgumentsStillGiveOneLine) {
  // tinygltf ends its errors with blank lines.
  const std::string gltf = testing::TempDir() + "one_line_" + std::to_string(::getpid()) + ".gltf";
  std::ofstream(gltf) << R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 10, "uri": "missing.bin"}]})";
  CommandResult r = run("inspect " + gltf);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("kine inspect: " + gltf + ": ", 0), 0u) << r.err;
  std::remove(gltf.c_str());
  // A newline inside an argument joins the line, it does not end it.
  r = run("\"$(printf 'fro\\nbnicate')\"");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("unknown command 'fro; bnicate'"), std::string::npos) << r.err;
}

namespace fs = std::filesystem;

// Removes a test's folder (named by its process, so not reused) however the test ends.
struct RemovedAtEnd {
  std::string dir;
  ~RemovedAtEnd() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Cli, OutputsNeverDestroyInputsLinksOrDevices) {
  const std::string dir = testing::TempDir() + "safe_output_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const RemovedAtEnd cleanup{dir};
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  const std::string action = dir + "/action.json", original = slurp(action);
  // -o the input itself, through a symlink or a hard link: refused, the input untouched.
  fs::create_symlink("action.json", dir + "/soft.bvh");
  fs::create_hard_link(action, dir + "/hard.bvh");
  for (const char* out : {"/soft.bvh", "/hard.bvh"}) {
    const CommandResult r = run("export " + action + " -o " + dir + out);
    EXPECT_EQ(r.status, 2) << out;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("the same file as the input '" + action + "'"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(action), original) << out;
  }
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/soft.bvh")));
  // A mismatched extension writes nothing.
  EXPECT_EQ(run("export " + action + " --format bvh -o " + dir + "/x.glb").status, 2);
  EXPECT_FALSE(fs::exists(dir + "/x.glb"));
  // The format from the extension.
  CommandResult r = run("export " + action + " -o " + dir + "/door.ms");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(dir + "/door.ms").find("biped.createNew"), std::string::npos);
  // -o a symlink writes the file it points to; the link stays a link. For .gltf, the .bin
  // goes beside the real file, under the name the JSON gives it.
  fs::create_directories(dir + "/real");
  std::ofstream(dir + "/real/door.bvh") << "old";
  fs::create_symlink("real/door.bvh", dir + "/link.bvh");
  fs::create_symlink("real/door.gltf", dir + "/link.gltf");
  r = run("export " + action + " -o " + dir + "/link.bvh");
  EXPECT_EQ(r.status, 0) << r.err;
  r = run("export " + action + " -o " + dir + "/link.gltf");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/link.bvh")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/link.gltf")));
  EXPECT_EQ(slurp(dir + "/real/door.bvh").rfind("HIERARCHY", 0), 0u);
  EXPECT_EQ(listing(dir + "/real"), (std::vector<std::string>{"door.bin", "door.bvh", "door.gltf"}));
  EXPECT_NE(slurp(dir + "/real/door.gltf").find("\"uri\": \"door.bin\""), std::string::npos);
  // learn's --out folder may not hold its own inputs.
  fs::create_directories(dir + "/character");
  std::ofstream(dir + "/character/action.json") << R"({"height": 1.2})";
  r = run("learn --character " + dir + "/character/action.json --out " + dir + "/character");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--out: expected an output that is not an input"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir + "/character/action.json"), R"({"height": 1.2})");
  EXPECT_EQ(listing(dir + "/character"), std::vector<std::string>{"action.json"});
  // Devices are written through: our own /dev/null and /dev/full nodes (so that a regression
  // replaces these and not the system's).
  if (::mknod((dir + "/full").c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0 ||
      ::mknod((dir + "/null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot make device nodes here (needs CAP_MKNOD); the device cases did not run";
  }
  for (const char* format : {"bvh", "glb", "ms"}) {
    r = run("export " + action + " --format " + format + " -o " + dir + "/full");
    EXPECT_EQ(r.status, 2) << format;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err, "kine export: cannot write " + dir + "/full: No space left on device\n") << format;
    r = run("export " + action + " --format " + format + " -o " + dir + "/null");
    EXPECT_EQ(r.status, 0) << format << ": " << r.err;
  }
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(dir + "/full")));
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status(dir + "/null")));
}

TEST(Cli, AGltfExportThatFillsTheDiskLeavesTheOldFilesAndNothingNew) {
  const std::string dir = testing::TempDir() + "full_disk_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const RemovedAtEnd cleanup{dir};
  ASSERT_EQ(run("learn --out " + dir).status, 0);
  // A disk with room for the old files and the new .bin but not also the new .gltf: writing
  // the .bin alone would succeed, so a writer that renamed it before writing the .gltf leaves
  // a new .bin beside the old .gltf.
  fs::create_directories(dir + "/measure");
  ASSERT_EQ(run("export " + dir + "/action.json -o " + dir + "/measure/door.gltf").status, 0);
  const auto pages = [](std::uintmax_t bytes) { return (bytes + 4095) / 4096; };
  const std::uintmax_t binPages = pages(fs::file_size(dir + "/measure/door.bin"));
  ASSERT_GT(pages(fs::file_size(dir + "/measure/door.gltf")), 2u);
  const std::string disk = dir + "/small";
  fs::create_directories(disk);
  const std::string size = "size=" + std::to_string((binPages + 3) * 4096);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, size.c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root and CAP_SYS_ADMIN): " << std::strerror(errno);
  }
  std::ofstream(disk + "/door.gltf") << "old json";
  std::ofstream(disk + "/door.bin") << "old bin";
  const CommandResult r = run("export " + dir + "/action.json -o " + disk + "/door.gltf");
  const std::vector<std::string> left = listing(disk);
  const std::string json = slurp(disk + "/door.gltf"), bin = slurp(disk + "/door.bin");
  ::umount2(disk.c_str(), MNT_DETACH);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_TRUE(json == "old json") << "the .gltf was replaced (" << json.size() << " bytes)";
  EXPECT_TRUE(bin == "old bin") << "the .bin was replaced (" << bin.size() << " bytes)";
  EXPECT_EQ(left, (std::vector<std::string>{"door.bin", "door.gltf"}));
}

// A learn that fails on a full disk takes back what it made: the folders it created and the
// files it began; exit 2 with the reason. The disk: a one-page tmpfs (the write probe fits,
// action.json does not).
TEST(Cli, ALearnThatFillsTheDiskLeavesNoFolderBehind) {
  const std::string dir = testing::TempDir() + "full_learn_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const RemovedAtEnd cleanup{dir};
  const std::string disk = dir + "/small";
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=4096") != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root and CAP_SYS_ADMIN): " << std::strerror(errno);
  }
  std::ofstream(disk + "/keep.txt") << "the user's";
  const CommandResult r = run("learn --control fk --seed 1 --out " + disk + "/runs/fk");
  const std::vector<std::string> left = listing(disk);
  ::umount2(disk.c_str(), MNT_DETACH);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(left, (std::vector<std::string>{"keep.txt"})) << "the folders kine learn made are still there";
}

// Ctrl-C during the learning (a real SIGINT, once the output folder is there): the folders
// kine learn made go, a folder that was there stays as it was, and the process ends by the
// signal. --gamma 0 never propagates the goal's reward, so the learning runs until stopped.
TEST(Cli, ALearnInterruptedByCtrlCRemovesTheFolderItMade) {
  const std::string dir = testing::TempDir() + "interrupted_learn_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const RemovedAtEnd cleanup{dir};
  fs::create_directories(dir + "/mine");
  std::ofstream(dir + "/mine/keep.txt") << "the user's";
  for (const std::string& out : {dir + "/runs/fk", dir + "/mine"}) {
    kine_test::BackgroundKine learn("learn --control fk --gamma 0 --epochs 100000000 --out " + out);
    const bool learning = learn.waitFor([&] { return fs::exists(out) && !fs::exists(out + "/.kine-write-test"); });
    ASSERT_TRUE(learning) << "kine learn ended or never made " << out << ": " << learn.err();
    const int status = learn.interrupt(SIGINT);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status << ": " << learn.err();
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"mine"})) << "kine learn's folders runs/fk are still there";
  EXPECT_EQ(listing(dir + "/mine"), (std::vector<std::string>{"keep.txt"}));
}

TEST(Cli, DemoWritesTheActionAndCurve) {
  const std::string dir = testing::TempDir() + "demo";
  const CommandResult r = run("demo --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(slurp(dir + "/action.json").empty());
  EXPECT_FALSE(slurp(dir + "/curve.svg").empty());
}

// Version-1 action files (tests/data/action_v1: written by kine 0.x before version 2, with the
// BVH that version exported from each) still export to the same bytes; and learning the same
// action now (a version-2 file, its poses read as recorded, nothing re-simulated) exports to
// those bytes too where the learner still finds it (fk: since the learner checks every frame
// the bake plays between two states, ik and grab learn other, clean solutions).
TEST(Cli, VersionOneActionFilesExportAsTheyAlwaysDidAndVersionTwoToTheSameBytes) {
  const std::string data = std::string(KINE_TEST_DATA) + "/action_v1/";
  const std::string dir = testing::TempDir() + "action_v1";
  std::filesystem::create_directories(dir);
  const std::string scenes = std::string(KINE_TEST_DATA) + "/../../scenes/";
  const std::pair<const char*, std::string> cases[] = {{"fk", "--control fk --seed 3"},
                                                       {"ik", "--control ik --seed 3"},
                                                       {"grab", "--task grab --control ik --seed 1 --scene " + scenes + "grab.json"}};
  for (const auto& [name, learnArgs] : cases) {
    const std::string golden = slurp(data + name + ".bvh");
    ASSERT_FALSE(golden.empty()) << name;
    const std::string v1 = std::string(data) + name + ".action.json";
    ASSERT_NE(slurp(v1).find("\"version\": 1,"), std::string::npos) << name;
    const CommandResult e1 = run("export " + v1 + " -o " + dir + "/" + name + "-v1.bvh");
    ASSERT_EQ(e1.status, 0) << e1.err;
    EXPECT_TRUE(slurp(dir + "/" + name + "-v1.bvh") == golden) << name << ": the version-1 file exports differently";
    const CommandResult verify1 = run("inspect --verify " + v1);
    EXPECT_EQ(verify1.status, 0) << verify1.err;

    if (std::string(name) != "fk") continue;
    const std::string out = dir + "/" + name;
    const CommandResult learned = run("learn " + learnArgs + " --out " + out);
    ASSERT_EQ(learned.status, 0) << learned.err;
    ASSERT_NE(slurp(out + "/action.json").find("\"version\": 2,"), std::string::npos) << name;
    const CommandResult e2 = run("export " + out + "/action.json -o " + out + "/v2.bvh");
    ASSERT_EQ(e2.status, 0) << e2.err;
    EXPECT_TRUE(slurp(out + "/v2.bvh") == golden) << name << ": the version-2 file exports differently";
    const CommandResult verify2 = run("inspect --verify " + out + "/action.json");
    EXPECT_EQ(verify2.status, 0) << verify2.err;
    EXPECT_NE(verify2.out.find("verified: the "), std::string::npos) << verify2.out;
  }
}

// A version-2 file is baked as it stands: an edited angle changes the export, and --verify says
// where the file and the task part (exit 1).
TEST(Cli, AnEditedActionExportsAsEditedAndInspectVerifySaysWhereItDiffers) {
  const std::string dir = testing::TempDir() + "edited_action";
  ASSERT_EQ(run("learn --seed 3 --out " + dir).status, 0);
  nlohmann::json j = nlohmann::json::parse(slurp(dir + "/action.json"));
  const double was = j["actions"][0]["joints"]["Bip01 R Forearm"]["flexion"];
  j["actions"][0]["joints"]["Bip01 R Forearm"]["flexion"] = was + 30;
  std::ofstream(dir + "/edited.json") << j.dump(2);
  ASSERT_EQ(run("export " + dir + "/action.json -o " + dir + "/a.bvh").status, 0);
  const CommandResult e = run("export " + dir + "/edited.json -o " + dir + "/e.bvh");
  EXPECT_TRUE(e.status == 0 || e.status == 1) << e.err;  // 1: the edited arm collides (the export says where)
  EXPECT_FALSE(slurp(dir + "/e.bvh").empty());
  EXPECT_NE(slurp(dir + "/a.bvh"), slurp(dir + "/e.bvh"));
  const CommandResult v = run("inspect --verify " + dir + "/edited.json");
  EXPECT_EQ(v.status, 1);
  EXPECT_NE(v.err.find("edited.json: does not verify: after action 1 '" + j["actions"][0]["name"].get<std::string>() + "': Bip01 R Forearm flexion is "),
            std::string::npos)
      << v.err;
  const CommandResult json = run("inspect --verify --json " + dir + "/edited.json");
  EXPECT_EQ(json.status, 1);
  const nlohmann::json summary = nlohmann::json::parse(json.out);
  EXPECT_EQ(summary["verified"], false);
  EXPECT_EQ(summary["verify_step"], 1);
  EXPECT_EQ(summary["version"], 2);
  // --verify is for action files.
  EXPECT_EQ(run("inspect --verify " + dir + "/a.bvh").status, 2);
}


// An action the learner found before it checked the frames between states (tests/data/
// baked_collision: kine 1.40 m Biped, fk, seed 1): a finger goes through the wall while the
// forearm bends. --verify fails it (exit 1), naming the action, and the frame and the pair in
// JSON; learning the same body now gives a motion that exports collision-free.
TEST(Cli, AnActionWhoseBakeCollidesDoesNotVerifyAndLearningAgainGivesACleanOne) {
  const std::string file = std::string(KINE_TEST_DATA) + "/baked_collision/fk_1.40.action.json";
  const CommandResult v = run("inspect --verify " + file);
  EXPECT_EQ(v.status, 1) << v.out << v.err;
  EXPECT_NE(v.err.find("action 5 'forearm bend' is not a legal move: it collides on its way"), std::string::npos) << v.err;
  EXPECT_NE(v.out.find("COLLISION at frame 45: Bip01 R Finger0 / wall right"), std::string::npos) << v.out;
  const CommandResult j = run("inspect --verify --json " + file);
  EXPECT_EQ(j.status, 1);
  const nlohmann::json report = nlohmann::json::parse(j.out);
  EXPECT_EQ(report["collision_free"], false);
  EXPECT_EQ(report["first_collision_frame"], 45);
  EXPECT_EQ(report["verified"], false);

  const std::string dir = testing::TempDir() + "baked_collision";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/body.json") << R"({"height": 1.4})";
  ASSERT_EQ(run("learn --character " + dir + "/body.json --control fk --out " + dir + "/again").status, 0);
  const CommandResult e = run("export " + dir + "/again/action.json -o " + dir + "/again.bvh");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("collision-free"), std::string::npos) << e.out;
  EXPECT_EQ(run("inspect --verify " + dir + "/again/action.json").status, 0);
}

}  // namespace

namespace {
// The last guard: a solution whose bake collides is never counted as solved. The learner checks
// every frame the bake plays, so only `--check states` (the paper's check) finds one: the
// 1.70 m Biped, ik, seed 1, reaches through the knob with its forearm at frame 25. Exit 1, said,
// the file marked unsolved; the default check finds a clean one.
TEST(Cli, ASolutionWhoseBakeCollidesIsNotCountedAsSolved) {
  const std::string dir = testing::TempDir() + "unclean_states";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/body.json") << R"({"height": 1.7})";
  const CommandResult r = run("learn --character " + dir + "/body.json --control ik --check states --out " + dir + "/states");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("not counted as solved: seed 1: the baked motion collides at frame"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("so it is not counted"), std::string::npos) << r.err;
  const nlohmann::json action = nlohmann::json::parse(slurp(dir + "/states/action.json"));
  EXPECT_EQ(action["solved"], false);
  EXPECT_EQ(run("inspect --verify " + dir + "/states/action.json").status, 1);

  const CommandResult clean = run("learn --character " + dir + "/body.json --control ik --out " + dir + "/frames");
  EXPECT_EQ(clean.status, 0) << clean.err;
  EXPECT_EQ(run("inspect --verify " + dir + "/frames/action.json").status, 0);
  EXPECT_EQ(run("learn --control ik --check everything --out " + dir + "/bad").status, 2);
}
}  // namespace
