// The scene file's reader (formats/scene_json.h): the flat and versioned forms, meshes fitted
// into boxes, the round trip through sceneToJson, and every malformed file named at its line
// and column.
#include "formats/scene_json.h"

#include <cmath>
#include <functional>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "tests/formats/json_file_cases.h"

namespace kine::formats {
namespace {

using test::BadFile;
using test::error;
using test::expectErrors;
using test::write;

TEST(SceneJson, ReadsAFlatSceneFile) {
  const learn::DoorSceneOptions s = readSceneJson(write("s.json", R"({"wall_distance": 0.5, "knob_height": 0.95})"));
  EXPECT_FLOAT_EQ(s.wall_distance, 0.5f);
  EXPECT_FLOAT_EQ(s.knob_height, 0.95f);
}

TEST(SceneJson, MalformedFlatSceneFiles) {
  const std::string floats = "a number a float can hold (0, or a magnitude from 1.2e-38 to 3.4e38)";
  const BadFile cases[] = {
      {"unknown field", "{@\"wall\": 1}",
       "expected one of door_clearance, door_height, door_thickness, door_width, hinge_on_left, knob_height, knob_inset, knob_size, "
       "max_open_degrees, type, wall_distance, wall_height, wall_thickness, wall_width, found \"wall\""},
      {"knob height is text", "{\n  \"knob_height\": @\"high\"\n}", "expected a number for \"knob_height\", found \"high\""},
      {"wall distance too small", "{\"wall_distance\": @0.001}", "door scene wall_distance: expected 0.05 to 10 metres, got 0.001"},
      {"wall distance a float cannot hold", "{\"wall_distance\": @1e-40}", "expected " + floats + " for \"wall_distance\", found 1e-40"},
      {"wall distance 1e-30", "{\"wall_distance\": @1e-30}", "door scene wall_distance: expected 0.05 to 10 metres, got 1e-30"},
      {"wall distance past a float", "{\"wall_distance\": @1e39}", "expected " + floats + " for \"wall_distance\", found 1e+39"},
      {"wall distance too far", "{\"wall_distance\": @100}", "door scene wall_distance: expected 0.05 to 10 metres, got 100"},
      {"wall thickness zero", "{\"wall_thickness\": @0}", "door scene wall_thickness: expected 0.02 to 2 metres, got 0"},
      {"door width huge", "{\"door_width\": @100, \"wall_width\": 40}", "door scene door_width: expected 0.3 to 5 metres, got 100"},
      {"negative clearance", "{\"door_clearance\": @-0.01}", "door scene door_clearance: expected 0 to 0.1 metres, got -0.01"},
      {"knob off the panel", "{\"knob_inset\": @2}", "door scene knob_inset: expected the knob on the panel, got 2"},
      {"knob above the door", "{\"knob_height\": @2.5}", "door scene knob_height: expected the knob on the panel, got 2.5"},
      {"door thicker than the wall", "{\"door_thickness\": @0.3}",
       "door scene door_thickness: expected at most the wall thickness 0.15 metres, got 0.3"},
      {"doorway wider than the wall", "@{\"wall_width\": 0.9}",
       "door scene: expected the doorway (0.920000 x 2.010000 m) to fit inside the wall"},
      {"hinge side a number", "{\"hinge_on_left\": @1}", "expected true or false for \"hinge_on_left\", found 1"},
      {"open too far", "{\"max_open_degrees\": @500}", "door scene max_open_degrees: expected (0, 180], got 500"},
      {"type", "{\"type\": @\"window\"}", "expected \"door\" for \"type\", found \"window\""},
      {"not an object", "@\"door\"", "expected a JSON object describing a door scene, found \"door\""},
  };
  expectErrors("scene", [](const std::string& p) { readSceneJson(p); }, cases);
}

TEST(SceneJson, NotAFileIsAnError) {
  EXPECT_EQ(error([&] { readSceneJson("/dev/null"); }), "/dev/null: expected a regular file, found a character device");
}

const std::string kScenes = std::string(KINE_TEST_DATA) + "/scenes/";
const std::string kExamples = std::string(KINE_TEST_DATA) + "/../../scenes/";  // the shipped examples

TEST(SceneFile, TheShippedDefaultIsTheBuiltInScene) {
  const SceneFile f = readSceneFile(std::string(KINE_TEST_DATA) + "/../../scenes/door.json");
  EXPECT_EQ(f.version, 1);
  const Scene shipped = learn::makeDoorScene(f.options), builtIn = learn::makeDoorScene(learn::DoorSceneOptions{});
  ASSERT_EQ(shipped.objects.size(), builtIn.objects.size());
  for (std::size_t i = 0; i < shipped.objects.size(); ++i) {
    EXPECT_EQ(shipped.objects[i].name, builtIn.objects[i].name);
    EXPECT_EQ(shipped.objects[i].box.center, builtIn.objects[i].box.center) << shipped.objects[i].name;
    EXPECT_EQ(shipped.objects[i].box.half_extents, builtIn.objects[i].box.half_extents) << shipped.objects[i].name;
  }
  EXPECT_EQ(shipped.hinges[0].pivot, builtIn.hinges[0].pivot);
  EXPECT_EQ(f.options.max_open_degrees, learn::DoorSceneOptions{}.max_open_degrees);
}

TEST(SceneFile, BoxesAndAMeshBecomeObstaclesThatCoverTheMesh) {
  const SceneFile f = readSceneFile(kExamples + "furnished.json");
  ASSERT_EQ(f.meshes.size(), 1u);
  const SceneMeshReport& bench = f.meshes[0];
  EXPECT_EQ(bench.triangles, 20);
  ASSERT_EQ(bench.parts.size(), 1u);
  // The L is concave: one box around it would be 1.6 times its hull; the tree's two boxes are
  // the seat and the back, together less than the hull (which fills the L's hollow).
  EXPECT_EQ(bench.parts[0].boxes, 2);
  EXPECT_GT(bench.parts[0].one_box_tightness, 1.5);
  EXPECT_LT(bench.parts[0].tightness, 1.0);
  // The seat (0.5 x 0.08 x 0.45 m) and the back (0.08 x 0.9 x 0.45 m): 0.018 + 0.0324 m^3.
  EXPECT_NEAR(bench.parts[0].box_volume, 0.018 + 0.0324, 1e-4);
  ASSERT_EQ(f.options.obstacles.size(), 3u);
  EXPECT_EQ(f.options.obstacles[0].name, "table");
  EXPECT_NEAR(f.options.obstacles[0].box.half_extents.y, 0.375f, 1e-6f);
  // Every vertex of the placed mesh lies in one of its boxes: the mesh is read here with its
  // own transform (rotated -90 degrees about Y, moved to (0.9, 0, -0.6)).
  std::ifstream obj(kExamples + "bench_l.obj");
  std::string tag;
  int vertices = 0;
  for (std::string line; std::getline(obj, line);) {
    std::istringstream in(line);
    glm::vec3 v;
    if (!(in >> tag) || tag != "v" || !(in >> v.x >> v.y >> v.z)) continue;
    const glm::vec3 placed(0.9f - v.z, v.y, -0.6f + v.x);  // Ry(-90): (x, y, z) -> (-z, y, x)
    bool inside = false;
    for (std::size_t b = 1; b < 3; ++b) {
      const Obb& box = f.options.obstacles[b].box;
      const glm::vec3 d = placed - box.center;
      bool in3 = true;
      for (int k = 0; k < 3; ++k) in3 = in3 && std::fabs(glm::dot(d, box.axes[k])) <= box.half_extents[k] + 1e-4f;
      inside = inside || in3;
    }
    EXPECT_TRUE(inside) << "vertex " << vertices << " at " << placed.x << ", " << placed.y << ", " << placed.z;
    ++vertices;
  }
  EXPECT_EQ(vertices, 12);
}

TEST(SceneFile, RoundTripsThroughItsJson) {
  const SceneFile f = readSceneFile(kExamples + "furnished.json");
  learn::DoorSceneOptions changed = f.options;
  changed.hinge_on_left = false;
  changed.max_open_degrees = 75.0f;
  changed.knob_height = 0.95f;
  // Near the gimbal (Y at -89.9 degrees) and at it: the same box comes back.
  for (const glm::vec3 degrees : {glm::vec3(10.0f, -89.9f, -120.0f), glm::vec3(90.0f, 90.0f, 37.0f)}) {
    const glm::quat q = glm::angleAxis(glm::radians(degrees.z), glm::vec3(0, 0, 1)) * glm::angleAxis(glm::radians(degrees.y), glm::vec3(0, 1, 0)) *
                        glm::angleAxis(glm::radians(degrees.x), glm::vec3(1, 0, 0));
    changed.obstacles.push_back({"tilted " + std::to_string(changed.obstacles.size()), Obb{{3, 1, 2}, glm::mat3_cast(q), {0.5f, 1.0f, 1.5f}}});
  }
  changed.goal = Obb{{0.2f, 0.0f, 2.1f}, glm::mat3_cast(glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0))), {0.5f, 0.05f, 0.4f}};
  learn::SceneWall hall;
  hall.name = "hall";
  hall.distance = 2.5f;
  hall.doorway_offset = -0.25f;
  learn::SceneWall solid;
  solid.name = "back";
  solid.distance = 5.0f;
  solid.doorway = false;
  changed.walls = {hall, solid};
  changed.start_position = glm::vec3(2.5f, 0.1f, -4.0f);
  changed.start_heading_degrees = -135.0f;
  const std::string path = write("roundtrip-scene.json", sceneToJson(changed).dump(2));
  const SceneFile back = readSceneFile(path);
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(back.options.start_position[k], changed.start_position[k]);
  EXPECT_FLOAT_EQ(back.options.start_heading_degrees, -135.0f);
  ASSERT_EQ(back.options.walls.size(), 2u);
  EXPECT_EQ(back.options.walls[0].name, "hall");
  EXPECT_FLOAT_EQ(back.options.walls[0].distance, 2.5f);
  EXPECT_FLOAT_EQ(back.options.walls[0].doorway_offset, -0.25f);
  EXPECT_FLOAT_EQ(back.options.walls[0].doorway_width, hall.doorway_width);
  EXPECT_TRUE(back.options.walls[0].doorway);
  EXPECT_FALSE(back.options.walls[1].doorway);
  // Without a start, none is written.
  EXPECT_FALSE(sceneToJson(f.options).contains("start"));
  ASSERT_TRUE(back.options.goal.has_value());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(back.options.goal->center[k], changed.goal->center[k], 2e-6f);
    EXPECT_NEAR(back.options.goal->half_extents[k], changed.goal->half_extents[k], 2e-6f);
    EXPECT_NEAR(std::fabs(glm::dot(back.options.goal->axes[k], changed.goal->axes[k])), 1.0f, 1e-6f);
  }
  EXPECT_EQ(back.version, 1);
  EXPECT_TRUE(back.meshes.empty());  // the mesh came back as its boxes, by value
  EXPECT_EQ(back.options.hinge_on_left, false);
  EXPECT_FLOAT_EQ(back.options.max_open_degrees, 75.0f);
  EXPECT_FLOAT_EQ(back.options.knob_height, 0.95f);
  ASSERT_EQ(back.options.obstacles.size(), changed.obstacles.size());
  for (std::size_t i = 0; i < changed.obstacles.size(); ++i) {
    const Obb &a = changed.obstacles[i].box, &b = back.options.obstacles[i].box;
    EXPECT_EQ(back.options.obstacles[i].name, changed.obstacles[i].name);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.center[k], b.center[k], 2e-6f);
      EXPECT_NEAR(a.half_extents[k], b.half_extents[k], 2e-6f);
      // The same box whatever the signs of its axes.
      EXPECT_NEAR(std::fabs(glm::dot(a.axes[k], b.axes[k])), 1.0f, 1e-6f) << changed.obstacles[i].name << " axis " << k;
    }
  }
}

TEST(SceneFile, MalformedSceneFiles) {
  const BadFile cases[] = {
      {"version", R"({"format": "kine-scene", "version": @2})", "expected a whole number from 1 to 1 for \"version\", found 2"},
      {"format", R"({"format": @"kine-room", "version": 1})", "expected \"kine-scene\" for \"format\", found \"kine-room\""},
      {"unknown key", "{\"format\": \"kine-scene\", \"version\": 1,\n \"obstacles\": [{\"name\": \"t\", \"box\": [1, 1, 1], @\"colour\": 3}]}",
       "expected one of box, mesh, name, position, rotation_degrees, scale, found \"colour\""},
      {"wrong type", R"({"format": "kine-scene", "version": 1, "obstacles": [{"name": "t", "box": @"big"}]})",
       "expected [width, height, depth] in metres for \"obstacles[0].box\", found \"big\""},
      {"both", R"({"format": "kine-scene", "version": 1, "obstacles": [@{"name": "t", "box": [1, 1, 1], "mesh": "a.obj"}]})",
       "expected an obstacle with either \"box\" or \"mesh\", found both"},
      {"duplicate", R"({"format": "kine-scene", "version": 1, "obstacles": [{"name": "t", "box": [1, 1, 1]}, @{"name": "t", "box": [1, 1, 1]}]})",
       "door scene obstacle 't': expected a name no other object has"},
      {"a door's name", R"({"format": "kine-scene", "version": 1, "obstacles": [@{"name": "knob", "box": [1, 1, 1]}]})",
       "door scene obstacle 'knob': expected a name no other object has"},
      {"hinge", R"({"format": "kine-scene", "version": 1, "door": {"hinge": @"up"}})",
       "expected \"left\" or \"right\" (the character's side of the hinge) for \"door.hinge\", found \"up\""},
      {"goal key", R"({"format": "kine-scene", "version": 1, "goal": {"box": [1, 1, 1], @"radius": 2}})",
       "expected one of box, position, rotation_degrees, found \"radius\""},
      {"goal box", R"({"format": "kine-scene", "version": 1, "goal": @{"position": [0, 0, 2]}})", "expected a goal region with a \"box\", found none"},
      {"start key", R"({"format": "kine-scene", "version": 1, "start": {"position": [1, 0, 2], @"heading": 90}})",
       "expected one of heading_degrees, position, found \"heading\""},
      {"start heading", R"({"format": "kine-scene", "version": 1, "start": {"heading_degrees": @400}})",
       "expected a number of degrees from -360 to 360 for \"start.heading_degrees\", found 400"},
      {"start far away", R"({"format": "kine-scene", "version": 1, "start": {"position": [@5000, 0, 0]}})",
       "expected a number of metres from -1000 to 1000 for \"start.position[0]\", found 5000"},
      {"start not an object", R"({"format": "kine-scene", "version": 1, "start": @[1, 0, 2]})",
       "expected the start: {\"position\": [x, y, z], \"heading_degrees\": h} for \"start\", found [1,0,2]"},
      {"wall without a name", R"({"format": "kine-scene", "version": 1, "walls": [{"name": @"", "doorway": false}]})",
       "expected a name for the wall, without ':' for \"walls[0].name\", found \"\""},
      {"wall named with a colon", R"({"format": "kine-scene", "version": 1, "walls": [{"name": @"a:b", "doorway": false}]})",
       "expected a name for the wall, without ':' for \"walls[0].name\", found \"a:b\""},
      {"wall key", R"({"format": "kine-scene", "version": 1, "walls": [{"name": "w", "distance": 2, @"colour": 1, "doorway": false}]})",
       "expected one of distance, doorway, height, name, thickness, width, found \"colour\""},
      {"wall without a doorway", R"({"format": "kine-scene", "version": 1, "walls": [@{"name": "w", "distance": 2}]})",
       "expected a wall with a \"doorway\" ({\"width\", \"height\", \"offset\"}, or false for a solid wall), found none"},
      {"doorway as text", R"({"format": "kine-scene", "version": 1, "walls": [{"name": "w", "doorway": @"yes"}]})",
       "expected a doorway {\"width\", \"height\", \"offset\"}, or false for a solid wall for \"walls[0].doorway\", found \"yes\""},
      {"doorway key", R"({"format": "kine-scene", "version": 1, "walls": [{"name": "w", "doorway": {@"depth": 1}}]})",
       "expected one of height, offset, width, found \"depth\""},
      {"doorway off the wall", R"({"format": "kine-scene", "version": 1, "walls": [@{"name": "w", "doorway": {"offset": 3}}]})",
       "door scene wall 'w': expected the doorway (1 x 2.1 m, 3 m to the left) inside the wall (4 x 2.5 m)"},
      {"wall in the door's", R"({"format": "kine-scene", "version": 1, "walls": [@{"name": "w", "distance": 0.5, "doorway": false}]})",
       "door scene wall 'w': expected it clear of the door's wall (z 0.44 to 0.59), found it from z 0.5 to 0.65"},
      {"door too wide", R"({"format": "kine-scene", "version": 1, "door": @{"door_width": 4.5}})",
       "door scene: expected the doorway (4.520000 x 2.010000 m) to fit inside the wall"},
  };
  expectErrors("scenefile", [](const std::string& p) { readSceneFile(p); }, cases);
}

TEST(SceneFile, MeshesThatCannotBeReadNameTheirFile) {
  const std::string missing = write("scene-missing-mesh.json", R"({"format": "kine-scene", "version": 1, "obstacles": [{"name": "c", "mesh": "no-such-chair.obj"}]})");
  const std::string e = error([&] { readSceneFile(missing); });
  EXPECT_NE(e.find(missing + ":1:"), std::string::npos) << e;
  EXPECT_NE(e.find("no-such-chair.obj"), std::string::npos) << e;
  const std::string emptyMesh = write("scene-empty.obj", "# nothing\n");
  const std::string empty = write("scene-empty-mesh.json", R"({"format": "kine-scene", "version": 1, "obstacles": [{"name": "c", "mesh": ")" + emptyMesh + R"("}]})");
  const std::string e2 = error([&] { readSceneFile(empty); });
  EXPECT_NE(e2.find("scene-empty.obj"), std::string::npos) << e2;
  const std::string nanMesh = write("scene-nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n");
  const std::string nan = write("scene-nan-mesh.json", R"({"format": "kine-scene", "version": 1, "obstacles": [{"name": "c", "mesh": ")" + nanMesh + R"("}]})");
  const std::string e3 = error([&] { readSceneFile(nan); });
  EXPECT_NE(e3.find("scene-nan.obj"), std::string::npos) << e3;
}

}  // namespace
}  // namespace kine::formats
