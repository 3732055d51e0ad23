// The box-triangle SAT and the OBB tree against an independent oracle (the triangle clipped
// by the box's six slabs in double: it meets the box iff something is left), named cases, an
// L-shaped mesh whose hollow the tree sees and a single box does not, and random poses.
#include "kine/mesh/obb_tree.h"

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

namespace kine {
namespace {

using glm::dvec3;
using glm::vec3;
using Triangle = std::array<vec3, 3>;

glm::quat randomRotation(std::mt19937& rng) {
  std::normal_distribution<float> n;
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

Obb box(vec3 center, vec3 half, glm::quat rotation = glm::quat(1, 0, 0, 0)) {
  Obb b;
  b.center = center;
  b.axes = glm::mat3_cast(rotation);
  b.half_extents = half;
  return b;
}

// ---- Oracle: Sutherland-Hodgman clipping of the triangle by the box's slabs, in double.
bool oracleMeets(const Obb& b, const Triangle& t, double grow) {
  std::vector<dvec3> poly;
  for (const vec3& p : t) {
    const dvec3 d = dvec3(p) - dvec3(b.center);
    poly.emplace_back(glm::dot(d, dvec3(b.axes[0])), glm::dot(d, dvec3(b.axes[1])), glm::dot(d, dvec3(b.axes[2])));
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const double limit = double(b.half_extents[axis]) + grow;  // keep sign * x <= limit
      std::vector<dvec3> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const dvec3& a = poly[i];
        const dvec3& c = poly[(i + 1) % poly.size()];
        const double da = sign * a[axis] - limit, dc = sign * c[axis] - limit;
        if (da <= 0) out.push_back(a);
        if ((da < 0 && dc > 0) || (da > 0 && dc < 0)) out.push_back(a + (c - a) * (da / (da - dc)));
      }
      poly.swap(out);
      if (poly.empty()) return false;
    }
  }
  return true;
}

// Clear answers only: the same with the box grown and shrunk by a hair.
enum class Truth { kApart, kMeets, kTooClose };
Truth oracle(const Obb& b, const Triangle& t) {
  const bool grown = oracleMeets(b, t, 1e-4), shrunk = oracleMeets(b, t, -1e-4);
  if (grown != shrunk) return Truth::kTooClose;
  return shrunk ? Truth::kMeets : Truth::kApart;
}

TEST(BoxTriangleOverlap, NamedCases) {
  const Obb unit = box(vec3(0), vec3(1));
  struct Case {
    const char* name;
    Triangle t;
    bool expected;
  };
  const Case cases[] = {
      {"far away", {vec3(5, 5, 5), vec3(6, 5, 5), vec3(5, 6, 5)}, false},
      {"vertex inside", {vec3(0.5f, 0.5f, 0.5f), vec3(6, 5, 5), vec3(5, 6, 5)}, true},
      {"crossing through", {vec3(-3, -3, 0), vec3(3, -3, 0), vec3(0, 3, 0)}, true},
      {"lying on the top face", {vec3(-3, -3, 1), vec3(3, -3, 1), vec3(0, 3, 1)}, true},
      {"just above the top face", {vec3(-3, -3, 1.001f), vec3(3, -3, 1.001f), vec3(0, 3, 1.001f)}, false},
      {"plane touching a corner", {vec3(3, 0, 0), vec3(0, 3, 0), vec3(0, 0, 3)}, true},
      {"plane just past a corner (normal axis)", {vec3(3.01f, 0, 0), vec3(0, 3.01f, 0), vec3(0, 0, 3.01f)}, false},
      // Only an edge-edge axis separates: the triangle's edge runs past the box's edge at
      // x = y = 1 diagonally, the triangle lying out beyond it.
      {"edge past an edge (cross axis)", {vec3(2.05f, 0, -3), vec3(0, 2.05f, 3), vec3(3, 3, 0)}, false},
      {"edge touching an edge", {vec3(2, 0, -3), vec3(0, 2, 3), vec3(3, 3, 0)}, true},
      {"degenerate point inside", {vec3(0.2f), vec3(0.2f), vec3(0.2f)}, true},
      {"degenerate segment outside", {vec3(2, 2, 0), vec3(3, 3, 0), vec3(2, 2, 0)}, false},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(overlaps(unit, c.t), c.expected) << c.name;
    const Triangle reversed = {c.t[2], c.t[1], c.t[0]};
    EXPECT_EQ(overlaps(unit, reversed), c.expected) << c.name << " (reversed winding)";
    if (std::string(c.name).find("touching") == std::string::npos && std::string(c.name).find("lying") == std::string::npos) {
      EXPECT_EQ(oracleMeets(unit, c.t, 0.0), c.expected) << c.name << " (oracle)";
    }
  }
}

TEST(BoxTriangleOverlap, AgreesWithClippingOracleOnRandomPairs) {
  const unsigned seed = 99;
  std::mt19937 rng(seed);
  std::normal_distribution<float> n;
  std::uniform_real_distribution<float> size(0.05f, 1.5f);
  int meets = 0, apart = 0;
  for (int i = 0; i < 20000; ++i) {
    const Obb b = box(vec3(n(rng), n(rng), n(rng)), vec3(size(rng), size(rng), size(rng)), randomRotation(rng));
    const vec3 c(n(rng) * 1.5f, n(rng) * 1.5f, n(rng) * 1.5f);
    const float s = size(rng);
    const Triangle t = {c + s * vec3(n(rng), n(rng), n(rng)), c + s * vec3(n(rng), n(rng), n(rng)),
                        c + s * vec3(n(rng), n(rng), n(rng))};
    const Truth truth = oracle(b, t);
    if (truth == Truth::kTooClose) continue;
    ASSERT_EQ(overlaps(b, t), truth == Truth::kMeets) << "seed " << seed << " pair " << i;
    (truth == Truth::kMeets ? meets : apart)++;
  }
  EXPECT_GT(meets, 2000);
  EXPECT_GT(apart, 2000);
}

// An L-shaped prism: the L (0,0)-(2,0)-(2,0.5)-(0.5,0.5)-(0.5,2)-(0,2), z from 0 to 1.
TriangleMesh lShape() {
  const float outline[6][2] = {{0, 0}, {2, 0}, {2, 0.5f}, {0.5f, 0.5f}, {0.5f, 2}, {0, 2}};
  TriangleMesh m;
  for (const float z : {0.0f, 1.0f}) {
    for (const auto& p : outline) m.vertices.emplace_back(p[0], p[1], z);
  }
  // Caps: a fan from the reflex corner 3 stays inside the L.
  for (const auto& fan : {std::array<int, 2>{4, 5}, {5, 0}, {0, 1}, {1, 2}}) {
    m.triangles.push_back({3, fan[1], fan[0]});
    m.triangles.push_back({9, 6 + fan[0], 6 + fan[1]});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.triangles.push_back({i, j, 6 + j});
    m.triangles.push_back({i, 6 + j, 6 + i});
  }
  return m;
}

// The same L from seven 0.5 x 0.5 x 1 cells, each face of a cell that no other cell covers
// as two triangles: a finer mesh, whose centroids split cleanly.
TriangleMesh lFromCells() {
  const int cells[7][2] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}, {0, 2}, {0, 3}};
  const auto occupied = [&](int x, int y) {
    for (const auto& c : cells) {
      if (c[0] == x && c[1] == y) return true;
    }
    return false;
  };
  TriangleMesh m;
  const auto quad = [&](vec3 a, vec3 b, vec3 c, vec3 d) {
    const int base = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c, d});
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  };
  for (const auto& c : cells) {
    const float x0 = 0.5f * float(c[0]), x1 = x0 + 0.5f, y0 = 0.5f * float(c[1]), y1 = y0 + 0.5f;
    quad(vec3(x0, y0, 0), vec3(x0, y1, 0), vec3(x1, y1, 0), vec3(x1, y0, 0));
    quad(vec3(x0, y0, 1), vec3(x1, y0, 1), vec3(x1, y1, 1), vec3(x0, y1, 1));
    if (!occupied(c[0] - 1, c[1])) quad(vec3(x0, y0, 0), vec3(x0, y0, 1), vec3(x0, y1, 1), vec3(x0, y1, 0));
    if (!occupied(c[0] + 1, c[1])) quad(vec3(x1, y0, 0), vec3(x1, y1, 0), vec3(x1, y1, 1), vec3(x1, y0, 1));
    if (!occupied(c[0], c[1] - 1)) quad(vec3(x0, y0, 0), vec3(x1, y0, 0), vec3(x1, y0, 1), vec3(x0, y0, 1));
    if (!occupied(c[0], c[1] + 1)) quad(vec3(x0, y1, 0), vec3(x0, y1, 1), vec3(x1, y1, 1), vec3(x1, y1, 0));
  }
  return m;
}

bool bruteForce(const TriangleMesh& m, const Obb& b) {
  for (const auto& t : m.triangles) {
    if (overlaps(b, Triangle{m.vertices[static_cast<std::size_t>(t[0])], m.vertices[static_cast<std::size_t>(t[1])],
                             m.vertices[static_cast<std::size_t>(t[2])]})) {
      return true;
    }
  }
  return false;
}

Obb moved(const Transform& pose, const Obb& b) {
  Obb out = b;
  out.center = pose.apply(b.center);
  out.axes = glm::mat3_cast(pose.rotation) * b.axes;
  return out;
}

// The coarse L's long triangles defeat every split (each child's box would be the whole L),
// so its tree is one leaf, and still exact; the finer L's tree has arms of its own.
TEST(ObbTree, LFromCellsSplitsIntoItsArms) {
  const ObbTree tree(lFromCells(), ObbTreeOptions{.leaf_triangles = 2});
  ASSERT_GT(tree.nodes().size(), 1u);
  const ObbTree::Node& root = tree.nodes()[0];
  const double children = volume(tree.nodes()[static_cast<std::size_t>(root.left)].box) +
                          volume(tree.nodes()[static_cast<std::size_t>(root.right)].box);
  EXPECT_LT(children, 0.75 * volume(root.box));
  EXPECT_NEAR(volume(root.box), 4.0, 1e-3);
}

class ObbTreeL : public testing::TestWithParam<bool> {};

TEST_P(ObbTreeL, HollowIsEmptyForTheTreeButNotForOneBox) {
  const TriangleMesh l = GetParam() ? lFromCells() : lShape();
  const ObbTree tree(l, ObbTreeOptions{.leaf_triangles = 2});
  const Obb single = fitTightObb(l.vertices);
  const Obb hollow = box(vec3(1.0f, 1.0f, 0.5f), vec3(0.1f));
  EXPECT_TRUE(overlaps(single, hollow));
  EXPECT_FALSE(overlaps(tree, hollow));

  struct Case {
    const char* name;
    Obb query;
    bool expected;
  };
  const Case cases[] = {
      {"on the horizontal arm's inner face", box(vec3(1.25f, 0.625f, 0.5f), vec3(0.125f)), true},
      {"on the vertical arm's inner face", box(vec3(0.625f, 1.25f, 0.5f), vec3(0.125f)), true},
      {"on the horizontal arm's end", box(vec3(2.125f, 0.25f, 0.5f), vec3(0.125f)), true},
      {"on the top of the corner", box(vec3(0.25f, 0.25f, 1.125f), vec3(0.125f)), true},
      {"a hair off the horizontal arm", box(vec3(1.25f, 0.635f, 0.5f), vec3(0.125f)), false},
      {"a hair off the vertical arm", box(vec3(0.635f, 1.25f, 0.5f), vec3(0.125f)), false},
      {"tilted into the hollow's corner", box(vec3(0.7f, 0.7f, 0.5f), vec3(0.3f, 0.05f, 0.05f), glm::angleAxis(0.785398f, vec3(0, 0, 1))), true},
      {"across the whole L", box(vec3(1, 1, 0.5f), vec3(3)), true},
  };
  std::mt19937 rng(31);
  for (const Case& c : cases) {
    EXPECT_EQ(overlaps(tree, c.query), c.expected) << c.name;
    EXPECT_EQ(bruteForce(l, c.query), c.expected) << c.name << " (brute force)";
    // The same answer with the tree and the box moved together.
    for (int k = 0; k < 5; ++k) {
      const Transform pose{randomRotation(rng), vec3(3, -1, 2) * float(k)};
      const bool touching = std::string(c.name).find(" on ") != std::string::npos || std::string(c.name).find("on the") == 0;
      if (!touching) {
        EXPECT_EQ(overlaps(tree, moved(pose, c.query), pose), c.expected) << c.name << " moved " << k;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CoarseAndFine, ObbTreeL, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& info) { return info.param ? "FromCells" : "Coarse"; });

// A bumpy closed sphere (latitude-longitude, radial noise) and some loose triangles.
TriangleMesh bumpySphere(std::mt19937& rng, int rings, int sectors) {
  TriangleMesh m;
  std::uniform_real_distribution<float> bump(0.8f, 1.2f);
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const float theta = 3.14159265f * float(r) / float(rings), phi = 6.2831853f * float(s) / float(sectors);
      m.vertices.push_back(bump(rng) * vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const int a = r * sectors + s, b = r * sectors + (s + 1) % sectors;
      m.triangles.push_back({a, b, a + sectors});
      m.triangles.push_back({b, b + sectors, a + sectors});
    }
  }
  return m;
}

TEST(ObbTree, AgreesWithBruteForceOnRandomBoxesAndPoses) {
  const unsigned seed = 4242;
  std::mt19937 rng(seed);
  const TriangleMesh mesh = bumpySphere(rng, 16, 24);
  const ObbTree tree(mesh);
  std::normal_distribution<float> n;
  std::uniform_real_distribution<float> size(0.01f, 0.4f);
  int hits = 0, misses = 0, oracle_checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Obb query = box(vec3(n(rng), n(rng), n(rng)) * 0.8f, vec3(size(rng), size(rng), size(rng)), randomRotation(rng));
    const bool expected = bruteForce(mesh, query);
    ASSERT_EQ(overlaps(tree, query), expected) << "seed " << seed << " box " << i;
    (expected ? hits : misses)++;
    // The brute force itself against the clipping oracle, on the clear cases.
    if (i % 10 == 0) {
      bool any_meets = false, any_close = false;
      for (const auto& t : mesh.triangles) {
        const Truth truth = oracle(query, {mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                                           mesh.vertices[static_cast<std::size_t>(t[2])]});
        any_meets |= truth == Truth::kMeets;
        any_close |= truth == Truth::kTooClose;
      }
      if (any_meets || !any_close) {
        ASSERT_EQ(expected, any_meets) << "seed " << seed << " box " << i << " (oracle)";
        ++oracle_checked;
      }
    }
    // A placed tree answers as the mesh moved by the same pose.
    if (i % 4 == 0) {
      const Transform pose{randomRotation(rng), vec3(n(rng), n(rng), n(rng)) * 5.0f};
      const Obb placed = moved(pose, query);
      TriangleMesh moved_mesh = mesh;
      for (vec3& v : moved_mesh.vertices) v = pose.apply(v);
      const bool placed_truth = bruteForce(moved_mesh, placed);
      if (placed_truth == expected) {
        EXPECT_EQ(overlaps(tree, placed, pose), expected) << "seed " << seed << " box " << i << " moved";
      }
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
  EXPECT_GT(oracle_checked, 1500);
}

TEST(ObbTree, NodeBoxesContainTheirTrianglesAndDepthsCover) {
  std::mt19937 rng(8);
  const TriangleMesh mesh = bumpySphere(rng, 12, 16);
  const ObbTree tree(mesh, ObbTreeOptions{.leaf_triangles = 1});
  EXPECT_GT(tree.depth(), 3);
  int triangles_in_leaves = 0;
  for (const ObbTree::Node& node : tree.nodes()) {
    for (int t = node.first_triangle; t < node.first_triangle + node.triangle_count; ++t) {
      for (const vec3& p : tree.triangles()[static_cast<std::size_t>(t)]) ASSERT_TRUE(contains(node.box, p));
    }
    if (node.isLeaf()) triangles_in_leaves += node.triangle_count;
    if (!node.isLeaf()) {
      const ObbTree::Node& l = tree.nodes()[static_cast<std::size_t>(node.left)];
      const ObbTree::Node& r = tree.nodes()[static_cast<std::size_t>(node.right)];
      EXPECT_EQ(l.triangle_count + r.triangle_count, node.triangle_count);
      EXPECT_EQ(l.depth, node.depth + 1);
    }
  }
  EXPECT_EQ(triangles_in_leaves, static_cast<int>(mesh.triangles.size()));
  EXPECT_EQ(boxesAtDepth(tree, 0).size(), 1u);
  // Every triangle lies in one of the boxes at every depth.
  for (int depth = -1; depth <= tree.depth() + 1; ++depth) {
    const std::vector<Obb> boxes = boxesAtDepth(tree, depth);
    for (const auto& t : tree.triangles()) {
      bool inside = false;
      for (const Obb& b : boxes) inside = inside || (contains(b, t[0]) && contains(b, t[1]) && contains(b, t[2]));
      ASSERT_TRUE(inside) << "depth " << depth;
    }
  }
}

TEST(ObbTree, CoarseDepthNeverMissesAnExactContact) {
  std::mt19937 rng(77);
  const TriangleMesh l = lShape();
  const ObbTree tree(l, ObbTreeOptions{.leaf_triangles = 1, .stop_when_children_not_smaller = false});
  std::uniform_real_distribution<float> u(-0.5f, 2.5f), size(0.02f, 0.3f);
  int coarser = 0;
  for (int i = 0; i < 5000; ++i) {
    const Obb query = box(vec3(u(rng), u(rng), u(rng) * 0.5f), vec3(size(rng), size(rng), size(rng)), randomRotation(rng));
    const bool exact = overlaps(tree, query);
    for (int depth = 0; depth <= tree.depth(); ++depth) {
      const bool coarse = overlaps(tree, query, Transform{}, depth);
      if (exact) {
        ASSERT_TRUE(coarse) << "box " << i << " depth " << depth;
      }
      coarser += coarse && !exact;
    }
  }
  EXPECT_GT(coarser, 0);
  EXPECT_TRUE(overlaps(tree, box(vec3(1.0f, 1.0f, 0.5f), vec3(0.1f)), Transform{}, 0));  // the root box sees the hollow
}

TEST(ObbTree, RejectsEmptyMeshesAndBadOptions) {
  EXPECT_THROW(ObbTree(TriangleMesh{}), std::invalid_argument);
  EXPECT_THROW(ObbTree(lShape(), ObbTreeOptions{.leaf_triangles = 0}), std::invalid_argument);
  TriangleMesh bad = lShape();
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(ObbTree{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace kine
