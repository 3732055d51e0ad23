// Rotations about named axes: composing a joint's degrees of freedom into a quaternion and
// taking a rotation apart again into angles about three perpendicular axes (the Euler /
// Tait-Bryan decomposition that IK, BVH channels and joint limits all need).
// Convention: column vectors; R = R(u0, a0) * R(u1, a1) * R(u2, a2) applies u2 first.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace kine {

// Rotation by `radians` about the unit `axis` (right-hand rule).
glm::quat axisAngle(const glm::vec3& axis, float radians);

// The two sets of angles (a0, a1, a2) with R = R(u0,a0) R(u1,a1) R(u2,a2), for mutually
// perpendicular unit axes u0, u1, u2 (any signs and order: XYZ, ZXY, -Y Z X, ...).
// Angles are in (-pi, pi]; `second` is the other branch (a1 -> pi - a1). Stable near gimbal
// lock (|a1| close to pi/2), where only a0 + a2 or a0 - a2 is defined: the pair returned
// still rebuilds R. Computed in double.
struct EulerAngles {
  glm::dvec3 first{0.0};
  glm::dvec3 second{0.0};
};
EulerAngles decomposeRotation(const glm::dmat3& rotation, const glm::dvec3& u0,
                              const glm::dvec3& u1, const glm::dvec3& u2);

// Rebuilds R(u0,a0) R(u1,a1) R(u2,a2) in double.
glm::dmat3 composeRotation(const glm::dvec3& angles, const glm::dvec3& u0, const glm::dvec3& u1,
                           const glm::dvec3& u2);

// The same decomposition for axes in a BVH channel order ("ZXY": R = Rz Rx Ry), in float with a
// series atan2: what a writer needs at every joint of every frame, several times cheaper than
// decomposeRotation and within 1e-6 rad of it (tested). Gimbal lock as there.
struct FastEulerOrder {
  int index[3];  // 0, 1, 2 for X, Y, Z
  float sign[3];
  float det;     // of the permutation: +1 for XYZ, YZX, ZXY
};
// `order`: three of 'X', 'Y', 'Z', each once (the caller checks).
FastEulerOrder fastEulerOrder(const char* order);
// Both branches, as `first` and `second` of EulerAngles, in radians.
void fastEuler(const FastEulerOrder& order, const glm::quat& rotation, float (&first)[3], float (&second)[3]);

// Wraps an angle into (-pi, pi].
double wrapAngle(double radians);

}  // namespace kine
