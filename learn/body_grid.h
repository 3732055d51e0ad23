// The door task's grid for the body it learns on. The paper's grid (20 degree joint steps, 35 cm
// walking steps, 5 cm palm steps, the start 0.44 m from the wall) is the 1.75 m Biped's; other
// bodies get it in proportion: the walking step from leg length, the joint step and the palm
// grid's span from arm length, the start from the arm's reach at the knob's height. Values the user gave are
// kept as given. Called once where a door task is built from a user's options (kine learn,
// batch, reproduce), so that what action.json records is the grid that was learned on.
#pragma once

#include <string>
#include <vector>

#include "kine/rig/biped_names.h"
#include "kine/scene.h"
#include "kine/side.h"
#include "kine/skeleton.h"
#include "learn/door_scene.h"
#include "learn/task.h"

namespace kine::learn {

// Lengths along the bones of the world rest pose (metres), of the acting arm and one leg.
struct BodyReach {
  float leg_m = 0.0f;              // hip to knee to ankle
  float arm_m = 0.0f;              // shoulder to elbow to wrist
  float shoulder_height_m = 0.0f;  // the acting shoulder above the floor (the root's floor, y = 0)
  // How far ahead of the shoulder the wrist reaches at `height` (metres above the floor): the
  // straight arm's horizontal reach there, 0 when the height is beyond the arm.
  float forwardReachAt(float height) const;
};
// Throws std::invalid_argument (as armChain, legChain) for a skeleton without the Biped's arm
// or leg chain named from `root_name`.
BodyReach measureReach(const Skeleton& skeleton, Side arm, const std::string& root_name = "Bip01");

// The 1.75 m Biped's measures: the body the paper's grid is for.
BodyReach referenceReach(Side arm);

// Which grid values the user set; those are kept.
struct GridGiven {
  bool step_degrees = false;
  bool walk_step = false;
  bool palm_grid = false;
  bool wall_distance = false;
};

struct BodyGrid {
  TaskOptions task;          // step_degrees, walk_step_m, palm_grid for this body
  DoorSceneOptions scene;    // wall_distance for this body
  BodyReach body, reference;
  float reach_wall_m = 0.0f;  // the start distance the reach gives (before any move to a solvable one)
  bool moved = false;         // the start was moved from reach_wall_m to where the grid reaches the knob
  bool every_control = false; // from this start fk and ik both solve (and so fk6); false: only the task's control, or none
  // One line per value that follows the body ("walk step 40.0 cm (35 cm at 1.75 m): leg 0.93 m"),
  // empty when the grid is the paper's.
  std::vector<std::string> scaled;
};

// How far the start may move from the distance the reach gives, looking for one from which
// the grid reaches the knob and the way through (1 cm at a time, nearest first).
inline constexpr float kStartSearchM = 0.15f;

// The grid for `skeleton` on the door task (TaskKind::kDoor; other tasks come back unchanged).
// Each value not given is the option's value times the body's ratio to the 1.75 m Biped:
// step_degrees by reference arm / arm (the hand moves as far per step), palm_grid by arm /
// reference arm, rounded (the grid spans the same share of the arm; palm_step_m stays, the
// grasp margin's resolution), walk_step_m by leg / reference leg. The start distance moves by the difference in forward reach at the knob's
// height (BodyReach::forwardReachAt); when from there no sequence of fk or of ik actions
// reaches the goal (breadth-first search; fk6 holds fk's states), it moves, up to
// kStartSearchM, to the nearest distance from which both do (else the task's own control
// does). For the 1.75 m Biped every ratio is exactly 1 and the difference 0, and the start is
// not moved: the paper's grid.
// Throws std::invalid_argument as the task's constructor for options out of range.
BodyGrid followBody(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene, const GridGiven& given = {});

// Why a body may not reach the knob, in figures: the arm's reach and the shoulder's height, the
// knob's height and distance from the shoulder at the start, and (a door that swings toward the
// character) the swing the body must stand clear of. `knob` is the knob's centre in the
// character's frame (DoorTask::knobPosition()).
std::string reachReason(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene, const glm::vec3& knob);

}  // namespace kine::learn
