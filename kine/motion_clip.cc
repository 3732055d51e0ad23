#include "kine/motion_clip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kine {

MotionClip makeRestClip(const Skeleton& s, int frames, float frameTime, int hinges) {
  MotionClip c;
  c.frame_time = frameTime;
  c.joint_count = s.jointCount();
  c.hinge_count = hinges;
  c.root_translation.assign(frames, s.restOffset(0));
  c.local_rotations.resize(static_cast<std::size_t>(frames) * s.jointCount());
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < s.jointCount(); ++j) c.rotation(f, j) = s.restRotation(j);
  c.hinge_angles.assign(static_cast<std::size_t>(frames) * hinges, 0.0f);
  return c;
}

void validateClip(const Skeleton& s, const MotionClip& c) {
  if (!(c.frame_time > 0.0f) || !std::isfinite(c.frame_time)) {
    throw std::invalid_argument("motion clip: expected a frame time > 0, got " + std::to_string(c.frame_time));
  }
  if (c.joint_count != s.jointCount()) {
    throw std::invalid_argument("motion clip: expected " + std::to_string(s.jointCount()) + " joints, got " +
                                std::to_string(c.joint_count));
  }
  const std::size_t frames = c.root_translation.size();
  if (frames == 0) throw std::invalid_argument("motion clip: expected at least one frame");
  if (c.local_rotations.size() != frames * c.joint_count || c.hinge_angles.size() != frames * c.hinge_count) {
    throw std::invalid_argument("motion clip: expected one rotation per joint and one angle per hinge in every frame");
  }
  for (const glm::vec3& p : c.root_translation) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) throw std::invalid_argument("motion clip: non-finite root position");
  }
  for (const glm::quat& q : c.local_rotations) {
    if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      throw std::invalid_argument("motion clip: non-finite rotation");
    }
  }
}

void poseAtFrame(const Skeleton& s, const MotionClip& c, int frame, Pose& pose) {
  for (int j = 0; j < s.jointCount(); ++j) pose.local_rotations[j] = c.rotation(frame, j);
  pose.root_translation = c.root_translation[frame];
  forwardKinematics(s, pose);
}

void sampleClip(const Skeleton& s, const MotionClip& c, float time, Pose& pose) {
  const int last = c.frameCount() - 1;
  const float x = std::clamp(time / c.frame_time, 0.0f, static_cast<float>(last));
  const int f0 = std::min(static_cast<int>(std::floor(x)), last), f1 = std::min(f0 + 1, last);
  const float u = x - static_cast<float>(f0);
  for (int j = 0; j < s.jointCount(); ++j) pose.local_rotations[j] = glm::slerp(c.rotation(f0, j), c.rotation(f1, j), u);
  pose.root_translation = glm::mix(c.root_translation[f0], c.root_translation[f1], u);
  forwardKinematics(s, pose);
}

std::vector<glm::vec3> worldPositions(const Skeleton& s, const MotionClip& c) {
  std::vector<glm::vec3> out;
  out.reserve(static_cast<std::size_t>(c.frameCount()) * s.jointCount());
  Pose pose(s);
  for (int f = 0; f < c.frameCount(); ++f) {
    poseAtFrame(s, c, f, pose);
    for (int j = 0; j < s.jointCount(); ++j) out.push_back(pose.world[j].translation);
  }
  return out;
}

}  // namespace kine
