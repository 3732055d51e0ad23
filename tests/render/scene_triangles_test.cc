// Scene to triangles: a box's triangles cover it with outward faces; the body, the scene and
// the marks land where the model says.
#include "render/scene_triangles.h"

#include <glm/geometric.hpp>
#include <glm/common.hpp>
#include <gtest/gtest.h>

namespace kine::render {
namespace {

const glm::vec3 kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

std::vector<Triangle> box(glm::vec3 centre, glm::vec3 half, glm::vec3 colour, Role role = Role::kBody, int object = -1) {
  std::vector<Triangle> out;
  appendBoxTriangles(centre, kAxes, half, colour, role, out, object);
  return out;
}

TEST(SceneTriangles, BoxTrianglesCoverTheBoxWithOutwardFaces) {
  const glm::vec3 centre(1, 2, 3), half(0.5f, 0.25f, 1.0f);
  const std::vector<Triangle> t = box(centre, half, {1, 0, 0});
  ASSERT_EQ(t.size(), 12u);
  float area = 0;
  for (const Triangle& tri : t) {
    const glm::vec3 n = glm::cross(tri.p[1] - tri.p[0], tri.p[2] - tri.p[0]);
    area += 0.5f * glm::length(n);
    const glm::vec3 mid = (tri.p[0] + tri.p[1] + tri.p[2]) / 3.0f;
    EXPECT_GT(glm::dot(n, mid - centre), 0.0f) << "an inward face";
    for (const glm::vec3& p : tri.p) {
      const glm::vec3 d = glm::abs(p - centre);
      EXPECT_NEAR(d.x, half.x, 1e-6f);
      EXPECT_NEAR(d.y, half.y, 1e-6f);
      EXPECT_NEAR(d.z, half.z, 1e-6f);
    }
  }
  // The surface of a 1 x 0.5 x 2 box: 2 (0.5 + 2 + 1) = 7.
  EXPECT_NEAR(area, 7.0f, 1e-5f);
}

}  // namespace
}  // namespace kine::render
