#include "learn/body_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "kine/biped.h"
#include "kine/fk.h"
#include "kine/ik.h"
#include "kine/rig/biped_names.h"
#include "learn/door_task.h"
#include "learn/trainer.h"

namespace kine::learn {

namespace {
template <typename... Args>
std::string format(const char* pattern, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, pattern, args...);
  return buf;
}

// Whether a door task with these options in this scene is solvable by `control`; false also
// for a scene the body cannot start in (the start inside the door, a route too long). The
// states alone are searched first: a way through them is needed for one whose every frame is
// clear too (the moves are a subset), and that search takes a fraction of the time.
bool solvable(const Skeleton& skeleton, TaskOptions options, const DoorSceneOptions& scene, Control control) {
  options.control = control;
  options.both_arms = false;
  try {
    if (options.check_frames) {
      TaskOptions states = options;
      states.check_frames = false;
      if (searchShortest(DoorTask(skeleton, states, scene)).result != SearchResult::kFound) return false;
    }
    const DoorTask task(skeleton, options, scene);
    return searchShortest(task).result == SearchResult::kFound;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

bool builds(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene) {
  try {
    const DoorTask task(skeleton, options, scene);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}
}  // namespace

float BodyReach::forwardReachAt(float height) const {
  const float drop = shoulder_height_m - height;
  return std::sqrt(std::max(0.0f, arm_m * arm_m - drop * drop));
}

BodyReach measureReach(const Skeleton& skeleton, Side side, const std::string& rootName) {
  const TwoBoneChain arm = armChain(skeleton, side, rootName);
  const TwoBoneChain leg = legChain(skeleton, side, rootName);
  const Pose rest(skeleton);
  const auto along = [&](const TwoBoneChain& c) {
    const glm::vec3 a = rest.world[c.upper].translation, b = rest.world[c.middle].translation, e = rest.world[c.end].translation;
    return glm::length(b - a) + glm::length(e - b);
  };
  BodyReach r;
  r.leg_m = along(leg);
  r.arm_m = along(arm);
  r.shoulder_height_m = rest.world[arm.upper].translation.y;
  return r;
}

BodyReach referenceReach(Side side) { return measureReach(makeBiped(BipedOptions{}), side); }

BodyGrid followBody(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene, const GridGiven& given) {
  BodyGrid g;
  g.task = options;
  g.scene = scene;
  if (options.kind != TaskKind::kDoor) return g;
  g.body = measureReach(skeleton, options.arm, options.root_name);
  g.reference = referenceReach(options.arm);
  const BodyReach& b = g.body;
  const BodyReach& ref = g.reference;
  // Ratios of lengths measured the same way: exactly 1 for the 1.75 m Biped.
  // Rounded to what action.json records (4 decimals of a degree, of a centimetre), so that a
  // file read back builds this grid.
  const auto rounded = [](float v, double unit) { return static_cast<float>(std::round(static_cast<double>(v) / unit) * unit); };
  if (!given.step_degrees) g.task.step_degrees = rounded(options.step_degrees * (ref.arm_m / b.arm_m), 1e-4);
  // The palm keeps its step, the grasp margin's resolution; the grid's span follows the arm.
  if (!given.palm_grid) {
    g.task.palm_grid = std::clamp(static_cast<int>(std::lround(static_cast<float>(options.palm_grid) * (b.arm_m / ref.arm_m))), 4, 64);
  }
  if (!given.walk_step) g.task.walk_step_m = rounded(options.walk_step_m * (b.leg_m / ref.leg_m), 1e-6);
  const float forward = b.forwardReachAt(scene.knob_height), refForward = ref.forwardReachAt(scene.knob_height);
  g.reach_wall_m = scene.wall_distance;
  // The 1.75 m Biped's start is the scene's, solvable or not: the paper's grid.
  const bool reference = b.arm_m == ref.arm_m && b.leg_m == ref.leg_m && b.shoulder_height_m == ref.shoulder_height_m;
  if (!given.wall_distance && !reference) {
    g.reach_wall_m = rounded(std::max(0.05f, scene.wall_distance + (forward - refForward)), 1e-4);
    g.scene.wall_distance = g.reach_wall_m;
    // Nearest first, 1 cm at a time; both fk and ik, else the task's own control (fk6: fk's
    // states). Each search is made once: -1 not yet, 0 unsolvable, 1 solvable.
    const int steps = static_cast<int>(std::lround(kStartSearchM / 0.01f));
    std::vector<signed char> fk(2 * steps + 1, -1), ik(2 * steps + 1, -1);
    DoorSceneOptions at = scene;
    const auto known = [&](std::vector<signed char>& memo, int k, float distance, Control control) {
      if (memo[k] < 0) {
        at.wall_distance = distance;
        memo[k] = solvable(skeleton, g.task, at, control) ? 1 : 0;
      }
      return memo[k] == 1;
    };
    const auto tryAt = [&](int k, float distance, bool every) {
      if (every) return known(fk, k, distance, Control::kFk) && known(ik, k, distance, Control::kIk);
      return options.control == Control::kIk ? known(ik, k, distance, Control::kIk) : known(fk, k, distance, Control::kFk);
    };
    std::optional<float> found;
    for (bool every : {true, false}) {
      g.every_control = every;
      for (int k = 0; k <= 2 * steps && !found; ++k) {
        const int offset = (k + 1) / 2 * (k % 2 ? 1 : -1);
        const float distance = rounded(g.reach_wall_m + 0.01f * static_cast<float>(offset), 1e-4);
        if (distance < 0.05f) continue;
        if (tryAt(k, k == 0 ? g.reach_wall_m : distance, every)) found = k == 0 ? g.reach_wall_m : distance;
      }
      if (found) break;
    }
    if (!found) g.every_control = false;
    if (found) {
      g.moved = *found != g.reach_wall_m;
      g.scene.wall_distance = *found;
    } else if (!builds(skeleton, g.task, g.scene)) {
      g.scene.wall_distance = scene.wall_distance;  // nothing reaches: the scene's own start, for the reason to name
    }
  }

  const bool paper = g.task.step_degrees == options.step_degrees && g.task.walk_step_m == options.walk_step_m &&
                     g.task.palm_grid == options.palm_grid && g.scene.wall_distance == scene.wall_distance;
  if (paper) return g;
  // Said for the control that uses it (action.json records every value).
  const bool ik = options.control == Control::kIk;
  if (g.task.step_degrees != options.step_degrees && !ik) {
    g.scaled.push_back(format("joint step %.1f degrees (%g for the 1.75 m Biped): arm %.2f m, shoulder to wrist (%.2f m there)",
                              g.task.step_degrees, options.step_degrees, b.arm_m, ref.arm_m));
  }
  if (g.task.walk_step_m != options.walk_step_m) {
    g.scaled.push_back(format("walk step %.1f cm (%g cm for the 1.75 m Biped): leg %.2f m, hip to ankle (%.2f m there)",
                              g.task.walk_step_m * 100.0f, options.walk_step_m * 100.0f, b.leg_m, ref.leg_m));
  }
  if (g.task.palm_grid != options.palm_grid && ik) {
    g.scaled.push_back(format("palm grid %d values a side, %g cm apart (%d for the 1.75 m Biped): arm %.2f m (%.2f m there)", g.task.palm_grid,
                              g.task.palm_step_m * 100.0f, options.palm_grid, b.arm_m, ref.arm_m));
  }
  if (g.scene.wall_distance != scene.wall_distance || g.moved) {
    std::string line = format("start %.2f m from the wall (%.2f m for the 1.75 m Biped): the wrist reaches %.2f m ahead of the shoulder "
                              "at the knob's height, %.2f m (%.2f m there)",
                              g.reach_wall_m, scene.wall_distance, forward, scene.knob_height, refForward);
    if (g.moved) line += format(", moved to %.2f m, the nearest from which the grid reaches the knob and the way through", g.scene.wall_distance);
    g.scaled.push_back(line);
  }
  return g;
}

std::string reachReason(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene, const glm::vec3& knob) {
  const BodyReach b = measureReach(skeleton, options.arm, options.root_name);
  const TwoBoneChain arm = armChain(skeleton, options.arm, options.root_name);
  const Pose rest(skeleton);
  const glm::vec3 shoulder = rest.world[arm.upper].translation;
  const glm::vec3 d = knob - shoulder;
  const float ahead = std::sqrt(d.x * d.x + d.z * d.z);
  std::string out = format("this body's arm reaches %.2f m from the shoulder to the wrist, the shoulder %.2f m high; the knob is %.2f m high "
                           "(%.2f m %s the shoulder) and %.2f m from it across the floor at the start",
                           b.arm_m, b.shoulder_height_m, knob.y, std::fabs(d.y), d.y < 0.0f ? "below" : "above", ahead);
  const float drop = std::fabs(d.y);
  if (drop >= b.arm_m) {
    out += format(": the wrist cannot come down (or up) to the knob's height, %.2f m beyond the arm", drop - b.arm_m);
  } else {
    out += format(": at the knob's height the wrist reaches %.2f m ahead of the shoulder", b.forwardReachAt(knob.y));
  }
  if (scene.swing_toward) {
    out += format("; the door swings toward the character: %.2f m wide, it must be held by its knob from where the body is clear of its swing",
                  scene.door_width);
  }
  return out;
}

}  // namespace kine::learn
