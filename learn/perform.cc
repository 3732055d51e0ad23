#include "learn/perform.h"

#include <algorithm>
#include <cmath>

namespace kine::learn {

namespace {
constexpr float kPi = 3.14159265358979323846f;
}

StepFrame stepFrame(const glm::vec3& r0, float d, const glm::vec3 (&feetStart)[2], int lead, float u, float pelvisDrop, float stepHeight,
                    bool pulling) {
  // Two half steps: the lead foot swings while the other stands, then they swap. Pulling a door
  // back, the feet step back first and the body follows, pulling.
  const float uf = pulling ? std::min(1.0f, u / 0.8f) : u;              // the feet over the first 80%
  const float ur = pulling ? std::max(0.0f, (u - 0.15f) / 0.85f) : u;  // the body from 15% on
  StepFrame f;
  f.root = r0 + glm::vec3(0, 0, d * ease(ur));
  f.root.y -= pelvisDrop * std::sin(kPi * u);
  f.feet[0] = feetStart[0];
  f.feet[1] = feetStart[1];
  const int first = lead, second = 1 - lead;
  const int swing = uf <= 0.5f ? first : second;
  const float h = uf <= 0.5f ? 2.0f * uf : 2.0f * uf - 1.0f;
  f.feet[first] = feetStart[first] + glm::vec3(0, 0, d * ease(uf <= 0.5f ? h : 1.0f));
  if (uf > 0.5f) f.feet[second] = feetStart[second] + glm::vec3(0, 0, d * ease(h));
  f.feet[swing].y += stepHeight * std::sin(kPi * h);
  f.stance = 1 - swing;
  return f;
}

int framesFor(float seconds, float fps) { return std::max(1, static_cast<int>(std::lround(seconds * fps))); }

int moveFrames(DimensionKind kind, double step, float fps, float jointStepSeconds, float palmStepSeconds, float walkStepSeconds) {
  const float seconds = kind == DimensionKind::kWalk   ? walkStepSeconds * static_cast<float>(std::fabs(step) / 0.35)
                        : kind == DimensionKind::kPalm ? palmStepSeconds * static_cast<float>(step / 0.05)
                                                       : jointStepSeconds * static_cast<float>(step / 20.0);
  return framesFor(seconds, fps);
}

int letGoFrames(float fps, float jointStepSeconds) { return framesFor(2.0f * jointStepSeconds, fps); }

void placeFeet(const Skeleton& skel, Pose& pose, const TwoBoneChain (&legs)[2], const glm::vec3* targets) {
  for (int side = 0; side < 2; ++side) {
    solveTwoBoneIk(skel, pose, legs[side], targets[side], glm::vec3(0, 0, 1));
    // Keep the foot flat: its world rotation back to the rest orientation.
    const int parent = skel.parent(legs[side].end);
    pose.local_rotations[legs[side].end] = glm::inverse(pose.world[parent].rotation) * skel.restRotation(legs[side].end);
    forwardKinematics(skel, pose);
  }
}

}  // namespace kine::learn
