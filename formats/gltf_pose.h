// A glTF/GLB's meshes as world triangles at any time of one of its animations, as three.js
// draws them: for `kine render`'s filmstrips. The file is read and checked once (every index,
// count and value, as readGltf checks them; a cap of kMaxPosedTriangles) and its per-vertex
// data kept; trianglesAt then poses the node tree at a time and skins or places every mesh,
// allocating nothing beyond the output's growth.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "formats/input_error.h"

namespace kine::formats {

inline constexpr std::size_t kMaxPosedTriangles = 20'000'000;  // over every mesh instance

struct PosedTriangle {
  glm::vec3 p[3];      // world positions in the file's units and axes (glTF: metres, +Y up), counter-clockwise front face
  glm::vec3 colour;    // linear RGB 0..1: baseColorFactor x COLOR_0 x the base colour texture sampled at the triangle's centroid UV
  int node = -1;       // the node whose mesh it is
};

struct GltfPoseOptions {
  int animation = 0;             // which animation
  std::string animation_name;    // non-empty: by name (a name the file lacks is an InputError listing those it has)
};

// Semantics: the node hierarchy at time t (matrix or TRS; channels replace T, R or S; LINEAR
// with slerp for rotations, STEP and CUBICSPLINE; t clamped to each channel's keys). Every
// node of the default scene (scene 0 if none; every root node if the file has no scenes) and
// its descendants. Meshes without a skin are placed by their node's world matrix; skinned
// ones by the spec's skinning, sum_i w_i * jointWorld_i * inverseBind_i * v (JOINTS_0 and
// WEIGHTS_0, weights renormalised; the mesh node's own transform ignored). Morph targets are
// ignored. TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives, indexed or not; points,
// lines and primitives without POSITION are skipped. A node whose world matrix mirrors
// (negative determinant) has its triangles' winding turned back to counter-clockwise.
// Textures: embedded PNG or JPEG (data URIs and buffer views; external image files are not
// read), sampled nearest at the centroid UV (TEXCOORD_n as the texture info says, wrapping
// repeat), sRGB texels made linear; an image that does not decode counts as white.
class GltfScenePose {
 public:
  explicit GltfScenePose(const std::string& path, const GltfPoseOptions& options = {});  // throws InputError "file: expected X, found Y"
  ~GltfScenePose();
  GltfScenePose(GltfScenePose&&) noexcept;
  GltfScenePose& operator=(GltfScenePose&&) noexcept;

  double startTime() const;   // first key time of the animation, 0 without one
  double duration() const;    // last key minus first, 0 without animation
  const std::string& nodeName(int node) const;  // empty for an index out of range
  std::size_t triangleCount() const;
  // Replaces `out` (reusing its capacity) with every triangle of the default scene (scene 0 if none) at time t.
  // Uses working space inside the object: not to be called on one object from two threads at once.
  void trianglesAt(double t, std::vector<PosedTriangle>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kine::formats
