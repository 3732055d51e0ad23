// The camera against its geometry: the distance that fits a sphere to the lens, the view
// basis, where points project, and the near-plane clip, each against a value worked by hand.
#include "render/camera.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace kine::render {
namespace {

TEST(Camera, FrontViewFitsTheSphereToTheLens) {
  const glm::vec3 centre(1, 0.9f, -2);
  const float radius = 0.8f;
  const Camera c = placeCamera(View::kFront, {0, 0, 3}, centre, radius);
  // From the front, 0.18 above: the eye along (0, 0.18, 1), radius / sin(fov / 2) x 1.05 away.
  const float distance = radius / std::sin(0.5f * kFovY) * 1.05f;
  const glm::vec3 toEye = glm::normalize(glm::vec3(0, 0.18f, 1));
  EXPECT_NEAR(glm::distance(c.eye, centre + toEye * distance), 0.0f, 1e-5f);
  // An orthonormal, right-handed basis looking at the centre, the picture's right along world
  // +X (the character's left, as it faces the camera).
  EXPECT_NEAR(glm::dot(c.right, c.up), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(c.right, c.back), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::cross(c.right, c.up) - c.back), 0.0f, 1e-6f);
  EXPECT_NEAR(c.right.x, 1.0f, 1e-6f);
  const glm::vec2 middle = c.project(c.view(centre));
  EXPECT_NEAR(middle.x, 0.0f, 1e-6f);
  EXPECT_NEAR(middle.y, 0.0f, 1e-6f);
  // A point one radius to the right of the centre projects to focal r / d = cos(fov / 2) / 1.05;
  // one above it to the same distance up, which is y < 0 (image y is down).
  const float edge = std::cos(0.5f * kFovY) / 1.05f;
  EXPECT_NEAR(c.project(c.view(centre + radius * c.right)).x, edge, 1e-5f);
  EXPECT_NEAR(c.project(c.view(centre + radius * c.up)).y, -edge, 1e-5f);
  EXPECT_NEAR(c.focal, 1.0f / std::tan(0.5f * kFovY), 1e-6f);
}

TEST(Camera, SideViewIsFromTheCharactersRightAndThreeQuarterFromBehindAbove) {
  const glm::vec3 centre(0, 1, 0);
  // Facing +Z, the character's right is -X.
  const Camera side = placeCamera(View::kSide, {0, 0, 1}, centre, 1);
  const glm::vec3 s = glm::normalize(side.eye - centre);
  EXPECT_NEAR(s.x, -1.0f / std::sqrt(1.0f + 0.18f * 0.18f), 1e-5f);
  EXPECT_NEAR(s.z, 0.0f, 1e-6f);
  const Camera three = placeCamera(View::kThreeQuarter, {0, 0, 1}, centre, 1);
  const glm::vec3 t = glm::normalize(three.eye - centre);
  EXPECT_LT(t.z, 0.0f);  // behind
  EXPECT_LT(t.x, 0.0f);  // on its right
  EXPECT_GT(t.y, 0.4f);  // above
  EXPECT_NEAR(std::atan2(-t.x, -t.z), std::atan2(0.574f, 0.819f), 1e-5f);  // 35 degrees off the back
}

TEST(Camera, ClipNearKeepsWhatIsInFrontAndCutsTheEdgesAtThePlane) {
  // A triangle with one corner behind z = -1: the edges to it are cut half way, at x = +-0.5.
  std::vector<glm::vec3> poly{{-1, 0, -3}, {1, 0, -3}, {0, 0, 1}}, scratch;
  clipNear(poly, 1.0f, scratch);
  ASSERT_EQ(poly.size(), 4u);
  const glm::vec3 expected[4] = {{-1, 0, -3}, {1, 0, -3}, {0.5f, 0, -1}, {-0.5f, 0, -1}};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(glm::distance(poly[i], expected[i]), 0.0f, 1e-6f) << i;
  // All in front: unchanged; all behind: nothing.
  std::vector<glm::vec3> front{{0, 0, -2}, {1, 0, -2}, {0, 1, -2}};
  clipNear(front, 1.0f, scratch);
  EXPECT_EQ(front.size(), 3u);
  std::vector<glm::vec3> behind{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  clipNear(behind, 1.0f, scratch);
  EXPECT_TRUE(behind.empty());
}

TEST(Camera, ViewsAreParsedByName) {
  EXPECT_EQ(parseView("front"), View::kFront);
  EXPECT_EQ(parseView("side"), View::kSide);
  EXPECT_EQ(parseView("three-quarter"), View::kThreeQuarter);
  EXPECT_THROW(parseView("top"), std::invalid_argument);
}

}  // namespace
}  // namespace kine::render
