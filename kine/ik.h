// Two-bone inverse kinematics for arms and legs: place the end joint (wrist, ankle) on a
// target with the middle joint (elbow, knee) swivelled toward a pole direction, without
// leaving the joint limits. Analytic first; if the analytic pose breaks a limit, a bounded
// damped least-squares search (Eigen) finds the closest pose that keeps them.
#pragma once

#include <glm/vec3.hpp>

#include "kine/fk.h"
#include "kine/side.h"
#include "kine/skeleton.h"

namespace kine {

// upper (shoulder, hip) > middle (elbow, knee) > end (wrist, ankle), each the child of the
// one before. The middle joint must have exactly one DOF (a hinge); the upper joint one to
// three mutually perpendicular DOFs.
struct TwoBoneChain {
  int upper = -1;
  int middle = -1;
  int end = -1;
};

// Checks the chain's structure as described above; throws std::invalid_argument otherwise.
void validateChain(const Skeleton& skeleton, const TwoBoneChain& chain);

struct IkOptions {
  float tolerance = 1e-5f;   // metres; at or below this residual the target counts as reached
  int max_iterations = 64;   // of the bounded least-squares fallback
};

struct IkResult {
  bool reached = false;      // the end joint is within `tolerance` of the target
  float residual = 0.0f;     // distance from the end joint to the target, metres
  float upper_radians[3] = {0.0f, 0.0f, 0.0f};  // the upper joint's DOF angles that were set
  float middle_radians = 0.0f;                  // the hinge angle that was set
};

// Sets the local rotations of chain.upper and chain.middle in `pose` so that the end joint's
// world position is as close to `target` (world, metres) as the limits allow, with the middle
// joint bent toward `pole` (a world direction; only its part perpendicular to the
// upper-to-target line matters). Runs FK on `pose` before and after; pose.world is up to date
// on return. Every DOF of the two joints stays within its limits. No allocation.
IkResult solveTwoBoneIk(const Skeleton& skeleton, Pose& pose, const TwoBoneChain& chain,
                        const glm::vec3& target, const glm::vec3& pole, const IkOptions& options = {});

// Two-bone IK for skeletons without joint limits (rigs read from files): bends the chain in
// its current plane (or toward `pole` when straight) to put the end joint on `target`, as
// close as the bone lengths allow. Runs FK before and after; returns the residual distance.
float solveTwoBoneIkUnconstrained(const Skeleton& skeleton, Pose& pose, const TwoBoneChain& chain, const glm::vec3& target,
                                  const glm::vec3& pole);

// The DOF angles of `joint` whose rotation (with the rest rotation) is closest to the pose's
// local rotation: exact for joints whose DOFs are three perpendicular axes, a best effort for
// fewer. Of the two Euler branches, the one inside the limits (or nearest them) wins.
// Writes dofs(joint).size() angles to `radians`.
void jointAngles(const Skeleton& skeleton, const Pose& pose, int joint, float* radians);

}  // namespace kine
