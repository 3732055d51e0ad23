// Motion clips. Per frame: every joint's local rotation and, for the joints whose source moves
// them (a BVH joint with position channels, a glTF node with a translation channel, a baked
// root), a local translation track; plus scene tracks (one angle per hinge, e.g. the door, and
// one world translation per mover, e.g. a carried cup).
// The root is not special in storage: a joint without a translation track sits at its rest
// offset. A RawClip is the editable description; buildClip validates it once against the
// skeleton and returns an immutable MotionClip that samplers, writers and retargeting trust.
// Frame f is at time f * frameTime(); sampling between frames interpolates (translations
// linearly, rotations by slerp).
#pragma once

#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "kine/fk.h"
#include "kine/skeleton.h"

namespace kine {

struct RawClip {
  float frame_time = 1.0f / 30.0f;  // seconds, > 0
  int frames = 0;
  int joint_count = 0;
  int hinge_count = 0;
  std::vector<glm::quat> rotations;   // frame-major: frame * joint_count + joint
  int track_count = 0;                // translation tracks
  std::vector<int> track_of_joint;    // per joint: its translation track, or -1 (rest offset)
  std::vector<glm::vec3> translations;  // frame-major: frame * track_count + track; local, metres
  std::vector<float> hinge_angles;    // frame-major: frame * hinge_count + hinge, radians
  int mover_count = 0;                // scene movers (a carried cup)
  std::vector<glm::vec3> mover_offsets;  // frame-major: frame * mover_count + mover; world, metres

  bool hasTranslation(int joint) const { return track_of_joint[joint] >= 0; }
  glm::quat& rotation(int frame, int joint) { return rotations[static_cast<std::size_t>(frame) * joint_count + joint]; }
  const glm::quat& rotation(int frame, int joint) const {
    return rotations[static_cast<std::size_t>(frame) * joint_count + joint];
  }
  // The joint's translation at a frame; the joint must have a track (addTranslationTrack).
  glm::vec3& translation(int frame, int joint) {
    return translations[static_cast<std::size_t>(frame) * track_count + track_of_joint[joint]];
  }
  const glm::vec3& translation(int frame, int joint) const {
    return translations[static_cast<std::size_t>(frame) * track_count + track_of_joint[joint]];
  }
  float& hinge(int frame, int h) { return hinge_angles[static_cast<std::size_t>(frame) * hinge_count + h]; }
  float hinge(int frame, int h) const { return hinge_angles[static_cast<std::size_t>(frame) * hinge_count + h]; }
  glm::vec3& mover(int frame, int m) { return mover_offsets[static_cast<std::size_t>(frame) * mover_count + m]; }
  const glm::vec3& mover(int frame, int m) const { return mover_offsets[static_cast<std::size_t>(frame) * mover_count + m]; }
  // Gives `joint` a translation track filled with `fill` at every frame (no-op if it has one).
  void addTranslationTrack(int joint, const glm::vec3& fill);
};

// `frames` frames of the skeleton's rest pose, with a translation track on the root (at its
// rest offset), as a baked or retargeted motion needs.
RawClip makeRestClip(const Skeleton& skeleton, int frames, float frame_time, int hinges = 0, int movers = 0);

class MotionClip {
 public:
  MotionClip() = default;  // no frames; only buildClip makes a usable clip

  int frameCount() const { return raw_.frames; }
  int jointCount() const { return raw_.joint_count; }
  int hingeCount() const { return raw_.hinge_count; }
  float frameTime() const { return raw_.frame_time; }
  float duration() const { return raw_.frames > 0 ? static_cast<float>(raw_.frames - 1) * raw_.frame_time : 0.0f; }
  const glm::quat& rotation(int frame, int joint) const { return raw_.rotation(frame, joint); }
  bool hasTranslation(int joint) const { return raw_.hasTranslation(joint); }
  // The joint's local translation at a frame: its track, or its rest offset.
  const glm::vec3& translation(int frame, int joint) const {
    return raw_.hasTranslation(joint) ? raw_.translation(frame, joint) : rest_offsets_[joint];
  }
  float hinge(int frame, int h) const { return raw_.hinge(frame, h); }
  int moverCount() const { return raw_.mover_count; }
  const glm::vec3& mover(int frame, int m) const { return raw_.mover(frame, m); }
  // The editable description this clip was built from (copy it to make a changed clip).
  const RawClip& raw() const { return raw_; }

 private:
  friend MotionClip buildClip(const Skeleton& skeleton, RawClip raw);
  RawClip raw_;
  std::vector<glm::vec3> rest_offsets_;
};

// Validates and freezes a raw clip. Throws std::invalid_argument naming what is wrong: a frame
// time that is not a normal positive number; sizes that do not fit the skeleton (joints,
// frames, tracks, hinges); a track index out of range or shared; a value that is not finite;
// a rotation that is not a unit quaternion within 1e-3 (rotations are normalised).
MotionClip buildClip(const Skeleton& skeleton, RawClip raw);

// Copies frame `frame` into the pose and runs FK.
void poseAtFrame(const Skeleton& skeleton, const MotionClip& clip, int frame, Pose& pose);
// The pose at any time in [0, duration], interpolated between the neighbouring frames.
void sampleClip(const Skeleton& skeleton, const MotionClip& clip, float time, Pose& pose);
// World position of every joint at every frame: frame-major, frame * joints + joint.
std::vector<glm::vec3> worldPositions(const Skeleton& skeleton, const MotionClip& clip);

}  // namespace kine
