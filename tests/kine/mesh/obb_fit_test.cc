// Tight boxes, hull volumes and connected parts against analytic values: a cube's, a
// tetrahedron's and a sphere's volume, a rotated cuboid's box, a triangle's least rectangle
// (twice its area), and containment of every point of random clouds under random rotations.
#include "kine/mesh/obb_fit.h"

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

namespace kine {
namespace {

using glm::vec3;

constexpr double kPi = 3.14159265358979323846;

glm::quat randomRotation(std::mt19937& rng) {
  std::normal_distribution<float> n;
  glm::quat q(n(rng), n(rng), n(rng), n(rng));
  return glm::normalize(q);
}

// A cuboid's closed surface (8 corners, 12 triangles), rotated and moved.
TriangleMesh cuboid(vec3 half, glm::quat rotation = glm::quat(1, 0, 0, 0), vec3 offset = vec3(0)) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    const vec3 local((k & 1 ? 1 : -1) * half.x, (k & 2 ? 1 : -1) * half.y, (k & 4 ? 1 : -1) * half.z);
    m.vertices.push_back(offset + rotation * local);
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// The same surface as a triangle soup, three vertices per triangle, as STL writes it.
TriangleMesh unwelded(const TriangleMesh& m) {
  TriangleMesh soup;
  for (const auto& t : m.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (const int i : t) soup.vertices.push_back(m.vertices[static_cast<std::size_t>(i)]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

void expectOrthonormalRightHanded(const Obb& b) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(glm::length(b.axes[i]), 1.0f, 1e-5f);
    for (int j = i + 1; j < 3; ++j) EXPECT_NEAR(glm::dot(b.axes[i], b.axes[j]), 0.0f, 1e-5f);
  }
  EXPECT_GT(glm::dot(glm::cross(b.axes[0], b.axes[1]), b.axes[2]), 0.99f);
}

TEST(ConvexHullVolume, CubeIsItsSideCubed) {
  const TriangleMesh cube = cuboid(vec3(1.0f));
  EXPECT_NEAR(convexHullVolume(cube.vertices), 8.0, 1e-9);
}

TEST(ConvexHullVolume, TetrahedronIsASixth) {
  const std::vector<vec3> tetra = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
  EXPECT_NEAR(convexHullVolume(tetra), 1.0 / 6.0, 1e-9);
}

TEST(ConvexHullVolume, SampledSphereApproachesFourThirdsPi) {
  // Fibonacci points on the unit sphere plus interior points that must not count.
  std::vector<vec3> points;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = i * kPi * (3.0 - std::sqrt(5.0));
    points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < 500; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  const double v = convexHullVolume(points);
  const double sphere = 4.0 / 3.0 * kPi;
  EXPECT_LT(v, sphere);  // an inscribed polytope
  EXPECT_NEAR(v, sphere, 0.005 * sphere);
}

TEST(ConvexHullVolume, RotatedCuboidIsTheProductOfItsSides) {
  std::mt19937 rng(11);
  const TriangleMesh box = cuboid(vec3(1.0f, 0.3f, 0.15f), randomRotation(rng), vec3(5, -2, 3));
  EXPECT_NEAR(convexHullVolume(box.vertices), 2.0 * 0.6 * 0.3, 1e-5);
}

TEST(ConvexHullVolume, FlatAndTooFewPointsAreZero) {
  EXPECT_EQ(convexHullVolume(std::vector<vec3>{}), 0.0);
  EXPECT_EQ(convexHullVolume(std::vector<vec3>{vec3(0), vec3(1, 0, 0), vec3(0, 1, 0)}), 0.0);
  const std::vector<vec3> square = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(1, 1, 0), vec3(0.5f, 0.5f, 0)};
  EXPECT_EQ(convexHullVolume(square), 0.0);
}

TEST(ConvexHullVolume, NonFiniteThrows) {
  const std::vector<vec3> bad = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, NAN)};
  EXPECT_THROW(convexHullVolume(bad), std::invalid_argument);
}

TEST(ConnectedParts, TwoDisjointCubesAreTwoPartsAfterWelding) {
  TriangleMesh both = unwelded(cuboid(vec3(0.5f)));
  const TriangleMesh second = unwelded(cuboid(vec3(0.5f), glm::quat(1, 0, 0, 0), vec3(3, 0, 0)));
  const int base = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) both.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  ASSERT_EQ(both.vertices.size(), 72u);

  const std::vector<TriangleMesh> parts = connectedParts(both);
  ASSERT_EQ(parts.size(), 2u);
  for (const TriangleMesh& p : parts) {
    EXPECT_EQ(p.vertices.size(), 8u);  // 36 copies welded into 8 corners
    EXPECT_EQ(p.triangles.size(), 12u);
  }
  EXPECT_LT(parts[0].vertices[0].x, 1.0f);  // in the order of their first triangle
  EXPECT_GT(parts[1].vertices[0].x, 2.0f);
}

TEST(ConnectedParts, CubesSharingOneCornerAreOnePart) {
  TriangleMesh both = cuboid(vec3(0.5f));
  const TriangleMesh second = cuboid(vec3(0.5f), glm::quat(1, 0, 0, 0), vec3(1, 1, 1));  // corner (0.5,0.5,0.5)
  const int base = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) both.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const std::vector<TriangleMesh> parts = connectedParts(both);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].vertices.size(), 15u);
  // Moved a millimetre apart, the corners no longer weld: two parts.
  for (std::size_t i = 8; i < both.vertices.size(); ++i) both.vertices[i] += vec3(1e-3f);
  EXPECT_EQ(connectedParts(both).size(), 2u);
}

TEST(ConnectedParts, WeldsWithinToleranceOnly) {
  TriangleMesh m;
  m.vertices = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(1e-8f, 0, 0), vec3(0, -1, 0), vec3(-1, 0, 0),
                vec3(0.01f, 0, 0), vec3(0, 0, 1), vec3(0, 0, 2)};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  const std::vector<TriangleMesh> parts = connectedParts(m);  // 1e-8 welds; 0.01 does not
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].triangles.size(), 2u);
  EXPECT_EQ(parts[1].triangles.size(), 1u);
}

TEST(ConnectedParts, BadIndicesAndCoordinatesThrow) {
  TriangleMesh m = cuboid(vec3(1.0f));
  m.triangles.push_back({0, 1, 8});
  EXPECT_THROW(connectedParts(m), std::invalid_argument);
  m.triangles.back() = {-1, 0, 1};
  EXPECT_THROW(connectedParts(m), std::invalid_argument);
  m = cuboid(vec3(1.0f));
  m.vertices[3].y = INFINITY;
  EXPECT_THROW(connectedParts(m), std::invalid_argument);
}

TEST(FitTightObb, RotatedCuboidGivesTheCuboid) {
  std::mt19937 rng(2003);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("seed 2003 trial " + std::to_string(trial));
    const vec3 half(1.0f, 0.4f, 0.1f);
    const glm::quat q = randomRotation(rng);
    const vec3 offset(3.0f, -1.0f, 0.5f);
    TriangleMesh m = cuboid(half, q, offset);
    // Crowd one face with vertices: a point-covariance fit leans toward them, the hull's does not.
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 200; ++i) m.vertices.push_back(offset + q * vec3(u(rng) * half.x, u(rng) * half.y, half.z));
    const Obb b = fitTightObb(m.vertices);
    const double cuboid_volume = 8.0 * half.x * half.y * half.z;
    EXPECT_NEAR(volume(b), cuboid_volume, 0.01 * cuboid_volume);
    EXPECT_NEAR(glm::length(b.center - offset), 0.0f, 1e-4f);
    EXPECT_NEAR(b.half_extents.x, half.x, 1e-3f);  // longest axis first
    EXPECT_NEAR(b.half_extents.y, half.y, 1e-3f);
    EXPECT_NEAR(b.half_extents.z, half.z, 1e-3f);
    EXPECT_NEAR(tightness(b, m.vertices), 1.0, 0.01);
    expectOrthonormalRightHanded(b);
  }
}

TEST(FitTightObb, ContainsEveryPointOfRandomCloudsUnderRandomRotations) {
  const unsigned seed = 12;
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " trial " + std::to_string(trial));
    std::normal_distribution<float> n;
    std::uniform_real_distribution<float> scale(0.01f, 3.0f);
    const vec3 stretch(scale(rng), scale(rng), scale(rng));
    const glm::quat q = randomRotation(rng);
    const vec3 offset(n(rng) * 10.0f, n(rng) * 10.0f, n(rng) * 10.0f);
    const int count = 4 + trial * 7;
    std::vector<vec3> points;
    for (int i = 0; i < count; ++i) points.push_back(offset + q * (stretch * vec3(n(rng), n(rng), n(rng))));
    const Obb b = fitTightObb(points);
    for (std::size_t i = 0; i < points.size(); ++i) ASSERT_TRUE(contains(b, points[i])) << "point " << i;
    expectOrthonormalRightHanded(b);
    // Never smaller than what it contains; and no looser than the covariance box of obb.h.
    EXPECT_GE(tightness(b, points), 1.0 - 1e-6);
    EXPECT_LE(volume(b), volume(fitObb(points)) * (1.0 + 1e-4));
  }
}

TEST(FitTightObb, TriangleGetsARectangleOfTwiceItsArea) {
  std::mt19937 rng(5);
  std::normal_distribution<float> n;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("seed 5 trial " + std::to_string(trial));
    const std::vector<vec3> t = {vec3(n(rng), n(rng), n(rng)), vec3(n(rng), n(rng), n(rng)), vec3(n(rng), n(rng), n(rng))};
    const double area = 0.5 * glm::length(glm::cross(t[1] - t[0], t[2] - t[0]));
    const Obb b = fitTightObb(t);
    for (const vec3& p : t) EXPECT_TRUE(contains(b, p));
    EXPECT_LT(b.half_extents.z, 1e-4f);  // flat: the normal is the last axis
    EXPECT_NEAR(4.0 * b.half_extents.x * b.half_extents.y, 2.0 * area, 1e-3 * area + 1e-5);
  }
}

TEST(FitTightObb, DegenerateInputs) {
  const Obb point = fitTightObb(std::vector<vec3>{vec3(1, 2, 3), vec3(1, 2, 3)});
  EXPECT_EQ(point.center, vec3(1, 2, 3));
  EXPECT_EQ(point.half_extents, vec3(0));
  const std::vector<vec3> line = {vec3(0), vec3(1, 1, 1), vec3(2, 2, 2)};
  const Obb segment = fitTightObb(line);
  EXPECT_NEAR(segment.half_extents.x, std::sqrt(3.0f), 1e-4f);
  EXPECT_LT(segment.half_extents.y, 1e-4f);
  for (const vec3& p : line) EXPECT_TRUE(contains(segment, p));
  EXPECT_THROW(fitTightObb(std::vector<vec3>{}), std::invalid_argument);
  EXPECT_THROW(fitTightObb(std::vector<vec3>{vec3(0), vec3(NAN, 0, 0)}), std::invalid_argument);
  EXPECT_THROW(fitTightObb(line, ObbFitOptions{.max_face_candidates = -1}), std::invalid_argument);
}

TEST(Tightness, CubeIsOneAndLooseBoxIsMore) {
  const TriangleMesh cube = cuboid(vec3(1.0f));
  Obb loose;
  loose.half_extents = vec3(2.0f);
  EXPECT_NEAR(tightness(fitTightObb(cube.vertices), cube.vertices), 1.0, 1e-4);
  EXPECT_NEAR(tightness(loose, cube.vertices), 8.0, 1e-6);
}

}  // namespace
}  // namespace kine
