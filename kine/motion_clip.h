// A baked animation: per frame, the root's position and every joint's local rotation, plus
// scene tracks (one angle per scene hinge, e.g. the door). Frame f is at time f * frame_time.
// Sampling between frames interpolates (positions linearly, rotations by slerp).
#pragma once

#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "kine/fk.h"
#include "kine/skeleton.h"

namespace kine {

struct MotionClip {
  float frame_time = 1.0f / 30.0f;  // seconds, > 0
  int joint_count = 0;
  int hinge_count = 0;
  std::vector<glm::vec3> root_translation;  // one per frame
  std::vector<glm::quat> local_rotations;   // frame-major: frame * joint_count + joint
  std::vector<float> hinge_angles;          // frame-major: frame * hinge_count + hinge, radians

  int frameCount() const { return static_cast<int>(root_translation.size()); }
  float duration() const { return frameCount() > 0 ? static_cast<float>(frameCount() - 1) * frame_time : 0.0f; }
  glm::quat& rotation(int frame, int joint) { return local_rotations[static_cast<std::size_t>(frame) * joint_count + joint]; }
  const glm::quat& rotation(int frame, int joint) const {
    return local_rotations[static_cast<std::size_t>(frame) * joint_count + joint];
  }
  float& hinge(int frame, int h) { return hinge_angles[static_cast<std::size_t>(frame) * hinge_count + h]; }
  float hinge(int frame, int h) const { return hinge_angles[static_cast<std::size_t>(frame) * hinge_count + h]; }
};

// A clip of `frames` frames of the skeleton's rest pose.
MotionClip makeRestClip(const Skeleton& skeleton, int frames, float frame_time, int hinges = 0);

// Throws std::invalid_argument unless the clip's sizes fit the skeleton, frame_time > 0 and
// every value is finite.
void validateClip(const Skeleton& skeleton, const MotionClip& clip);

// Copies frame `frame` into the pose and runs FK.
void poseAtFrame(const Skeleton& skeleton, const MotionClip& clip, int frame, Pose& pose);
// The pose at any time in [0, duration], interpolated between the neighbouring frames.
void sampleClip(const Skeleton& skeleton, const MotionClip& clip, float time, Pose& pose);
// World position of every joint at every frame: frame-major, frame * joints + joint.
std::vector<glm::vec3> worldPositions(const Skeleton& skeleton, const MotionClip& clip);

}  // namespace kine
