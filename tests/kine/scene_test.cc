// kine/scene: objects on hinges and movers, placed in a room. Checked against hand-worked
// rotations and translations.
#include "kine/scene.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace kine {
namespace {

constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0f;

Obb box(glm::vec3 centre, glm::vec3 half) {
  Obb b;
  b.center = centre;
  b.half_extents = half;
  return b;
}

// A door 1 m wide hinged at the origin about +Y, a knob on its free edge, a fixed wall and a
// cup carried by a mover.
Scene sample() {
  Scene s;
  s.hinges.push_back({"hinge", glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f), 0.0f, kHalfPi});
  s.movers.push_back({"cup mover"});
  s.objects.push_back({"wall", box({0.0f, 1.0f, -1.0f}, {2.0f, 1.0f, 0.1f}), -1, -1});
  s.objects.push_back({"door", box({0.5f, 1.0f, 0.0f}, {0.5f, 1.0f, 0.02f}), 0, -1});
  s.objects.push_back({"cup", box({3.0f, 0.8f, 0.0f}, {0.04f, 0.05f, 0.04f}), -1, 0});
  return s;
}

void expectNear(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Scene, FindsObjectsAndHingesByNameAndMinusOneOtherwise) {
  const Scene s = sample();
  EXPECT_EQ(s.findObject("door"), 1);
  EXPECT_EQ(s.findObject("cup"), 2);
  EXPECT_EQ(s.findObject("Door"), -1);
  EXPECT_EQ(s.findHinge("hinge"), 0);
  EXPECT_EQ(s.findHinge("door"), -1);
}

TEST(Scene, AHingedBoxTurnsAboutItsHingeLine) {
  const Scene s = sample();
  const std::vector<float> closed{0.0f}, open{kHalfPi};
  expectNear(worldBox(s, 1, closed).center, {0.5f, 1.0f, 0.0f});
  // +90 degrees about +Y takes +X to -Z: the door's centre goes from (0.5, 1, 0) to (0, 1, -0.5),
  // its first axis with it.
  const Obb turned = worldBox(s, 1, open);
  expectNear(turned.center, {0.0f, 1.0f, -0.5f});
  expectNear(turned.axes[0], {0.0f, 0.0f, -1.0f});
  expectNear(turned.half_extents, {0.5f, 1.0f, 0.02f});
  // A fixed box does not move with the hinge.
  expectNear(worldBox(s, 0, open).center, {0.0f, 1.0f, -1.0f});
}

TEST(Scene, AHingeOffTheOriginTurnsAboutItsPivot) {
  Scene s = sample();
  s.hinges[0].pivot = {1.0f, 0.0f, 0.0f};
  // The door's centre is 0.5 m from the pivot along -X; a half turn about +Y puts it 0.5 m along +X.
  const std::vector<float> half{std::numbers::pi_v<float>};
  expectNear(worldBox(s, 1, half).center, {1.5f, 1.0f, 0.0f}, 1e-5f);
}

TEST(Scene, AMoverCarriesItsObjectByItsTranslationOnly) {
  const Scene s = sample();
  const std::vector<float> angles{kHalfPi};
  const std::vector<glm::vec3> lifted{{0.1f, 0.2f, -0.3f}};
  const Obb cup = worldBox(s, 2, angles, lifted);
  expectNear(cup.center, {3.1f, 1.0f, -0.3f});
  expectNear(cup.axes[0], {1.0f, 0.0f, 0.0f});
  // No offsets given: the mover is at zero.
  expectNear(worldBox(s, 2, angles).center, {3.0f, 0.8f, 0.0f});
}

TEST(Scene, APlacementTurnsThenMovesAndItsInverseUndoesIt) {
  Placement p;
  p.position = {2.0f, 0.0f, 1.0f};
  p.heading_radians = kHalfPi;  // facing +X: the character's +Z becomes the room's +X
  EXPECT_FALSE(p.identity());
  EXPECT_TRUE(Placement{}.identity());
  expectNear(p.direction({0.0f, 0.0f, 1.0f}), {1.0f, 0.0f, 0.0f});
  expectNear(p.point({0.0f, 0.0f, 1.0f}), {3.0f, 0.0f, 1.0f});
  const glm::vec3 q{0.3f, 1.2f, -0.7f};
  expectNear(p.inverse().point(p.point(q)), q);
  const Obb b = p.box(box({0.0f, 1.0f, 1.0f}, {0.1f, 0.2f, 0.3f}));
  expectNear(b.center, {3.0f, 1.0f, 1.0f});
  expectNear(b.axes[2], {1.0f, 0.0f, 0.0f});
}

TEST(Scene, APlacedSceneMovesEveryBoxAndHingeAndKeepsItsSwing) {
  const Scene s = sample();
  Placement p;
  p.position = {0.0f, 0.0f, 5.0f};
  p.heading_radians = std::numbers::pi_v<float>;
  const Scene moved = placed(s, p);
  ASSERT_EQ(moved.objects.size(), s.objects.size());
  ASSERT_EQ(moved.hinges.size(), 1u);
  expectNear(moved.hinges[0].pivot, {0.0f, 0.0f, 5.0f});
  // Every object at every door angle is the placed image of the original.
  for (float a : {0.0f, 0.4f, kHalfPi}) {
    const std::vector<float> angles{a};
    for (int k = 0; k < static_cast<int>(s.objects.size()); ++k) {
      expectNear(worldBox(moved, k, angles).center, p.point(worldBox(s, k, angles).center), 1e-4f);
    }
  }
}

}  // namespace
}  // namespace kine
