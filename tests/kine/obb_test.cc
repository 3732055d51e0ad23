// The SAT test against named cases, under argument swaps and random common rigid transforms,
// and against an independent slow oracle (segment clipping in double, no separating axes).
#include "kine/obb.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "kine/detail/obb_portable.h"

namespace kine {
namespace {

using glm::vec3;

Obb box(vec3 center, vec3 half, glm::quat rotation = glm::quat(1, 0, 0, 0)) {
  Obb b;
  b.center = center;
  b.axes = glm::mat3_cast(rotation);
  b.half_extents = half;
  return b;
}

glm::quat about(vec3 axis, float degrees) { return glm::angleAxis(glm::radians(degrees), glm::normalize(axis)); }

// ---- Independent oracle: two closed convex boxes intersect iff an edge of one meets the
// solid of the other (a vertex inside, or crossing a face, both show up as an edge hit).
struct DBox {
  glm::dvec3 c;
  glm::dmat3 r;
  glm::dvec3 h;
};

DBox toDouble(const Obb& b, double grow = 0.0) {
  return {glm::dvec3(b.center), glm::dmat3(b.axes), glm::dvec3(b.half_extents) + glm::dvec3(grow)};
}

bool segmentHitsBox(const glm::dvec3& p0w, const glm::dvec3& p1w, const DBox& b) {
  const glm::dvec3 p0 = glm::transpose(b.r) * (p0w - b.c);
  const glm::dvec3 p1 = glm::transpose(b.r) * (p1w - b.c);
  const glm::dvec3 d = p1 - p0;
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double h = std::max(b.h[i], 0.0);
    if (std::fabs(d[i]) < 1e-300) {
      if (std::fabs(p0[i]) > h) return false;
      continue;
    }
    double a = (-h - p0[i]) / d[i], c = (h - p0[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  return true;
}

bool edgesHit(const DBox& a, const DBox& b) {
  glm::dvec3 v[8];
  for (int k = 0; k < 8; ++k) {
    v[k] = a.c;
    for (int i = 0; i < 3; ++i) v[k] += a.r[i] * (((k >> i) & 1 ? 1.0 : -1.0) * std::max(a.h[i], 0.0));
  }
  for (int k = 0; k < 8; ++k) {
    for (int i = 0; i < 3; ++i) {
      const int m = k | (1 << i);
      if (m != k && segmentHitsBox(v[k], v[m], b)) return true;
    }
  }
  return false;
}

bool oracle(const Obb& a, const Obb& b, double grow = 0.0) {
  const DBox da = toDouble(a, grow), db = toDouble(b, grow);
  return edgesHit(da, db) || edgesHit(db, da);
}

// Which classes of the 15 axes separate the pair, computed in double: bit 0 a face axis of
// a, bit 1 a face axis of b, bit 2 an edge-edge cross axis. Used only to check that each
// named case is the case its name says.
int separatingClasses(const Obb& a, const Obb& b) {
  const DBox da = toDouble(a), db = toDouble(b);
  auto separates = [&](glm::dvec3 axis) {
    const double len = glm::length(axis);
    if (len < 1e-9) return false;
    axis /= len;
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += da.h[i] * std::fabs(glm::dot(da.r[i], axis));
      rb += db.h[i] * std::fabs(glm::dot(db.r[i], axis));
    }
    return std::fabs(glm::dot(db.c - da.c, axis)) > ra + rb + 1e-9;
  };
  int classes = 0;
  for (int i = 0; i < 3; ++i) {
    if (separates(da.r[i])) classes |= 1;
    if (separates(db.r[i])) classes |= 2;
    for (int j = 0; j < 3; ++j) {
      if (separates(glm::cross(da.r[i], db.r[j]))) classes |= 4;
    }
  }
  return classes;
}

Obb transformed(const Obb& b, const glm::quat& q, const vec3& t) {
  const glm::mat3 r = glm::mat3_cast(q);
  Obb o = b;
  o.center = r * b.center + t;
  o.axes = r * b.axes;
  return o;
}

glm::quat randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

struct NamedCase {
  const char* name;
  Obb a, b;
  bool overlap;
  int classes;  // expected separating classes (0 when overlapping)
};

std::vector<NamedCase> namedCases() {
  const vec3 unit(1.0f);
  return {
      {"separated by a face axis of A", box({3.5f, 0, 0}, unit), box({0, 0, 0}, unit, about({0, 0, 1}, 30)), false, 0},
      {"separated by a face axis of B only", box({0, 0, 0}, unit), box({1.9f, 1.9f, 0}, unit, about({0, 0, 1}, 45)), false, 2},
      {"separated by an edge-edge cross axis only", box({0, 0, 0}, unit, about({0, 0, 1}, 45)),
       box({0, 2.9f, 0}, unit, about({1, 0, 0}, 45)), false, 4},
      {"edge-edge crossing, overlapping", box({0, 0, 0}, unit, about({0, 0, 1}, 45)),
       box({0, 2.7f, 0}, unit, about({1, 0, 0}, 45)), true, 0},
      {"touching faces", box({0, 0, 0}, unit), box({2, 0, 0}, unit), true, 0},
      {"touching edges", box({0, 0, 0}, unit), box({2, 2, 0}, unit), true, 0},
      {"touching corners", box({0, 0, 0}, unit), box({2, 2, 2}, unit), true, 0},
      {"faces a millimetre apart", box({0, 0, 0}, unit), box({2.001f, 0, 0}, unit), false, 0},
      {"one inside the other", box({0, 0, 0}, {3, 2, 1}, about({1, 2, 3}, 40)), box({0.1f, 0.2f, 0}, {0.2f, 0.1f, 0.3f}, about({3, 1, 0}, 70)), true, 0},
      {"identical boxes", box({0.3f, 0.1f, 0}, unit, about({1, 1, 0}, 20)), box({0.3f, 0.1f, 0}, unit, about({1, 1, 0}, 20)), true, 0},
      {"45 degrees, corner pokes in", box({0, 0, 0}, unit, about({0, 0, 1}, 45)), box({2.3f, 0, 0}, unit), true, 0},
      {"45 degrees, corner just short", box({0, 0, 0}, unit, about({0, 0, 1}, 45)), box({2.5f, 0, 0}, unit), false, 0},
      {"parallel edges, separated", box({0, 0, 0}, {1, 0.2f, 3}), box({2.01f, 0.1f, 0.5f}, {1, 0.2f, 3}), false, 0},
      {"parallel edges, overlapping", box({0, 0, 0}, {1, 0.2f, 3}), box({1.99f, 0.1f, 0.5f}, {1, 0.2f, 3}), true, 0},
      {"nearly parallel edges, separated", box({0, 0, 0}, unit), box({2.01f, 0, 0}, unit, about({0, 0, 1}, 1e-5f)), false, 0},
      {"flat plate touching a box", box({0, 0, 0}, {1, 0, 1}), box({0, 1, 0}, unit), true, 0},
      {"flat plate just clear of a box", box({0, 0, 0}, {1, 0, 1}), box({0, 1.001f, 0}, unit), false, 0},
  };
}

TEST(Overlaps, NamedCasesInBothOrders) {
  for (const NamedCase& c : namedCases()) {
    EXPECT_EQ(overlaps(c.a, c.b), c.overlap) << c.name;
    EXPECT_EQ(overlaps(c.b, c.a), c.overlap) << c.name << " (swapped)";
    EXPECT_EQ(detail::overlapsPortable(c.a, c.b), c.overlap) << c.name << " (portable)";
    EXPECT_EQ(detail::overlapsPortable(c.b, c.a), c.overlap) << c.name << " (portable, swapped)";
    // The oracle agrees, so the table itself is right.
    EXPECT_EQ(oracle(c.a, c.b), c.overlap) << c.name << " (oracle)";
    if (c.classes != 0) {
      // Face-axis classes exactly; cross axes may coincide with face axes when the boxes
      // share an axis, so an expected cross-axis separation is only required to be there.
      const int found = separatingClasses(c.a, c.b);
      EXPECT_EQ(found & 3, c.classes & 3) << c.name << " (which face axes separate)";
      if (c.classes & 4) {
        EXPECT_TRUE(found & 4) << c.name << " (a cross axis separates)";
      }
    }
  }
}

TEST(Overlaps, NamedCasesUnderRandomRigidTransforms) {
  const std::uint64_t seed = 12345;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> shift(-1.0f, 1.0f);
  for (const NamedCase& c : namedCases()) {
    for (int k = 0; k < 200; ++k) {
      const glm::quat q = randomRotation(rng);
      const vec3 t(shift(rng), shift(rng), shift(rng));
      const Obb a = transformed(c.a, q, t), b = transformed(c.b, q, t);
      ASSERT_EQ(overlaps(a, b), c.overlap) << c.name << ", transform " << k << ", seed " << seed;
      ASSERT_EQ(overlaps(b, a), c.overlap) << c.name << " (swapped), transform " << k << ", seed " << seed;
    }
  }
}

TEST(Overlaps, AgreesWithSlowOracleOnRandomPairs) {
  const std::uint64_t seed = 20030521;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> pos(-1.2f, 1.2f), ext(0.02f, 1.0f);
  const int kPairs = 100000;
  int overlapping = 0, disagreements = 0, touchingDisagreements = 0;
  double worstGap = 0.0;
  for (int i = 0; i < kPairs; ++i) {
    const Obb a = box({pos(rng), pos(rng), pos(rng)}, {ext(rng), ext(rng), ext(rng)}, randomRotation(rng));
    const Obb b = box({pos(rng), pos(rng), pos(rng)}, {ext(rng), ext(rng), ext(rng)}, randomRotation(rng));
    const bool fast = overlaps(a, b);
    ASSERT_EQ(fast, overlaps(b, a)) << "pair " << i << ", seed " << seed;
    ASSERT_EQ(fast, detail::overlapsPortable(a, b)) << "pair " << i << ", seed " << seed;
    const bool slow = oracle(a, b);
    overlapping += slow;
    if (fast == slow) continue;
    ++disagreements;
    // A disagreement is allowed only where the boxes touch within rounding: growing both by
    // 1e-5 m makes the oracle see overlap and shrinking them by 1e-5 m makes it see none.
    if (oracle(a, b, 1e-5) && !oracle(a, b, -1e-5)) {
      ++touchingDisagreements;
      double lo = 0.0, hi = 1e-5;  // how much growth or shrink flips the oracle
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (oracle(a, b, slow ? -mid : mid) != slow ? hi : lo) = mid;
      }
      worstGap = std::max(worstGap, hi);
    } else {
      ADD_FAILURE() << "pair " << i << " (seed " << seed << "): overlaps says " << fast << ", oracle says " << slow;
    }
  }
  std::printf("[ oracle   ] %d random pairs, %d overlapping, %d disagreements, all touching within %.3g m\n", kPairs,
              overlapping, disagreements, worstGap);
  EXPECT_EQ(disagreements, touchingDisagreements);
  // The distribution gives a fair mix of both answers.
  EXPECT_GT(overlapping, kPairs / 5);
  EXPECT_LT(overlapping, kPairs * 4 / 5);
}

TEST(Overlaps, NearTouchingPairsAgreeWithOracleBeyondRounding) {
  // Pairs pushed apart along a random direction until they are a known gap from touching.
  const std::uint64_t seed = 77;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> ext(0.05f, 0.8f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const Obb a = box({0, 0, 0}, {ext(rng), ext(rng), ext(rng)}, randomRotation(rng));
    Obb b = box({0, 0, 0}, {ext(rng), ext(rng), ext(rng)}, randomRotation(rng));
    const vec3 dir = glm::normalize(vec3(n(rng), n(rng), n(rng)));
    // Bisect the distance along dir where the oracle flips: the touching distance.
    double lo = 0.0, hi = 5.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      b.center = vec3(dir * static_cast<float>(mid));
      (oracle(a, b) ? lo : hi) = mid;
    }
    for (const double gap : {-1e-3, 1e-3}) {
      b.center = vec3(dir * static_cast<float>(lo + gap));
      const bool expected = gap < 0;
      ASSERT_EQ(overlaps(a, b), expected) << "pair " << i << " at gap " << gap << ", seed " << seed;
      ASSERT_EQ(overlaps(b, a), expected) << "pair " << i << " (swapped) at gap " << gap << ", seed " << seed;
    }
  }
}

TEST(FitObb, ContainsEveryPointAndRecoversARotatedBox) {
  const std::uint64_t seed = 99;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const Obb truth = box({u(rng), u(rng), u(rng)}, {0.9f, 0.5f, 0.2f}, randomRotation(rng));
    vec3 pts[8];
    corners(truth, pts);
    std::vector<vec3> cloud(pts, pts + 8);
    // Interior points in all eight mirror images keep the covariance diagonal in the box's
    // frame, so the principal axes are still the box's own.
    for (int k = 0; k < 10; ++k) {
      const vec3 local(u(rng) * 0.9f, u(rng) * 0.5f, u(rng) * 0.2f);
      for (int m = 0; m < 8; ++m) {
        const vec3 mirrored(m & 1 ? -local.x : local.x, m & 2 ? -local.y : local.y, m & 4 ? -local.z : local.z);
        cloud.push_back(truth.center + truth.axes * mirrored);
      }
    }
    const Obb fit = fitObb(cloud);
    for (const vec3& p : cloud) ASSERT_TRUE(contains(fit, p)) << "trial " << trial << ", seed " << seed;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::fabs(glm::dot(fit.axes[i], truth.axes[i])), 1.0f, 1e-4f) << "axis " << i << ", trial " << trial;
      EXPECT_NEAR(fit.half_extents[i], truth.half_extents[i], 1e-4f) << "extent " << i << ", trial " << trial;
    }
    EXPECT_NEAR(glm::length(fit.center - truth.center), 0.0f, 1e-4f);
    EXPECT_NEAR(glm::determinant(fit.axes), 1.0f, 1e-5f);
  }
}

TEST(FitObb, RandomCloudsAreContained) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<vec3> cloud;
    for (int k = 0; k < 30; ++k) cloud.push_back({u(rng), u(rng) * 0.3f, u(rng) * 0.1f + 2.0f});
    const Obb fit = fitObb(cloud);
    for (const vec3& p : cloud) ASSERT_TRUE(contains(fit, p)) << "trial " << trial;
  }
}

TEST(FitObb, DegenerateInputStaysSane) {
  const glm::mat3 r = glm::mat3_cast(about({1, 2, 3}, 33));
  // Flat: a rotated square grid.
  std::vector<vec3> flat;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) flat.push_back(r * vec3(0.2f * i, 0.1f * k, 0.0f) + vec3(1, 2, 3));
  Obb f = fitObb(flat);
  EXPECT_LT(f.half_extents.z, 1e-5f);
  EXPECT_NEAR(f.half_extents.x, 0.4f, 1e-5f);
  EXPECT_NEAR(f.half_extents.y, 0.1f, 1e-5f);
  EXPECT_NEAR(glm::determinant(f.axes), 1.0f, 1e-5f);
  for (const vec3& p : flat) EXPECT_TRUE(contains(f, p));
  // Collinear.
  std::vector<vec3> line;
  for (int i = 0; i < 7; ++i) line.push_back(r * vec3(0.3f * i, 0, 0));
  Obb l = fitObb(line);
  EXPECT_NEAR(l.half_extents.x, 0.9f, 1e-5f);
  EXPECT_LT(l.half_extents.y, 1e-5f);
  EXPECT_LT(l.half_extents.z, 1e-5f);
  EXPECT_NEAR(glm::determinant(l.axes), 1.0f, 1e-5f);
  for (const vec3& p : line) EXPECT_TRUE(contains(l, p));
  // A single repeated point.
  std::vector<vec3> point(4, vec3(0.5f, -1.0f, 2.0f));
  Obb p = fitObb(point);
  EXPECT_EQ(p.center, vec3(0.5f, -1.0f, 2.0f));
  EXPECT_EQ(p.half_extents, vec3(0.0f));
  EXPECT_EQ(p.axes, glm::mat3(1.0f));
  // Nothing at all, or garbage.
  EXPECT_THROW(fitObb({}), std::invalid_argument);
  std::vector<vec3> bad{{0, 0, 0}, {NAN, 0, 0}};
  EXPECT_THROW(fitObb(bad), std::invalid_argument);
}

}  // namespace
}  // namespace kine
