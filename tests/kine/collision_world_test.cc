// The door scene's geometry and the collision queries over body and scene boxes.
#include "kine/collision_world.h"

#include <random>
#include <set>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"
#include "kine/ik.h"
#include "kine/obb.h"
#include "kine/rig/biped_names.h"
#include "learn/door_scene.h"

namespace kine {
namespace {

float degrees(float d) { return d * 3.14159265f / 180.0f; }

TEST(DoorScene, GeometryMatchesTheSpecification) {
  const learn::DoorSceneOptions o;
  const Scene scene = learn::makeDoorScene(o);
  const int door = scene.findObject("door"), knob = scene.findObject("knob");
  ASSERT_GE(door, 0);
  ASSERT_GE(knob, 0);
  const float closed[1] = {0.0f};
  const Obb d = worldBox(scene, door, closed), k = worldBox(scene, knob, closed);
  EXPECT_NEAR(2 * d.half_extents.x, 0.90f, 1e-6f);
  EXPECT_NEAR(2 * d.half_extents.y, 2.00f, 1e-6f);
  EXPECT_NEAR(2 * d.half_extents.z, 0.04f, 1e-6f);
  EXPECT_NEAR(k.center.y, 1.0f, 1e-6f);
  // The knob is on the character's right (-X), 7 cm from the free edge, on the near side.
  const float freeEdge = d.center.x - d.half_extents.x;
  EXPECT_NEAR(k.center.x - freeEdge, 0.07f, 1e-6f);
  EXPECT_LT(k.center.z, d.center.z - d.half_extents.z);
  const Obb wall = scene.objects[scene.findObject("wall left")].box;
  EXPECT_NEAR(2 * wall.half_extents.z, 0.15f, 1e-6f);
  EXPECT_NEAR(wall.center.z - wall.half_extents.z, o.wall_distance, 1e-6f);
}

TEST(DoorScene, OpeningSwingsThePanelAndKnobAwayFromTheCharacter) {
  const Scene scene = learn::makeDoorScene();
  const int door = scene.findObject("door"), knob = scene.findObject("knob");
  const SceneHinge& h = scene.hinges[0];
  const float closed[1] = {0.0f}, open[1] = {degrees(90)};
  const Obb k0 = worldBox(scene, knob, closed), k1 = worldBox(scene, knob, open);
  const Obb d1 = worldBox(scene, door, open);
  // A quarter turn about a vertical hinge: distances to the hinge line are kept and the
  // panel now stands perpendicular to the wall, on the far side.
  auto radial = [&](glm::vec3 p) { return glm::length(glm::vec2(p.x - h.pivot.x, p.z - h.pivot.z)); };
  EXPECT_NEAR(radial(k0.center), radial(k1.center), 1e-5f);
  EXPECT_NEAR(k0.center.y, k1.center.y, 1e-6f);
  EXPECT_GT(d1.center.z, h.pivot.z + 0.4f);
  EXPECT_NEAR(std::fabs(d1.axes[0].z), 1.0f, 1e-6f);
  // The opened panel no longer blocks the doorway's centre line.
  const Obb probe{{0, 1.0f, h.pivot.z - 0.02f}, glm::mat3(1.0f), {0.01f, 0.5f, 0.01f}};
  EXPECT_TRUE(overlaps(probe, worldBox(scene, door, closed)));
  EXPECT_FALSE(overlaps(probe, d1));
}

TEST(DoorScene, AStartInTheRoomPlacesTheCharactersFrameAndObstaclesComeBackIntoIt) {
  // Heading 90: the character faces +X; its left (+X in its frame) is the room's -Z.
  learn::DoorSceneOptions o;
  o.start_position = glm::vec3(3.0f, 0.0f, -2.0f);
  o.start_heading_degrees = 90.0f;
  const Placement p = learn::startPlacement(o);
  const glm::vec3 ahead = p.direction(glm::vec3(0, 0, 1)), left = p.direction(glm::vec3(1, 0, 0));
  EXPECT_NEAR(ahead.x, 1.0f, 1e-6f);
  EXPECT_NEAR(ahead.z, 0.0f, 1e-6f);
  EXPECT_NEAR(left.z, -1.0f, 1e-6f);
  const glm::vec3 q = p.point(glm::vec3(0.5f, 1.0f, 2.0f));  // 2 m ahead, 0.5 m to the left
  EXPECT_NEAR(q.x, 5.0f, 1e-6f);
  EXPECT_NEAR(q.y, 1.0f, 1e-6f);
  EXPECT_NEAR(q.z, -2.5f, 1e-6f);
  const glm::vec3 back = p.inverse().point(q);
  EXPECT_NEAR(glm::distance(back, glm::vec3(0.5f, 1.0f, 2.0f)), 0.0f, 1e-6f);
  // The same crate given in the room (with the start) and in the character's frame (without):
  // the same scene, which placed() puts back in the room.
  const Obb local{{-0.9f, 0.25f, 0.2f}, glm::mat3(glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 1, 0))), {0.2f, 0.25f, 0.2f}};
  learn::DoorSceneOptions plain;
  plain.obstacles.push_back({"crate", local});
  o.obstacles.push_back({"crate", p.box(local)});
  const Scene a = learn::makeDoorScene(plain), b = learn::makeDoorScene(o);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_NEAR(glm::distance(a.objects[i].box.center, b.objects[i].box.center), 0.0f, 1e-5f) << a.objects[i].name;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::dot(a.objects[i].box.axes[k], b.objects[i].box.axes[k]), 1.0f, 1e-5f);
  }
  const Scene room = placed(b, p);
  const int crate = room.findObject("crate"), knob = room.findObject("knob");
  EXPECT_NEAR(glm::distance(room.objects[crate].box.center, p.box(local).center), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(room.objects[knob].box.center, p.point(a.objects[knob].box.center)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::distance(room.hinges[0].pivot, p.point(a.hinges[0].pivot)), 0.0f, 1e-6f);
  // learn::inCharacterFrame moves the goal too, and leaves a scene without a start as it is.
  o.goal = p.box(Obb{{0.0f, 0.0f, 1.9f}, glm::mat3(1.0f), {0.5f, 0.05f, 0.3f}});
  EXPECT_NEAR(glm::distance(learn::inCharacterFrame(o).goal->center, glm::vec3(0.0f, 0.0f, 1.9f)), 0.0f, 1e-5f);
  EXPECT_TRUE(learn::startPlacement(learn::inCharacterFrame(o)).identity());
  EXPECT_EQ(learn::inCharacterFrame(plain).obstacles[0].box.center, local.center);
  o.start_heading_degrees = 400.0f;
  EXPECT_THROW(learn::makeDoorScene(o), std::invalid_argument);
  // A whole turn is no turn.
  learn::DoorSceneOptions turned;
  turned.start_heading_degrees = 360.0f;
  EXPECT_TRUE(learn::startPlacement(turned).identity());
  turned.start_heading_degrees = -360.0f;
  EXPECT_TRUE(learn::startPlacement(turned).identity());
}

TEST(DoorScene, WallsBeyondTheDoorHaveTheirDoorwayWhereTheyAreTold) {
  learn::DoorSceneOptions o;
  learn::SceneWall hall;
  hall.name = "hall";
  hall.distance = 1.9f;
  hall.thickness = 0.2f;
  hall.doorway_width = 1.0f;
  hall.doorway_height = 2.1f;
  hall.doorway_offset = 0.3f;
  learn::SceneWall back;
  back.name = "back";
  back.distance = 4.0f;
  back.doorway = false;
  o.walls = {hall, back};
  const Scene s = learn::makeDoorScene(o);
  const int left = s.findObject("hall left"), right = s.findObject("hall right"), lintel = s.findObject("hall lintel"), solid = s.findObject("back");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  ASSERT_GE(lintel, 0);
  ASSERT_GE(solid, 0);
  EXPECT_LT(left, s.findObject("back"));  // in order, after the door's objects
  EXPECT_GT(left, s.findObject("knob"));
  // The gap: from x = -0.2 to 0.8, up to 2.1 m; the wall from z = 1.9 to 2.1.
  const Obb& l = s.objects[left].box;
  const Obb& r = s.objects[right].box;
  EXPECT_NEAR(l.center.x - l.half_extents.x, 0.8f, 1e-6f);
  EXPECT_NEAR(r.center.x + r.half_extents.x, -0.2f, 1e-6f);
  EXPECT_NEAR(s.objects[lintel].box.center.y - s.objects[lintel].box.half_extents.y, 2.1f, 1e-6f);
  EXPECT_NEAR(l.center.z - l.half_extents.z, 1.9f, 1e-6f);
  EXPECT_NEAR(l.center.z + l.half_extents.z, 2.1f, 1e-6f);
  // A point in the doorway is in no box; one beside it is in the wall.
  for (const SceneObject& obj : s.objects) EXPECT_FALSE(contains(obj.box, glm::vec3(0.3f, 1.0f, 2.0f), 0.0f)) << obj.name;
  EXPECT_TRUE(contains(l, glm::vec3(0.9f, 1.0f, 2.0f), 0.0f));
  EXPECT_TRUE(contains(s.objects[solid].box, glm::vec3(0.0f, 1.0f, 4.1f), 0.0f));

  learn::DoorSceneOptions bad = o;
  bad.walls[0].distance = 0.5f;  // inside the door's wall (0.44 to 0.59)
  EXPECT_THROW(learn::makeDoorScene(bad), std::invalid_argument);
  bad = o;
  bad.walls[0].doorway_offset = 1.8f;  // off the wall's edge
  EXPECT_THROW(learn::makeDoorScene(bad), std::invalid_argument);
  bad = o;
  bad.walls[1].name = "hall";
  bad.walls[1].doorway = true;  // "hall left" twice
  EXPECT_THROW(learn::makeDoorScene(bad), std::invalid_argument);
  bad = o;
  bad.walls[0].thickness = 0.0f;
  EXPECT_THROW(learn::makeDoorScene(bad), std::invalid_argument);
}

TEST(DoorScene, BadOptionsAreRejected) {
  learn::DoorSceneOptions o;
  o.door_width = -1;
  EXPECT_THROW(learn::makeDoorScene(o), std::invalid_argument);
  o = {};
  o.knob_inset = 0.95f;
  EXPECT_THROW(learn::makeDoorScene(o), std::invalid_argument);
  o = {};
  o.door_thickness = 0.3f;
  EXPECT_THROW(learn::makeDoorScene(o), std::invalid_argument);
}

class CollisionWorldTest : public ::testing::Test {
 protected:
  Skeleton skeleton = makeBiped();
  CollisionWorld world{skeleton, learn::makeDoorScene()};
};

TEST_F(CollisionWorldTest, RestPoseInFrontOfTheDoorIsFree) {
  Pose pose(skeleton);
  CollisionState state(world);
  updateBodyBoxes(world, pose, state);
  EXPECT_FALSE(anyCollision(world, state));
  EXPECT_EQ(findCollisions(world, state), 0);
}

TEST_F(CollisionWorldTest, PairFilterSkipsParentsSiblingsAndRestOverlaps) {
  const Pose rest(skeleton);
  CollisionState state(world);
  updateBodyBoxes(world, rest, state);
  std::set<std::pair<int, int>> pairs;
  for (const BodyPair& p : world.bodyPairs()) {
    const int ja = world.bodyBoxes()[p.a].joint, jb = world.bodyBoxes()[p.b].joint;
    EXPECT_NE(skeleton.parent(jb), ja);
    EXPECT_NE(skeleton.parent(ja), jb);
    EXPECT_NE(skeleton.parent(ja), skeleton.parent(jb));
    EXPECT_FALSE(overlaps(state.body[p.a], state.body[p.b]));
    pairs.insert({p.a, p.b});
  }
  const int lc = world.bodyBoxOf(skeleton.find("Bip01 L Calf")), rc = world.bodyBoxOf(skeleton.find("Bip01 R Calf"));
  EXPECT_TRUE(pairs.count({std::min(lc, rc), std::max(lc, rc)}));
}

TEST_F(CollisionWorldTest, WalkingIntoTheWallCollidesByName) {
  Pose pose(skeleton);
  pose.local_translations[0].z = 0.5f;  // into the wall and closed door
  forwardKinematics(skeleton, pose);
  CollisionState state(world);
  updateBodyBoxes(world, pose, state);
  EXPECT_TRUE(anyCollision(world, state));
  ASSERT_GT(findCollisions(world, state), 0);
  std::set<std::string> names;
  for (const Contact& c : state.contacts) names.insert(describe(world, c));
  EXPECT_TRUE(names.count("Bip01 L UpperArm / wall left")) << *names.begin();
  EXPECT_TRUE(names.count("Bip01 Spine1 / door"));
  // With the door open and the walls disabled, only the knob-free doorway remains: no contact.
  state.hinge_angles[0] = degrees(95);
  updateSceneBoxes(world, state);
  for (const char* wall : {"wall left", "wall right", "lintel"}) state.scene_enabled[world.scene().findObject(wall)] = 0;
  EXPECT_FALSE(anyCollision(world, state));
}

TEST_F(CollisionWorldTest, HandOnTheKnobTouchesIt) {
  Pose pose(skeleton);
  const Scene& scene = world.scene();
  const int knob = scene.findObject("knob");
  const float closed[1] = {0.0f};
  const Obb k = worldBox(scene, knob, closed);
  // Walk up to the door, then put the right wrist just short of the knob's near face.
  pose.local_translations[0].z = 0.15f;
  forwardKinematics(skeleton, pose);
  const TwoBoneChain arm = armChain(skeleton, Side::kRight);
  const glm::vec3 target = k.center - glm::vec3(0, 0, k.half_extents.z + 0.05f);
  const IkResult r = solveTwoBoneIk(skeleton, pose, arm, target, {-1, -1, 0});
  ASSERT_TRUE(r.reached) << r.residual;
  CollisionState state(world);
  updateBodyBoxes(world, pose, state);
  findCollisions(world, state);
  std::set<std::string> names;
  for (const Contact& c : state.contacts) names.insert(describe(world, c));
  EXPECT_TRUE(names.count("Bip01 R Hand / knob") || names.count("Bip01 R Finger0 / knob"));
}

TEST_F(CollisionWorldTest, CrossedLegsCollideWithEachOther) {
  Pose pose(skeleton);
  for (const char* thigh : {"Bip01 L Thigh", "Bip01 R Thigh"}) {
    const int j = skeleton.find(thigh);
    const float a[3] = {0.0f, degrees(-25), 0.0f};  // adduction toward the other leg
    pose.local_rotations[j] = dofRotation(skeleton, j, a);
  }
  forwardKinematics(skeleton, pose);
  CollisionState state(world);
  updateBodyBoxes(world, pose, state);
  findCollisions(world, state);
  std::set<std::string> names;
  for (const Contact& c : state.contacts) names.insert(describe(world, c));
  EXPECT_TRUE(names.count("Bip01 L Calf / Bip01 R Calf"));
  state.body_body = false;
  EXPECT_FALSE(anyCollision(world, state));
}

TEST_F(CollisionWorldTest, QueriesAgreeWithBruteForceOnRandomPoses) {
  const std::uint64_t seed = 4;
  std::mt19937_64 rng(seed);
  Pose pose(skeleton);
  CollisionState state(world);
  std::vector<float> angles(skeleton.dofCount());
  int colliding = 0;
  for (int trial = 0; trial < 300; ++trial) {
    for (int j = 1; j < skeleton.jointCount(); ++j) {
      for (std::size_t k = 0; k < skeleton.dofs(j).size(); ++k) {
        const Dof& d = skeleton.dofs(j)[k];
        angles[skeleton.firstDof(j) + k] = std::uniform_real_distribution<float>(d.min_radians, d.max_radians)(rng);
      }
    }
    applyDofAngles(skeleton, angles, pose);
    pose.local_translations[0].z = std::uniform_real_distribution<float>(0.0f, 0.7f)(rng);
    forwardKinematics(skeleton, pose);
    state.hinge_angles[0] = std::uniform_real_distribution<float>(0.0f, 1.5f)(rng);
    updateSceneBoxes(world, state);
    updateBodyBoxes(world, pose, state);
    const int n = findCollisions(world, state);
    int expected = 0;
    for (std::size_t o = 0; o < state.scene.size(); ++o)
      for (std::size_t b = 0; b < state.body.size(); ++b) expected += overlaps(state.body[b], state.scene[o]);
    for (const BodyPair& p : world.bodyPairs()) expected += overlaps(state.body[p.a], state.body[p.b]);
    ASSERT_EQ(n, expected) << "trial " << trial << ", seed " << seed;
    ASSERT_EQ(anyCollision(world, state), n > 0) << "trial " << trial;
    colliding += n > 0;
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, 300);
}

}  // namespace
}  // namespace kine
