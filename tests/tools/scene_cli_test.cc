// Scene files as a user gives them to kine: a furnished room still solves (its obstacles in the
// action file, exported and drawn), a doorway blocked by a crate is said to be unsolvable at
// once, a start inside a pillar is the scene file's mistake, and kine scene inspect reports
// the boxes a mesh became.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/cli_run.h"

namespace {

using kine_test::runKine;

const std::string kScenes = std::string(KINE_TEST_DATA) + "/scenes/";
const std::string kExamples = std::string(KINE_TEST_DATA) + "/../../scenes/";  // the shipped examples

std::string work() {
  const std::string d = testing::TempDir() + "kine_scene_cli_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

TEST(SceneCli, AFurnishedRoomSolvesAndItsObstaclesTravelWithTheAction) {
  const std::string out = work() + "/furnished";
  const auto r = runKine("learn --scene " + kExamples + "furnished.json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json action = nlohmann::json::parse(kine_test::slurpFile(out + "/action.json"));
  ASSERT_TRUE(action["scene"].contains("obstacles"));
  std::vector<std::string> names;
  for (const auto& o : action["scene"]["obstacles"]) names.push_back(o["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"table", "bench box 1", "bench box 2"}));
  // Read back (the task rebuilt with its obstacles), exported and drawn.
  EXPECT_EQ(runKine("inspect " + out + "/action.json").status, 0);
  const auto e = runKine("export " + out + "/action.json -o " + out + "/door.glb");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("collision-free"), std::string::npos) << e.out;
  EXPECT_EQ(runKine("render " + out + "/action.json -o " + out + "/strip.png --frames 3 --size 600x240").status, 0);
}

TEST(SceneCli, ABlockedDoorwayIsUnsolvableAtOnceAndNothingIsWritten) {
  const std::string out = work() + "/blocked";
  // The largest epoch limit: were the answer to wait for the epochs, this test would outlast
  // its ctest TIMEOUT (120 s) by far.
  const auto r = runKine("learn --scene " + kScenes + "blocked_doorway.json --epochs 100000000 --out " + out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("unsolvable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("breadth-first search"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/action.json"));
}

TEST(SceneCli, AStartInsideAnObstacleIsTheSceneFilesMistake) {
  const auto r = runKine("learn --scene " + kScenes + "start_inside.json --out " + work() + "/inside");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("start_inside.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'pillar'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("start clear of it"), std::string::npos) << r.err;
}

TEST(SceneCli, AFarWallGrowsTheRouteAndStillSolves) {
  const std::string out = work() + "/far";
  const auto r = runKine("learn --scene " + kScenes + "far_wall.json --out " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_TRUE(summary["solved"].get<bool>());
  // 2 m to walk in 35 cm steps: more than the paper's 3 steps ahead, so more positions.
  EXPECT_GT(summary["states"].get<int>(), 11520);
  const nlohmann::json action = nlohmann::json::parse(kine_test::slurpFile(out + "/action.json"));
  EXPECT_GT(action["task"]["walk_ahead"].get<int>(), 3);
  // The file reads back to the same route (re-simulated on read) and exports.
  EXPECT_EQ(runKine("export " + out + "/action.json -o " + out + "/far.bvh").status, 0);
}

TEST(SceneCli, InspectReportsTheBoxesAMeshBecame) {
  const auto r = runKine("scene inspect " + kExamples + "furnished.json --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["objects"].size(), 8u);
  ASSERT_EQ(j["meshes"].size(), 1u);
  EXPECT_EQ(j["meshes"][0]["name"], "bench");
  EXPECT_EQ(j["meshes"][0]["parts"][0]["boxes"], 2);
  EXPECT_GT(j["meshes"][0]["parts"][0]["one_box_tightness"].get<double>(), 1.5);
  const auto text = runKine("scene inspect " + kExamples + "furnished.json");
  EXPECT_NE(text.out.find("tightness"), std::string::npos);
  const auto bad = runKine("scene inspect " + kScenes + "missing.json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(runKine("scene").status, 2);
}

}  // namespace

namespace {

// The GLB's JSON chunk.
nlohmann::json glbJson(const std::string& path) {
  const std::string bytes = kine_test::slurpFile(path);
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

TEST(SceneCli, TheGrabTaskTakesTheCupOffTheTableAndItsExportsCarryIt) {
  const std::string out = work() + "/grab";
  const auto r = runKine("learn --task grab --scene " + kExamples + "grab.json --control ik --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("grasp (hand closes on the cup)"), std::string::npos) << r.out;
  const nlohmann::json action = nlohmann::json::parse(kine_test::slurpFile(out + "/action.json"));
  EXPECT_EQ(action["task"]["type"], "grab");
  const nlohmann::json& start = action["start"]["object"];
  const nlohmann::json& end = action["actions"].back()["object"];
  EXPECT_EQ(action["actions"].back()["hand"], "holding");
  EXPECT_GE(end[1].get<double>() - start[1].get<double>(), 0.2 - 1e-4);
  // Read back, exported: the cup's carrier node is animated, lifted by the end.
  const auto e = runKine("export " + out + "/action.json -o " + out + "/grab.glb");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.out.find("collision-free"), std::string::npos) << e.out;
  const nlohmann::json g = glbJson(out + "/grab.glb");
  int carrier = -1;
  for (std::size_t n = 0; n < g["nodes"].size(); ++n) {
    if (g["nodes"][n].value("name", "") == "cup carrier") carrier = static_cast<int>(n);
  }
  ASSERT_GE(carrier, 0);
  bool animated = false;
  for (const auto& c : g["animations"][0]["channels"]) {
    animated = animated || (c["target"]["node"] == carrier && c["target"]["path"] == "translation");
  }
  EXPECT_TRUE(animated);
  const auto ms = runKine("export " + out + "/action.json -o " + out + "/grab.ms");
  ASSERT_EQ(ms.status, 0) << ms.err;
  EXPECT_NE(kine_test::slurpFile(out + "/grab.ms").find("kineMover1.pos = "), std::string::npos);
  EXPECT_EQ(runKine("render " + out + "/action.json -o " + out + "/strip.png --frames 3 --size 600x240").status, 0);
  // The file as learned verifies; the recorded hand and cup are checked against the simulation.
  const auto verified = runKine("inspect --verify " + out + "/action.json");
  EXPECT_EQ(verified.status, 0) << verified.err;
  EXPECT_NE(verified.out.find("verified: the "), std::string::npos) << verified.out;
  EXPECT_NE(verified.out.find("root and object within 0.1 mm) and reach the goal"), std::string::npos) << verified.out;
  nlohmann::json edited = action;
  edited["actions"].back()["object"] = {5, 5, 5};
  std::ofstream(out + "/edited.json") << edited.dump(2);
  const auto bad = runKine("inspect --verify " + out + "/edited.json");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("edited.json: does not verify: after action " + std::to_string(edited["actions"].size())), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("the cup is at [5, 5, 5]; the task simulates ["), std::string::npos) << bad.err;
  // A hand that closes on an action other than the grasp is a malformed file (exit 2).
  nlohmann::json elsewhere = action;
  ASSERT_NE(elsewhere["actions"][0]["name"], "grasp");
  elsewhere["actions"][0]["hand"] = "closes";
  std::ofstream(out + "/elsewhere.json") << elsewhere.dump(2);
  const auto notGrasp = runKine("export " + out + "/elsewhere.json -o " + out + "/elsewhere.glb");
  EXPECT_EQ(notGrasp.status, 2);
  EXPECT_NE(notGrasp.err.find("expected the hand to close only on the grasp action (in action 1"), std::string::npos) << notGrasp.err;
  // A hand that closes where the simulation has it open is a malformed file (exit 2).
  nlohmann::json early = action;
  early["actions"][0]["hand"] = "holding";
  std::ofstream(out + "/early.json") << early.dump(2);
  const auto malformed = runKine("export " + out + "/early.json -o " + out + "/early.glb");
  EXPECT_EQ(malformed.status, 2);
  EXPECT_NE(malformed.err.find("expected \"open\" or \"closes\" (in action 1"), std::string::npos) << malformed.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/early.glb"));
}

TEST(SceneCli, AGrabWithoutItsObjectIsTheSceneFilesMistakeAndAnUnreachableCupIsUnsolvable) {
  const auto missing = runKine("learn --task grab --object vase --scene " + kExamples + "grab.json --out " + work() + "/vase");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("grab.json"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("'vase'"), std::string::npos) << missing.err;
  // fk's 20-degree steps never bring the palm beside this cup: said at once.
  const std::string out = work() + "/grab_fk";
  const auto fk = runKine("learn --task grab --control fk --scene " + kExamples + "grab.json --out " + out);
  EXPECT_EQ(fk.status, 1);
  EXPECT_NE(fk.err.find("unsolvable"), std::string::npos) << fk.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/action.json"));
  EXPECT_EQ(runKine("learn --task lift --out " + work() + "/lift").status, 2);
  const auto low = runKine("learn --task grab --lift 0.05 --scene " + kExamples + "grab.json --out " + work() + "/low");
  EXPECT_EQ(low.status, 2);
  EXPECT_NE(low.err.find("--lift: expected more than 0.11 m"), std::string::npos) << low.err;
}

}  // namespace

namespace {

TEST(SceneCli, AGoalRegionEndsTheWalkInsideItAndOneBeforeTheWallIsRefused) {
  const std::string out = work() + "/goal";
  const auto r = runKine("learn --scene " + kScenes + "goal_far.json --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json action = nlohmann::json::parse(kine_test::slurpFile(out + "/action.json"));
  ASSERT_TRUE(action["scene"].contains("goal"));
  const double z = action["actions"].back()["root"][2].get<double>();
  EXPECT_GE(z, 1.6 - 1e-4);
  EXPECT_LE(z, 2.2 + 1e-4);
  // The goal travels with the action: read back, exported, drawn.
  EXPECT_EQ(runKine("export " + out + "/action.json -o " + out + "/door.glb").status, 0);
  EXPECT_EQ(runKine("render " + out + "/action.json -o " + out + "/strip.png --frames 3 --size 600x240").status, 0);
  const auto inspect = runKine("scene inspect " + kScenes + "goal_far.json");
  EXPECT_NE(inspect.out.find("goal region: at (0.000, 0.000, 1.900)"), std::string::npos) << inspect.out;
  const auto behind = runKine("learn --scene " + kScenes + "goal_behind.json --out " + work() + "/behind");
  EXPECT_EQ(behind.status, 2);
  EXPECT_NE(behind.err.find("goal_behind.json: door scene goal: expected the region beyond the wall"), std::string::npos) << behind.err;
}

// A start in the room: the scene file gives the obstacles and the goal in the room's frame and
// where the character stands there. Learning sees the same room as the one written in the
// character's frame (the same actions); the exports stand in the room: every joint at every
// frame is the character-frame export moved by the start (read back with kine inspect --world).
TEST(SceneCli, AStartInTheRoomLearnsTheSameActionAndExportsItWhereTheRoomHasIt) {
  const std::string dir = work() + "/room";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/local.json") << R"({"format": "kine-scene", "version": 1,
    "obstacles": [{"name": "crate", "box": [0.4, 0.5, 0.4], "position": [-0.9, 0.25, 0.2], "rotation_degrees": [0, 30, 0]}],
    "goal": {"box": [1.0, 0.1, 0.6], "position": [0, 0, 1.9]}})";
  // Heading 90 (facing +X) at (3, 0, -2): a character-frame point (x, y, z) is at (3 + z, y, -2 - x).
  std::ofstream(dir + "/room.json") << R"({"format": "kine-scene", "version": 1,
    "start": {"position": [3, 0, -2], "heading_degrees": 90},
    "obstacles": [{"name": "crate", "box": [0.4, 0.5, 0.4], "position": [3.2, 0.25, -1.1], "rotation_degrees": [0, 120, 0]}],
    "goal": {"box": [1.0, 0.1, 0.6], "position": [4.9, 0, -2], "rotation_degrees": [0, 90, 0]}})";
  const auto inspect = runKine("scene inspect " + dir + "/room.json");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("start at (3.000, 0.000, -2.000), heading 90.0 degrees (facing 1.000, 0.000, 0.000)"), std::string::npos)
      << inspect.out;
  EXPECT_NE(inspect.out.find("knob: at (3.520, 1.000, -1.620)"), std::string::npos) << inspect.out;  // the room's
  for (const char* name : {"local", "room"}) {
    const auto r = runKine(std::string("learn --seed 2 --scene ") + dir + "/" + name + ".json --out " + dir + "/" + name);
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_EQ(runKine(std::string("export ") + dir + "/" + name + "/action.json -o " + dir + "/" + name + ".glb").status, 0);
    ASSERT_EQ(runKine(std::string("export ") + dir + "/" + name + "/action.json -o " + dir + "/" + name + ".bvh").status, 0);
  }
  const nlohmann::json local = nlohmann::json::parse(kine_test::slurpFile(dir + "/local/action.json"));
  const nlohmann::json room = nlohmann::json::parse(kine_test::slurpFile(dir + "/room/action.json"));
  ASSERT_EQ(local["actions"].size(), room["actions"].size());
  for (std::size_t k = 0; k < local["actions"].size(); ++k) EXPECT_EQ(local["actions"][k]["name"], room["actions"][k]["name"]) << k;
  EXPECT_EQ(room["scene"]["start"]["heading_degrees"], 90.0);
  EXPECT_FALSE(local["scene"].contains("start"));
  EXPECT_EQ(runKine("inspect --verify " + dir + "/room/action.json").status, 0);
  // kine convert writes the room's frame as kine export does: every joint both write where the
  // export has it (convert adds end joints of its own).
  ASSERT_EQ(runKine("convert " + dir + "/room/action.json -o " + dir + "/room-converted.bvh").status, 0);
  {
    const nlohmann::json e = nlohmann::json::parse(runKine("inspect --world --json " + dir + "/room.bvh").out);
    const nlohmann::json c = nlohmann::json::parse(runKine("inspect --world --json " + dir + "/room-converted.bvh").out);
    ASSERT_EQ(e["frames"].size(), c["frames"].size());
    int compared = 0;
    double worst = 0.0;
    for (std::size_t j = 0; j < e["joints"].size(); ++j) {
      for (std::size_t k = 0; k < c["joints"].size(); ++k) {
        if (c["joints"][k] != e["joints"][j]) continue;
        ++compared;
        for (std::size_t f = 0; f < e["frames"].size(); ++f) {
          for (int x = 0; x < 3; ++x) worst = std::max(worst, std::fabs(e["frames"][f][j][x].get<double>() - c["frames"][f][k][x].get<double>()));
        }
      }
    }
    EXPECT_GT(compared, 20);
    EXPECT_LT(worst, 0.01) << "centimetres";
  }
  for (const char* ext : {".glb", ".bvh"}) {
    const auto a = runKine("inspect --world --json " + dir + "/local" + ext);
    const auto b = runKine("inspect --world --json " + dir + "/room" + ext);
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    const nlohmann::json wa = nlohmann::json::parse(a.out), wb = nlohmann::json::parse(b.out);
    const double unit = std::string(ext) == ".bvh" ? 100.0 : 1.0;  // the BVH's centimetres
    ASSERT_EQ(wa["frames"].size(), wb["frames"].size());
    double worst = 0.0;
    for (std::size_t f = 0; f < wa["frames"].size(); ++f) {
      for (std::size_t j = 0; j < wa["frames"][f].size(); ++j) {
        const auto& p = wa["frames"][f][j];
        const auto& q = wb["frames"][f][j];
        const double x = p[0].get<double>() / unit, y = p[1].get<double>() / unit, z = p[2].get<double>() / unit;
        const double want[3] = {3.0 + z, y, -2.0 - x};
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(q[c].get<double>() / unit - want[c]));
      }
    }
    EXPECT_LT(worst, 1e-4) << ext;
  }
}

// Rooms behind rooms: a second wall beyond the door, with a doorway of its own. The walk ends
// through the last doorway (the route grows to it); a second wall whose doorway is off the
// character's way makes the scene unsolvable, said at once.
TEST(SceneCli, ASecondWallsDoorwayIsWalkedThroughAndOneOffTheWayIsUnsolvable) {
  const std::string dir = work() + "/walls";
  std::filesystem::create_directories(dir);
  const auto r = runKine("learn --scene " + kExamples + "two_rooms.json --out " + dir + "/two");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(kine_test::slurpFile(dir + "/two/action.json"));
  ASSERT_EQ(a["scene"]["walls"].size(), 1u);
  const double far = a["scene"]["walls"][0]["distance"].get<double>() + a["scene"]["walls"][0]["thickness"].get<double>();
  const double end = a["actions"].back()["root"][2].get<double>();
  EXPECT_GT(end, far) << "the walk ends before the hall wall's far face";
  // Not one step more than passing it takes: before the last step the root was less than one
  // step (35 cm) past the far face; the body behind it had not passed.
  double before = 0.0;
  for (std::size_t k = 0; k + 1 < a["actions"].size(); ++k) before = std::max(before, a["actions"][k]["root"][2].get<double>());
  EXPECT_LT(before, far + 0.35);
  EXPECT_NEAR(end - before, 0.35, 1e-4);
  EXPECT_EQ(runKine("inspect --verify " + dir + "/two/action.json").status, 0);
  const auto glb = runKine("export " + dir + "/two/action.json -o " + dir + "/two.glb");
  EXPECT_EQ(glb.status, 0) << glb.err;
  EXPECT_NE(kine_test::slurpFile(dir + "/two.glb").find("hall wall lintel"), std::string::npos);

  std::ofstream(dir + "/off.json") << R"({"format": "kine-scene", "version": 1,
    "walls": [{"name": "hall wall", "distance": 1.9, "doorway": {"width": 0.8, "height": 2.1, "offset": 1.4}}]})";
  const auto off = runKine("learn --scene " + dir + "/off.json --out " + dir + "/off");
  EXPECT_EQ(off.status, 1) << off.err;
  EXPECT_NE(off.err.find("unsolvable"), std::string::npos) << off.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/off/action.json"));
}

// A door that swings toward the character: pulled open, the character steps back holding the
// knob, lets go once clear of the swing, and walks through; the action file says where the
// door is held, verifies and exports collision-free. A wrong door state in the file, a swing
// that is neither way, and a knob too low to pull from are said.
TEST(SceneCli, ADoorThatSwingsTowardTheCharacterIsPulledOpenSteppingBackFirst) {
  const std::string dir = work() + "/pull";
  std::filesystem::create_directories(dir);
  const auto inspect = runKine("scene inspect " + kExamples + "pull.json");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_NE(inspect.out.find("toward the character (pulled)"), std::string::npos) << inspect.out;
  const auto r = runKine("learn --scene " + kExamples + "pull.json --out " + dir + "/a");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(kine_test::slurpFile(dir + "/a/action.json"));
  EXPECT_EQ(a["scene"]["swing"], "toward");
  EXPECT_EQ(a["task"]["door_model"], "markov");
  const double start = a["start"]["root"][2].get<double>();
  std::vector<std::string> states;
  int released = -1;
  for (std::size_t k = 0; k < a["actions"].size(); ++k) {
    states.push_back(a["actions"][k]["door"]);
    if (states.back() == "swings open") released = static_cast<int>(k);
  }
  ASSERT_GE(released, 0);
  EXPECT_EQ(std::count(states.begin(), states.end(), "opens"), 1);
  EXPECT_GE(std::count(states.begin(), states.end(), "held"), 1);
  EXPECT_LT(a["actions"][released]["root"][2].get<double>(), start - 0.3) << "let go only after stepping back";
  EXPECT_EQ(states.back(), "open");
  EXPECT_EQ(runKine("inspect --verify " + dir + "/a/action.json").status, 0);
  const auto bvh = runKine("export " + dir + "/a/action.json -o " + dir + "/pull.bvh");
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  EXPECT_NE(bvh.out.find("collision-free"), std::string::npos) << bvh.out;

  // "open" where the door is held: refused at its line.
  std::string text = kine_test::slurpFile(dir + "/a/action.json");
  const std::size_t at = text.find("\"door\": \"held\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen("\"door\": \"held\""), "\"door\": \"open\"");
  std::ofstream(dir + "/edited.json") << text;
  const auto edited = runKine("export " + dir + "/edited.json -o " + dir + "/edited.bvh");
  EXPECT_EQ(edited.status, 2) << edited.err;
  EXPECT_NE(edited.err.find("edited.json:"), std::string::npos) << edited.err;
  EXPECT_NE(edited.err.find("pulled open"), std::string::npos) << edited.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/edited.bvh"));

  // A pulled door's file that says its door model is external: the door is always in the state.
  std::string external = kine_test::slurpFile(dir + "/a/action.json");
  const std::size_t model = external.find("\"door_model\": \"markov\"");
  ASSERT_NE(model, std::string::npos);
  external.replace(model, std::strlen("\"door_model\": \"markov\""), "\"door_model\": \"external\"");
  std::ofstream(dir + "/external.json") << external;
  const auto ext = runKine("inspect " + dir + "/external.json");
  EXPECT_EQ(ext.status, 2) << ext.err;
  EXPECT_NE(ext.err.find("external.json:"), std::string::npos) << ext.err;
  EXPECT_NE(ext.err.find("expected markov"), std::string::npos) << ext.err;

  std::ofstream(dir + "/sideways.json") << R"({"format": "kine-scene", "version": 1, "door": {"swing": "sideways"}})";
  const auto sideways = runKine("learn --scene " + dir + "/sideways.json --out " + dir + "/s");
  EXPECT_EQ(sideways.status, 2);
  EXPECT_NE(sideways.err.find("sideways.json:1:"), std::string::npos) << sideways.err;
  EXPECT_NE(sideways.err.find("\"away\" or \"toward\""), std::string::npos) << sideways.err;

  // Pulled with one hand: both arms are refused.
  const auto both = runKine("learn --scene " + kExamples + "pull.json --arm both --out " + dir + "/both");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("pulled open with one hand"), std::string::npos) << both.err;

  // The paper's knob height, 1.0 m: out of the 1.75 m Biped's reach from where the body clears the swing.
  std::ofstream(dir + "/low.json") << R"({"format": "kine-scene", "version": 1, "door": {"swing": "toward"}})";
  const auto low = runKine("learn --scene " + dir + "/low.json --out " + dir + "/low");
  EXPECT_EQ(low.status, 1) << low.err;
  EXPECT_NE(low.err.find("unsolvable"), std::string::npos) << low.err;
}

}  // namespace
