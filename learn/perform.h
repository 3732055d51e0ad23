// How a transition between two states is performed: the in-between frames the bake plays and
// the learner checks, from one code path. An arm move mixes the joint angles of its two ends; a
// walking step is a procedural step cycle (the hips sinking mid-step, the lead foot swinging
// while the other stands, then the other, both planted by two-bone leg IK and kept flat).
//
// sweptClear() is the check that makes a transition collision-free for every frame between
// its ends, at any frame rate: conservative advancement. A frame at t clear of the scene with
// the body boxes grown by r is clear for every t' whose frame is within r of it (no point of a
// box moves farther), so with a bound on how fast any box point moves per unit t, one frame
// clears an interval; a frame that is not clear splits its interval in two.
#pragma once

#include <initializer_list>

#include <glm/vec3.hpp>

#include "kine/fk.h"
#include "kine/ik.h"
#include "kine/skeleton.h"
#include "learn/state_space.h"

namespace kine::learn {

// smoothstep: zero velocity at both ends. The bake's easing of every transition.
inline float ease(float u) { return u * u * (3.0f - 2.0f * u); }
// The largest slope of ease(): 1.5, at u = 0.5.
inline constexpr float kEaseMaxSlope = 1.5f;

// How high the swing foot lifts in the baked walk (BakeOptions::step_height_m's default).
inline constexpr float kStepHeightM = 0.05f;

// The bake's default timing (BakeOptions' defaults). The learner checks a pulled door's held
// moves and its letting go at the frames the bake plays with this timing (the hand holding the
// knob by IK and the door following it take no bound on how fast they move).
inline constexpr float kBakeFps = 30.0f;
inline constexpr float kJointStepSeconds = 0.25f;  // one joint step (20 degrees)
inline constexpr float kPalmStepSeconds = 0.1f;    // one palm step (5 cm)
inline constexpr float kWalkStepSeconds = 0.5f;    // one walking step (35 cm), both feet
inline constexpr float kDoorSwingSeconds = 0.8f;   // the door swinging open
// The frames of `seconds` at `fps`: at least one.
int framesFor(float seconds, float fps);
// The frames the bake gives one action on a dimension of `kind` (the arm's joints, the palm grid
// or the walk) whose step is `step` (degrees, metres).
int moveFrames(DimensionKind kind, double step, float fps, float joint_step_seconds, float palm_step_seconds, float walk_step_seconds);
// A pulled door let go of: the frames of the hand dropping from the knob (and of the arm
// taking the state's pose again after the door has swung).
int letGoFrames(float fps, float joint_step_seconds);

// One frame of a walking step of `d` metres along +Z from the root at `r0` with the feet
// planted at `feet_start`: at u in [0, 1], the root (the hips sink by `pelvis_drop` mid-step)
// and both feet's ankle targets; the `lead` foot swings over the first half, the other over
// the second. Pulling a door (held, stepping back), the feet step over the first 80% and the
// body follows from 15% on.
struct StepFrame {
  glm::vec3 root{0.0f};
  glm::vec3 feet[2] = {glm::vec3(0.0f), glm::vec3(0.0f)};
  int stance = 0;  // the foot that stands
};
StepFrame stepFrame(const glm::vec3& r0, float d, const glm::vec3 (&feet_start)[2], int lead, float u, float pelvis_drop,
                    float step_height, bool pulling = false);

// Plants the legs of `pose` (FK up to date) on the two ankle targets (left, right) by two-bone IK, each foot kept
// flat (its world rotation the rest's); FK is up to date after. No allocation.
void placeFeet(const Skeleton& skeleton, Pose& pose, const TwoBoneChain (&legs)[2], const glm::vec3* targets);

// Conservative advancement over t in [0, 1]. `clear_over(a, b)` says, conservatively, whether
// every frame of [a, b] is clear (one frame checked with the body boxes grown by how far their
// points can move within the interval); `clear_at(t)` checks the frame at t exactly. An
// interval not cleared is split at its middle, whose frame must be clear, down to `min_width`;
// the starting intervals partition [0, 1] (`cuts`: the inner cut points, ascending). Returns
// false at a frame that is not clear, or where the body comes within the intervals' growth of
// a contact at `min_width`. No allocation.
template <class ClearOver, class ClearAt>
bool sweptClear(ClearOver&& clear_over, ClearAt&& clear_at, float min_width, std::initializer_list<float> cuts = {}) {
  struct Interval {
    float a, b;
  };
  Interval stack[96];
  int top = 0;
  float a = 0.0f;
  for (float c : cuts) stack[top++] = {a, c}, a = c;
  stack[top++] = {a, 1.0f};
  while (top > 0) {
    const Interval i = stack[--top];
    if (clear_over(i.a, i.b)) continue;
    if (i.b - i.a <= min_width || top + 2 > 96) return false;
    const float mid = 0.5f * (i.a + i.b);
    if (!clear_at(mid)) return false;
    stack[top++] = {i.a, mid};
    stack[top++] = {mid, i.b};
  }
  return true;
}

// The same with one speed per body box: `clear_at(t, h)` places the frame at t and checks it
// with every body box grown by h times its speed (how far any of its points moves per unit of
// t, a bound), covering [t - h, t + h]; `speed` is the largest of those speeds; `tolerance` the
// nearest approach, in metres, taken for a contact.
template <class ClearAt>
bool sweptClear(ClearAt&& clear_at, float speed, float tolerance = 0.002f) {
  return sweptClear([&](float a, float b) { return clear_at(0.5f * (a + b), 0.5f * (b - a)); },
                    [&](float t) { return clear_at(t, 0.0f); }, speed > 0.0f ? 2.0f * tolerance / speed : 1.0f);
}

}  // namespace kine::learn
