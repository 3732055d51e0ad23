// Oriented bounding boxes: the separating-axis overlap test (Gottschalk's 15 axes) that all
// of kine's collision queries stand on, and a covariance fit of a box to a point set.
// Frames: every box lives in one common frame (world, or a bone's frame); metres.
#pragma once

#include <span>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace kine {

// A box centred at `center`; the columns of `axes` are its unit axes (orthonormal,
// right-handed) and `half_extents` its half sizes along them (each >= 0).
struct Obb {
  glm::vec3 center{0.0f};
  glm::mat3 axes{1.0f};
  glm::vec3 half_extents{0.0f};
};

// True when the two closed boxes share at least one point: touching faces, edges or
// corners count as overlap. Tests the 15 candidate separating axes (3 face normals of
// each box, 9 edge-edge cross products) and exits at the first that separates.
// Near-parallel edges give near-zero cross products; a small absolute epsilon added to
// the rotation terms keeps them from reporting a false separation (the result errs toward
// overlap by at most about 1e-6 of the box sizes). Pure: no allocation, no throw.
bool overlaps(const Obb& a, const Obb& b);

// The box's eight corners, in the order (-,-,-), (+,-,-), (-,+,-), (+,+,-), (-,-,+), ...
// with bit 0 for axis 0, bit 1 for axis 1, bit 2 for axis 2.
void corners(const Obb& box, glm::vec3 (&out)[8]);

// Whether a point lies in the closed box, up to `tolerance` metres outside.
bool contains(const Obb& box, const glm::vec3& point, float tolerance = 0.0f);

// A box containing every point, with axes along the principal directions of the points'
// covariance (Eigen's SelfAdjointEigenSolver), extents from the points' projections.
// Degenerate input stays sane: flat input gives one extent that is zero up to rounding,
// collinear input two,
// a single point (or all equal points) a zero-size box at that point with identity axes.
// Throws std::invalid_argument on an empty span or a non-finite coordinate.
Obb fitObb(std::span<const glm::vec3> points);

}  // namespace kine
