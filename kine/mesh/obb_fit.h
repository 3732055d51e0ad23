// Meshes become collision boxes: a triangle mesh type shared by kine and the mesh readers,
// its connected parts, a tight oriented box around a point set, and its convex hull volume.
// Pure geometry (no files): formats/mesh_read.h fills a TriangleMesh from OBJ/OFF/PLY/STL.
// Units are the mesh's own (metres in a scene); every box is in the points' frame.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "kine/obb.h"

namespace kine {

// An indexed triangle soup: each triangle holds three indices into `vertices`.
struct TriangleMesh {
  std::vector<glm::vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Throws std::invalid_argument when a triangle's index is outside [0, vertices.size()) or a
// coordinate is not finite, naming the triangle or vertex.
void validateMesh(const TriangleMesh& mesh);

// The mesh's parts that are connected through shared vertices, each with only its own
// vertices (renumbered, first use first) and triangles (in input order). Vertices closer than
// `weld_tolerance` (metres, >= 0; default 1e-6 of the mesh's bounding-box diagonal when
// negative) are first merged into one, because OBJ and STL files repeat a corner once per
// face. Parts come in the order of their first triangle; vertices no triangle uses are
// dropped. Throws what validateMesh throws.
std::vector<TriangleMesh> connectedParts(const TriangleMesh& mesh, float weld_tolerance = -1.0f);

// The volume of the convex hull of the points (Qhull, reentrant qhull_r), 0 for fewer than
// four points or flat (coplanar, collinear) input. Throws std::invalid_argument on a
// non-finite coordinate.
double convexHullVolume(std::span<const glm::vec3> points);

struct ObbFitOptions {
  // How many of the hull's largest faces are tried as a box face (the box flush with the
  // face, the least-area rectangle in its plane). 0 tries none: the hull-PCA box, refined.
  int max_face_candidates = 64;  // >= 0
  // Rounds of small rotations (about each box axis, both ways, the step halving each round
  // from 8 degrees) that are kept when they lower the volume. 0 turns refinement off.
  int refine_rounds = 10;  // >= 0
};

// A tight box containing every point. The method:
//  1. the convex hull (Qhull); axes from the area-weighted covariance of its triangulated
//     surface (Gottschalk, Lin, Manocha, OBBTree, 1996): unlike the points' covariance this
//     does not lean toward where vertices are dense;
//  2. candidates flush with each of the hull's largest faces: the face normal is one axis,
//     the other two are those of the least-area rectangle around the hull's projection on the
//     face's plane (an exact rotating-calipers search over the projected 2D hull's edges);
//  3. the least-volume candidate, then refined by small rotations while the volume drops.
// Flat input (a single triangle, a planar patch) gets the plane's normal as its third axis
// and the least-area rectangle in the plane; collinear input a box along its line.
// The extents are measured over all points in double and padded by about 1e-6 of the
// coordinates' magnitude, so that contains(box, p) holds in float for every input point.
// The axes are orthonormal and right-handed. Throws std::invalid_argument on empty input, a
// non-finite coordinate or invalid options.
Obb fitTightObb(std::span<const glm::vec3> points, const ObbFitOptions& options = {});

// Volume of the box (8 hx hy hz).
double volume(const Obb& box);

// box volume / convex hull volume of the points: 1 for a box that is the hull, larger when
// looser. +infinity when the hull is flat but the box is not; 1 when both are flat.
double tightness(const Obb& box, std::span<const glm::vec3> points);

}  // namespace kine
