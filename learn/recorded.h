// A learned action as the poses it passes through: what action.json records and what the bake
// works from. Plain values: the task's action indices, and at the start and after each action
// the root, the angles of the joints the task moves and whether its event has happened (grab:
// where the object is). recordSolution() takes them from a task's solution; verifyRecorded()
// rebuilds nothing but re-simulates the actions on the task and compares every recorded value
// (what `kine inspect --verify` runs). Baking (learn/bake.h) reads only these poses, so an
// action file's poses, edited or not, are what gets exported.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "learn/task.h"
#include "learn/trainer.h"

namespace kine::learn {

// One joint's degrees of freedom, in the skeleton's DOF order (radians).
struct JointAngles {
  int joint = -1;
  int count = 0;
  float radians[3] = {0.0f, 0.0f, 0.0f};
};

struct RecordedPose {
  glm::vec3 root{0.0f};
  std::vector<JointAngles> joints;  // the same joints, in the same order, at every pose
  bool event = false;               // the task's event has happened (the door open, the object held)
  bool held = false;                // a pulled door (swinging toward the character) is unlatched and
                                    // held, the door following the hand; event is then true too
  bool has_object = false;          // grab: where the object's centre is
  glm::vec3 object{0.0f};
};

// The event's stage a recorded pose says.
EventStage eventStage(const RecordedPose& pose);

struct RecordedAction {
  std::vector<JointAngles> fixed;   // joints held for the whole action (the hanging arm)
  std::vector<int> actions;         // the task's action indices
  std::vector<RecordedPose> poses;  // actions.size() + 1, the start first
  bool reaches_goal = false;
};

// The poses of `solution` on `task`: the acting arm's upper arm, forearm and hand, the root,
// the event, and (grab) the object; fixed: the other arm as poseFor hangs it.
RecordedAction recordSolution(const Task& task, const Solution& solution);

// Throws std::invalid_argument when `recorded` cannot be baked on `task`: not one more pose
// than actions, an action index out of range, or poses whose joints differ.
void checkShape(const Task& task, const RecordedAction& recorded);

// The recorded actions replayed on the task from its start with fresh data: the states and
// event flags as far as they go. `failed`: the first action that is not a legal move (a
// forbidden state, a collision, leaving the route) or that reaches the goal with more actions
// after it (`goal_before_end`), -1 when every action plays; the solution then ends before it.
struct Replay {
  Solution solution;
  int failed = -1;
  bool goal_before_end = false;
};
Replay replayActions(const Task& task, const std::vector<int>& actions);

struct Verification {
  bool ok = false;
  int step = 0;      // the first pose that differs or the action that fails: 0 the start, k after action k
  std::string why;   // "Bip01 R Forearm flexion is 40 degrees, the task simulates 0"
  Solution solution; // the re-simulated states, as far as they went
};
// Re-simulates the recorded actions from the task's start with fresh data and compares each
// recorded pose (joint angles within `degrees`, root and object within `metres`, the event
// exactly), and checks that no action is illegal and that the goal is reached exactly at the end
// when the recording says so.
Verification verifyRecorded(const Task& task, const RecordedAction& recorded, double degrees = 1e-3, double metres = 1e-4);

}  // namespace kine::learn
