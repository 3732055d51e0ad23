// Contact semantics: obstacles, sensors, allowed contacts that hold only while a sensor
// senses, ignored objects, body pairs, and the swept query, on a two-box body and a scene
// built by hand (the expected answers follow from the boxes' positions).
#include "kine/contact.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace kine {
namespace {

// A root with a 1 m torso box and a hand box 0.5 m to its +X.
Skeleton twoBoxBody() {
  RawSkeleton raw;
  RawJoint root;
  root.name = "root";
  root.box = Obb{{0, 0, 0}, glm::mat3(1.0f), {0.1f, 0.5f, 0.1f}};
  RawJoint hand;
  hand.name = "hand";
  hand.parent = 0;
  hand.offset = {0.5f, 0.0f, 0.0f};
  hand.box = Obb{{0, 0, 0}, glm::mat3(1.0f), {0.05f, 0.05f, 0.05f}};
  raw.joints = {root, hand};
  return buildSkeleton(raw);
}

Scene scene() {
  Scene s;
  s.objects.push_back({"knob", Obb{{0.575f, 0, 0}, glm::mat3(1.0f), {0.02f, 0.02f, 0.02f}}});  // 5 mm from the hand
  s.objects.push_back({"panel", Obb{{0.5f, 0, 0.07f}, glm::mat3(1.0f), {0.3f, 0.3f, 0.03f}}});  // the hand rests on it
  s.objects.push_back({"wall", Obb{{0, 0, 2.0f}, glm::mat3(1.0f), {2.0f, 2.0f, 0.05f}}});      // ahead, out of reach
  return s;
}

struct Fixture {
  Skeleton skeleton = twoBoxBody();
  CollisionWorld world{skeleton, scene()};
  Pose pose{skeleton};
  CollisionState state{world};
  Fixture() {
    updateSceneBoxes(world, state);
    updateBodyBoxes(world, pose, state);
  }
  std::vector<unsigned char> handOnly() const {
    std::vector<unsigned char> f(world.bodyBoxes().size(), 0);
    f[world.bodyBoxOf(1)] = 1;
    return f;
  }
};

TEST(Contact, EveryObjectAnObstacleCollidesWithTheFirstOverlapInObjectOrder) {
  Fixture f;
  const ContactReport r = queryContacts(f.world, f.state, obstacleRules(f.world));
  ASSERT_TRUE(r.collision);
  EXPECT_EQ(r.first.other, 1);  // the panel: the knob is 5 mm away, not touching
  EXPECT_EQ(r.first.body, f.world.bodyBoxOf(1));
  EXPECT_EQ(r.sensed, 0u);
}

TEST(Contact, AllowedContactHoldsOnlyWhileItsSensorSenses) {
  Fixture f;
  ContactRules rules = obstacleRules(f.world);
  rules.objects[0].role = ContactRole::kSensor;
  rules.objects[0].bodies = f.handOnly();
  rules.objects[1].bodies = f.handOnly();
  rules.objects[1].only_while_sensing = 0;
  validate(f.world, rules);
  // Without a margin the knob does not sense the hand (5 mm away): the hand on the panel collides.
  ContactReport r = queryContacts(f.world, f.state, rules);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.sensed, 0u);
  // A 1 cm margin reaches the hand: it senses, and the hand may rest on the panel.
  rules.objects[0].margin = 0.01f;
  r = queryContacts(f.world, f.state, rules);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.sensed, 1u);
  EXPECT_EQ(sensorBit(rules, 0), 0);
  EXPECT_EQ(sensorBit(rules, 1), -1);
  // The torso touching the panel is not allowed, sensor or not.
  CollisionState moved = f.state;
  moved.body[f.world.bodyBoxOf(0)].center = {0.5f, 0.0f, 0.07f};
  r = queryContacts(f.world, moved, rules);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.first.body, f.world.bodyBoxOf(0));
}

TEST(Contact, IgnoredObjectsAndSensorsNeverCollide) {
  Fixture f;
  ContactRules rules = obstacleRules(f.world);
  rules.objects[1].role = ContactRole::kIgnored;
  EXPECT_FALSE(queryContacts(f.world, f.state, rules).collision);
  rules.objects[1].role = ContactRole::kSensor;  // senses every body box when none are listed
  const ContactReport r = queryContacts(f.world, f.state, rules);
  EXPECT_FALSE(r.collision);
  EXPECT_EQ(r.sensed, 1u);  // the panel is the only (so the first) sensor
}

TEST(Contact, SweptQueryFindsTheWallBetweenTheEndsAndOnlyThere) {
  Fixture f;
  ContactRules rules = obstacleRules(f.world);
  rules.objects[1].role = ContactRole::kIgnored;
  ASSERT_FALSE(queryContacts(f.world, f.state, rules).collision);
  // Walking 4 m along +Z passes through the wall at z = 2 (both ends are clear of it).
  ContactReport r = sweptContacts(f.world, f.skeleton, f.pose, f.state, rules, {0, 0, 4}, 80);
  EXPECT_TRUE(r.collision);
  EXPECT_EQ(r.first.other, 2);
  // With 2 samples the only one in between is at z = 2: still found; a 1 m walk never reaches it.
  setRestPose(f.skeleton, f.pose);
  forwardKinematics(f.skeleton, f.pose);
  r = sweptContacts(f.world, f.skeleton, f.pose, f.state, rules, {0, 0, 4}, 2);
  EXPECT_TRUE(r.collision);
  setRestPose(f.skeleton, f.pose);
  forwardKinematics(f.skeleton, f.pose);
  r = sweptContacts(f.world, f.skeleton, f.pose, f.state, rules, {0, 0, 1}, 20);
  EXPECT_FALSE(r.collision);
}

TEST(Contact, RulesThatDoNotFitTheWorldAreRefused) {
  Fixture f;
  ContactRules rules = obstacleRules(f.world);
  rules.objects.pop_back();
  EXPECT_THROW(validate(f.world, rules), std::invalid_argument);
  rules = obstacleRules(f.world);
  rules.objects[1].only_while_sensing = 2;  // the wall is not a sensor
  EXPECT_THROW(validate(f.world, rules), std::invalid_argument);
  rules = obstacleRules(f.world);
  rules.objects[0].bodies = {1};
  EXPECT_THROW(validate(f.world, rules), std::invalid_argument);
  rules = obstacleRules(f.world);
  rules.objects[0].margin = -1.0f;
  EXPECT_THROW(validate(f.world, rules), std::invalid_argument);
}

}  // namespace
}  // namespace kine
