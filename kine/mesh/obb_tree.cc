#include "kine/mesh/obb_tree.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kine {

namespace {

glm::vec3 centroid(const std::array<glm::vec3, 3>& t) { return (t[0] + t[1] + t[2]) * (1.0f / 3.0f); }

Obb fitTriangles(std::span<const std::array<glm::vec3, 3>> triangles, const ObbFitOptions& fit,
                 std::vector<glm::vec3>& scratch) {
  scratch.clear();
  for (const auto& t : triangles) scratch.insert(scratch.end(), t.begin(), t.end());
  return fitTightObb(scratch, fit);
}

double paddedVolume(const Obb& b, double pad) {
  return (2.0 * b.half_extents.x + pad) * (2.0 * b.half_extents.y + pad) * (2.0 * b.half_extents.z + pad);
}

// Whether [lo, hi] misses [-r, r]: the projections on one axis are apart.
inline bool apart(float p0, float p1, float p2, float r) {
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

ObbTree::ObbTree(const TriangleMesh& mesh, const ObbTreeOptions& options) {
  if (options.leaf_triangles < 1) {
    throw std::invalid_argument("ObbTree: expected leaf_triangles >= 1, got " + std::to_string(options.leaf_triangles));
  }
  validateMesh(mesh);
  if (mesh.triangles.empty()) throw std::invalid_argument("ObbTree: expected a mesh with at least one triangle, got none");
  triangles_.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles_.push_back({mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                          mesh.vertices[static_cast<std::size_t>(t[2])]});
  }
  nodes_.reserve(2 * triangles_.size());
  std::vector<glm::vec3> scratch;

  // Depth first, so every child comes after its parent. A node is pushed with its box; its
  // children are fitted before deciding whether to keep them.
  struct Pending {
    int node;
  };
  std::vector<Pending> work;
  Node root;
  root.box = fitTriangles(triangles_, options.fit, scratch);
  root.triangle_count = static_cast<int>(triangles_.size());
  nodes_.push_back(root);
  work.push_back({0});
  while (!work.empty()) {
    const int index = work.back().node;
    work.pop_back();
    const Node node = nodes_[static_cast<std::size_t>(index)];
    depth_ = std::max(depth_, node.depth);
    if (node.triangle_count <= options.leaf_triangles || node.depth >= kObbTreeMaxDepth) continue;
    const auto begin = triangles_.begin() + node.first_triangle;
    const auto end = begin + node.triangle_count;

    // Split at the mean of the centroids along the box's longest axis; when every centroid
    // falls on one side, or the split leaves a child as large as the node, along the next.
    int axis_order[3] = {0, 1, 2};
    std::sort(axis_order, axis_order + 3,
              [&](int a, int b) { return node.box.half_extents[a] > node.box.half_extents[b]; });
    const std::span<const std::array<glm::vec3, 3>> all(triangles_);
    const double pad = 2e-6 * glm::length(node.box.half_extents);
    const double node_volume = paddedVolume(node.box, pad);
    Node left, right;
    bool split = false;
    for (const int axis : axis_order) {
      const glm::vec3 direction = node.box.axes[axis];
      double mean = 0.0;
      for (auto it = begin; it != end; ++it) mean += glm::dot(centroid(*it) - node.box.center, direction);
      mean /= node.triangle_count;
      const auto middle = std::partition(begin, end, [&](const std::array<glm::vec3, 3>& t) {
        return glm::dot(centroid(t) - node.box.center, direction) < mean;
      });
      const long left_count = middle - begin;
      if (left_count == 0 || left_count == node.triangle_count) continue;
      left.first_triangle = node.first_triangle;
      left.triangle_count = static_cast<int>(left_count);
      right.first_triangle = node.first_triangle + left.triangle_count;
      right.triangle_count = node.triangle_count - left.triangle_count;
      left.depth = right.depth = node.depth + 1;
      left.box = fitTriangles(all.subspan(static_cast<std::size_t>(left.first_triangle), static_cast<std::size_t>(left.triangle_count)),
                              options.fit, scratch);
      right.box = fitTriangles(all.subspan(static_cast<std::size_t>(right.first_triangle), static_cast<std::size_t>(right.triangle_count)),
                               options.fit, scratch);
      if (options.stop_when_children_not_smaller &&
          std::max(paddedVolume(left.box, pad), paddedVolume(right.box, pad)) >= node_volume * (1.0 - 1e-3)) {
        continue;
      }
      split = true;
      break;
    }
    if (!split) continue;  // a leaf
    const int left_index = static_cast<int>(nodes_.size());
    nodes_.push_back(left);
    nodes_.push_back(right);
    nodes_[static_cast<std::size_t>(index)].left = left_index;
    nodes_[static_cast<std::size_t>(index)].right = left_index + 1;
    work.push_back({left_index + 1});
    work.push_back({left_index});
  }
}

std::vector<Obb> boxesAtDepth(const ObbTree& tree, int depth) {
  std::vector<Obb> out;
  for (const ObbTree::Node& n : tree.nodes()) {
    const bool take = depth < 0 ? n.isLeaf() : (n.depth == depth || (n.isLeaf() && n.depth < depth));
    if (take) out.push_back(n.box);
  }
  return out;
}

bool overlaps(const Obb& box, const std::array<glm::vec3, 3>& triangle) {
  // The triangle in the box's frame: the box is then [-e, e] on the coordinate axes.
  const glm::vec3& e = box.half_extents;
  glm::vec3 v[3];
  for (int i = 0; i < 3; ++i) {
    const glm::vec3 d = triangle[static_cast<std::size_t>(i)] - box.center;
    v[i] = glm::vec3(glm::dot(d, box.axes[0]), glm::dot(d, box.axes[1]), glm::dot(d, box.axes[2]));
  }
  // The box's face normals.
  for (int k = 0; k < 3; ++k) {
    if (apart(v[0][k], v[1][k], v[2][k], e[k])) return false;
  }
  const glm::vec3 f[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  // The triangle's normal (zero for a degenerate triangle: then it separates nothing).
  {
    const glm::vec3 n = glm::cross(f[0], f[2]);
    const float r = e.x * std::fabs(n.x) + e.y * std::fabs(n.y) + e.z * std::fabs(n.z);
    if (std::fabs(glm::dot(n, v[0])) > r) return false;
  }
  // Box axis k x triangle edge j; with unit axes the cross product has a closed form.
  for (int j = 0; j < 3; ++j) {
    const glm::vec3 a[3] = {glm::vec3(0.0f, -f[j].z, f[j].y), glm::vec3(f[j].z, 0.0f, -f[j].x),
                            glm::vec3(-f[j].y, f[j].x, 0.0f)};
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& axis = a[k];
      const float r = e.x * std::fabs(axis.x) + e.y * std::fabs(axis.y) + e.z * std::fabs(axis.z);
      if (apart(glm::dot(v[0], axis), glm::dot(v[1], axis), glm::dot(v[2], axis), r)) return false;
    }
  }
  return true;
}

bool overlaps(const ObbTree& tree, const Obb& box, const Transform& tree_pose, int depth) {
  // The query box into the mesh's frame once, rather than every node into the world.
  const glm::mat3 to_mesh = glm::mat3_cast(glm::conjugate(tree_pose.rotation));
  Obb local;
  local.center = to_mesh * (box.center - tree_pose.translation);
  local.axes = to_mesh * box.axes;
  local.half_extents = box.half_extents;

  const std::span<const ObbTree::Node> nodes = tree.nodes();
  const std::span<const std::array<glm::vec3, 3>> triangles = tree.triangles();
  // Depth first: at most one sibling waits per level.
  int stack[kObbTreeMaxDepth + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const ObbTree::Node& n = nodes[static_cast<std::size_t>(stack[--top])];
    if (!overlaps(n.box, local)) continue;
    if (depth >= 0 && (n.depth >= depth || n.isLeaf())) return true;
    if (n.isLeaf()) {
      for (int t = n.first_triangle, end = n.first_triangle + n.triangle_count; t < end; ++t) {
        if (overlaps(local, triangles[static_cast<std::size_t>(t)])) return true;
      }
      continue;
    }
    stack[top++] = n.right;
    stack[top++] = n.left;
  }
  return false;
}

}  // namespace kine
