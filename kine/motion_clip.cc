#include "kine/motion_clip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kine {

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

void RawClip::addTranslationTrack(int joint, const glm::vec3& fill) {
  if (track_of_joint[joint] >= 0) return;
  std::vector<glm::vec3> widened(static_cast<std::size_t>(frames) * (track_count + 1));
  for (int f = 0; f < frames; ++f) {
    for (int t = 0; t < track_count; ++t) widened[static_cast<std::size_t>(f) * (track_count + 1) + t] = translations[static_cast<std::size_t>(f) * track_count + t];
    widened[static_cast<std::size_t>(f) * (track_count + 1) + track_count] = fill;
  }
  translations = std::move(widened);
  track_of_joint[joint] = track_count++;
}

RawClip makeRestClip(const Skeleton& s, int frames, float frameTime, int hinges, int movers) {
  RawClip c;
  c.frame_time = frameTime;
  c.frames = frames;
  c.joint_count = s.jointCount();
  c.hinge_count = hinges;
  c.rotations.resize(static_cast<std::size_t>(frames) * s.jointCount());
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < s.jointCount(); ++j) c.rotation(f, j) = s.restRotation(j);
  c.track_of_joint.assign(s.jointCount(), -1);
  c.addTranslationTrack(0, s.restOffset(0));
  c.hinge_angles.assign(static_cast<std::size_t>(frames) * hinges, 0.0f);
  c.mover_count = movers;
  c.mover_offsets.assign(static_cast<std::size_t>(frames) * movers, glm::vec3(0.0f));
  return c;
}

MotionClip buildClip(const Skeleton& s, RawClip c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("motion clip: " + what); };
  if (!std::isnormal(c.frame_time) || c.frame_time < 0.0f) fail("expected a frame time > 0, got " + std::to_string(c.frame_time));
  if (c.joint_count != s.jointCount()) fail("expected " + std::to_string(s.jointCount()) + " joints, got " + std::to_string(c.joint_count));
  if (c.frames < 1) fail("expected at least one frame, got " + std::to_string(c.frames));
  if (c.hinge_count < 0) fail("expected a hinge count >= 0, got " + std::to_string(c.hinge_count));
  const std::size_t frames = static_cast<std::size_t>(c.frames);
  if (c.rotations.size() != frames * c.joint_count) fail("expected one rotation per joint in every frame");
  if (c.hinge_angles.size() != frames * c.hinge_count) fail("expected one angle per hinge in every frame");
  if (c.mover_count < 0 || c.mover_offsets.size() != frames * c.mover_count) fail("expected one offset per mover in every frame");
  if (c.track_of_joint.size() != static_cast<std::size_t>(c.joint_count)) fail("expected a track entry for every joint");
  if (c.track_count < 0 || c.translations.size() != frames * c.track_count) fail("expected one translation per track in every frame");
  std::vector<bool> used(c.track_count, false);
  for (int j = 0; j < c.joint_count; ++j) {
    const int t = c.track_of_joint[j];
    if (t < -1 || t >= c.track_count || (t >= 0 && used[t])) {
      fail("joint " + std::to_string(j) + " (" + s.name(j) + "): expected its own translation track or -1, got " + std::to_string(t));
    }
    if (t >= 0) used[t] = true;
  }
  if (std::find(used.begin(), used.end(), false) != used.end()) fail("expected every translation track to belong to a joint");
  for (std::size_t k = 0; k < c.translations.size(); ++k) {
    if (!finite(c.translations[k])) fail("non-finite translation at frame " + std::to_string(k / c.track_count));
  }
  for (std::size_t k = 0; k < c.rotations.size(); ++k) {
    glm::quat& q = c.rotations[k];
    const float n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!std::isfinite(n)) fail("non-finite rotation at frame " + std::to_string(k / c.joint_count));
    if (std::fabs(n - 1.0f) > 1e-3f) {
      fail("expected unit rotations, found one of length " + std::to_string(n) + " at frame " + std::to_string(k / c.joint_count) +
           ", joint " + s.name(static_cast<int>(k % c.joint_count)));
    }
    q = q * (1.0f / n);
  }
  for (float a : c.hinge_angles) {
    if (!std::isfinite(a)) fail("non-finite hinge angle");
  }
  for (const glm::vec3& v : c.mover_offsets) {
    if (!finite(v)) fail("non-finite mover offset");
  }
  MotionClip out;
  out.raw_ = std::move(c);
  out.rest_offsets_.assign(s.restOffsets().begin(), s.restOffsets().end());
  return out;
}

void poseAtFrame(const Skeleton& s, const MotionClip& c, int frame, Pose& pose) {
  for (int j = 0; j < s.jointCount(); ++j) {
    pose.local_rotations[j] = c.rotation(frame, j);
    pose.local_translations[j] = c.translation(frame, j);
  }
  forwardKinematics(s, pose);
}

void sampleClip(const Skeleton& s, const MotionClip& c, float time, Pose& pose) {
  const int last = c.frameCount() - 1;
  const float x = std::clamp(time / c.frameTime(), 0.0f, static_cast<float>(last));
  const int f0 = std::min(static_cast<int>(std::floor(x)), last), f1 = std::min(f0 + 1, last);
  const float u = x - static_cast<float>(f0);
  for (int j = 0; j < s.jointCount(); ++j) {
    pose.local_rotations[j] = glm::slerp(c.rotation(f0, j), c.rotation(f1, j), u);
    pose.local_translations[j] = glm::mix(c.translation(f0, j), c.translation(f1, j), u);
  }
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
