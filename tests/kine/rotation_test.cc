#include "kine/rotation.h"

#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace kine {
namespace {

double maxDiff(const glm::dmat3& a, const glm::dmat3& b) {
  double m = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m = std::max(m, std::fabs(a[c][r] - b[c][r]));
  return m;
}

// Every order of three signed perpendicular axes: XYZ, ZXY, -Y Z X, ...
std::vector<std::array<glm::dvec3, 3>> axisTriples() {
  const glm::dvec3 basis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<std::array<glm::dvec3, 3>> out;
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs)
      out.push_back({basis[p[0]] * (signs & 1 ? -1.0 : 1.0), basis[p[1]] * (signs & 2 ? -1.0 : 1.0),
                     basis[p[2]] * (signs & 4 ? -1.0 : 1.0)});
  return out;
}

TEST(Rotation, AxisAngleMatchesHandValues) {
  const glm::quat q = axisAngle({0, 0, 1}, std::numbers::pi_v<float> / 2);
  const glm::vec3 v = q * glm::vec3(1, 0, 0);
  EXPECT_NEAR(v.x, 0.0f, 1e-7f);
  EXPECT_NEAR(v.y, 1.0f, 1e-7f);
  EXPECT_NEAR(v.z, 0.0f, 1e-7f);
}

TEST(Rotation, DecomposeRebuildsEveryAxisOrderAndBothBranches) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> a(-std::numbers::pi, std::numbers::pi);
  for (const auto& u : axisTriples()) {
    for (int k = 0; k < 200; ++k) {
      const glm::dvec3 angles(a(rng), a(rng) * 0.5, a(rng));
      const glm::dmat3 R = composeRotation(angles, u[0], u[1], u[2]);
      const EulerAngles e = decomposeRotation(R, u[0], u[1], u[2]);
      ASSERT_LT(maxDiff(composeRotation(e.first, u[0], u[1], u[2]), R), 1e-12);
      ASSERT_LT(maxDiff(composeRotation(e.second, u[0], u[1], u[2]), R), 1e-12);
      // The middle angle was drawn in (-pi/2, pi/2): the first branch gives the angles back.
      EXPECT_NEAR(e.first.x, angles.x, 1e-9);
      EXPECT_NEAR(e.first.y, angles.y, 1e-9);
      EXPECT_NEAR(e.first.z, angles.z, 1e-9);
    }
  }
}

TEST(Rotation, StableNearGimbalLock) {
  for (const auto& u : axisTriples()) {
    for (const double middle : {std::numbers::pi / 2, -std::numbers::pi / 2, std::numbers::pi / 2 - 1e-10,
                                -std::numbers::pi / 2 + 1e-8, std::numbers::pi / 2 + 1e-7}) {
      const glm::dvec3 angles(0.7, middle, -0.4);
      const glm::dmat3 R = composeRotation(angles, u[0], u[1], u[2]);
      const EulerAngles e = decomposeRotation(R, u[0], u[1], u[2]);
      EXPECT_LT(maxDiff(composeRotation(e.first, u[0], u[1], u[2]), R), 1e-7) << "middle " << middle;
      EXPECT_LT(maxDiff(composeRotation(e.second, u[0], u[1], u[2]), R), 1e-7) << "middle " << middle;
    }
  }
}

// The writers' float decomposition against the exact one, in every BVH channel order: same
// branches as the exact one finds for the same float input, to 1e-6 rad away from gimbal lock,
// and a pair that rebuilds R near it.
TEST(Rotation, FastEulerAgreesWithTheExactDecomposition) {
  auto axis = [](char c) { return c == 'X' ? glm::dvec3(1, 0, 0) : c == 'Y' ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1); };
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> a(-std::numbers::pi, std::numbers::pi), m(-1.5, 1.5);
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    const FastEulerOrder fast = fastEulerOrder(order);
    const glm::dvec3 u0 = axis(order[0]), u1 = axis(order[1]), u2 = axis(order[2]);
    for (int k = 0; k < 2000; ++k) {
      const glm::dvec3 angles(a(rng), k % 50 == 0 ? std::numbers::pi / 2 : m(rng), a(rng));
      const glm::dmat3 R = composeRotation(angles, u0, u1, u2);
      const glm::quat q = glm::quat_cast(glm::mat3(R));
      float first[3], second[3];
      fastEuler(fast, q, first, second);
      const glm::dvec3 f(first[0], first[1], first[2]), g(second[0], second[1], second[2]);
      // Both branches rebuild the rotation (float precision).
      EXPECT_LT(maxDiff(composeRotation(f, u0, u1, u2), R), 2e-6) << order << " seed 29 case " << k;
      EXPECT_LT(maxDiff(composeRotation(g, u0, u1, u2), R), 2e-6) << order << " seed 29 case " << k;
      if (k % 50 == 0) continue;  // at the lock only the sum is defined
      const EulerAngles exact = decomposeRotation(glm::dmat3(glm::mat3_cast(q)), u0, u1, u2);  // the same float input
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(wrapAngle(f[c] - exact.first[c]), 0.0, 1e-6) << order << " case " << k;
        EXPECT_NEAR(wrapAngle(g[c] - exact.second[c]), 0.0, 1e-6) << order << " case " << k;
      }
    }
  }
}

TEST(Rotation, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2 * std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace kine
