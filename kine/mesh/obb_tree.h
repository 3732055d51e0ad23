// An OBB tree over one mesh part (Gottschalk, Lin, Manocha, OBBTree, 1996): a hierarchy of
// tight boxes over the part's triangles, so that a concave object (a chair, an L-shaped
// wall) collides as its surface and not as one box around it. The tree is the model: built
// once from a TriangleMesh, immutable, shareable; queries are pure, never allocate or throw.
// Frames: the tree lives in the mesh's frame; a query places it in the world by a rigid pose.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "kine/fk.h"  // kine::Transform
#include "kine/obb.h"
#include "kine/mesh/obb_fit.h"

namespace kine {

struct ObbTreeOptions {
  // A node with at most this many triangles is a leaf. Default 4, range >= 1. A node is split
  // at the mean of its triangles' centroids along its box's longest axis (then the others).
  int leaf_triangles = 4;
  // Keep a split only when both children's boxes are smaller than the node's (by 0.1%, each
  // side padded by 1e-6 of the node's size so that flat parts compare by area); when no axis
  // gives such a split the node is a leaf. Off: every split that divides the triangles is
  // kept. Default on.
  bool stop_when_children_not_smaller = true;
  // How each node's box is fitted (see fitTightObb); the defaults are tight and slower to
  // build, {.max_face_candidates = 0, .refine_rounds = 0} is hull-PCA only, as Gottschalk.
  ObbFitOptions fit{};
};

// The deepest a tree is built (a node at this depth is a leaf whatever its triangle count).
inline constexpr int kObbTreeMaxDepth = 40;

class ObbTree {
 public:
  struct Node {
    Obb box;                // contains every triangle of the node, in the mesh's frame
    int left = -1;          // child node indices, -1 for a leaf (both or neither)
    int right = -1;
    int first_triangle = 0;  // the node's triangles: triangles()[first, first + count)
    int triangle_count = 0;
    int depth = 0;           // the root's is 0
    bool isLeaf() const { return left < 0; }
  };

  // Builds the tree over every triangle of `mesh` (one connected part is the usual input, but
  // any triangle set works). Throws std::invalid_argument on a mesh without triangles, an
  // index out of range, a non-finite coordinate or invalid options.
  explicit ObbTree(const TriangleMesh& mesh, const ObbTreeOptions& options = {});

  // Node 0 is the root; every child comes after its parent.
  std::span<const Node> nodes() const { return nodes_; }
  // The mesh's triangles as corner positions, reordered so that each node's are contiguous.
  std::span<const std::array<glm::vec3, 3>> triangles() const { return triangles_; }
  const Obb& rootBox() const { return nodes_.front().box; }
  int depth() const { return depth_; }  // the deepest node's depth

 private:
  std::vector<Node> nodes_;
  std::vector<std::array<glm::vec3, 3>> triangles_;
  int depth_ = 0;
};

// The boxes that stand for the mesh at `depth` (root 0): the nodes at that depth and the
// leaves above it, which together cover every triangle. depth < 0 gives the leaves. For
// display, and for a coarser collision shape than the exact one.
std::vector<Obb> boxesAtDepth(const ObbTree& tree, int depth = -1);

// Whether the closed box and the closed triangle share a point (touching counts): the
// separating-axis test over 13 axes (the box's 3 face normals, the triangle's normal and the
// 9 cross products of their edges; Akenine-Moller's test). Pure, no allocation.
bool overlaps(const Obb& box, const std::array<glm::vec3, 3>& triangle);

// Whether `box` (world frame) touches the tree's mesh surface placed in the world by the
// rigid `tree_pose` (mesh frame -> world). Descends only into nodes whose box overlaps (kine's
// SAT, which errs toward overlap by about 1e-6 of the box sizes) and tests the leaves'
// triangles exactly, so the answer is the one for the triangles themselves: a box wholly
// inside a closed mesh, touching no triangle, does not overlap it.
// With `depth` >= 0 the boxes at that depth (boxesAtDepth) are taken as solid instead, and
// the triangles are not tested: coarser, never misses a contact the exact answer has.
// Pure: no allocation, no throw.
bool overlaps(const ObbTree& tree, const Obb& box, const Transform& tree_pose = {}, int depth = -1);

}  // namespace kine
