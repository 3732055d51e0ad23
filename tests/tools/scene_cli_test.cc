// Scene files as a user gives them to kine: a furnished room still solves (its obstacles in the
// action file, exported and drawn), a doorway blocked by a crate is said to be unsolvable at
// once, a start inside a pillar is the scene file's mistake, and kine scene inspect reports
// the boxes a mesh became.
#include <filesystem>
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
