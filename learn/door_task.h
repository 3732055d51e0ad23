// The paper's task: open the closed door and walk through it. The task knows states,
// actions and transitions (reset, step -> {next, reward, terminal}); it knows nothing of
// learning. DoorTask is the immutable model (skeleton, scene, state space, action set, IK
// grid); TaskData is one learner's mutable data (door variable, pose, collision state and the
// memo of which states collide).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "kine/collision_world.h"
#include "kine/contact.h"
#include "kine/fk.h"
#include "kine/ik.h"
#include "kine/scene.h"
#include "kine/skeleton.h"
#include "learn/state_space.h"

namespace kine::learn {

// fk: upper arm up/down and forward/backward, forearm, walk (8 actions).
// ik: palm x, y, z on a grid in the body frame (two-bone IK places the arm), walk (8 actions).
// fk6: fk plus upper-arm twist and hand flexion, the rotation about the hand's z (12 actions).
enum class Control { kFk, kIk, kFk6 };
const char* controlName(Control control);
// Throws std::invalid_argument("control: expected fk, ik or fk6, got X").
Control parseControl(std::string_view name);

// external: the door is a variable outside the agent's state, as in the paper (states are
// aliased before and after the door opens; the deterministic update copes because the
// states that matter are visited in one door state only). markov: the door bit is a state
// dimension, doubling the states and making the process Markov.
enum class DoorModel { kExternal, kMarkov };
const char* doorModelName(DoorModel model);
DoorModel parseDoorModel(std::string_view name);

struct DoorTaskOptions {
  Control control = Control::kFk;
  DoorModel door = DoorModel::kExternal;
  Side arm = Side::kRight;            // the knob is on the character's right in the default scene
  std::string root_name = "Bip01";    // prefix of the Biped joint names
  float step_degrees = 20.0f;         // joint step (paper: 20)
  float walk_step_m = 0.35f;          // one walking step (paper: 35 cm)
  float palm_step_m = 0.05f;          // IK palm step (paper: 5 cm)
  int walk_positions = 0;             // route positions; 0 = per control (fk 6, ik 8, fk6 10), and more when
                                      // walk_ahead needs them (the positions behind the start stay)
  int walk_ahead = 0;                 // of them, ahead of the start; 0 = what passing the wall takes, and
                                      // one more, at least 3 (the task resolves it: it needs the body and the room)
  int palm_grid = 16;                 // IK grid values per axis
  float open_degrees = 90.0f;         // how far the door swings once unlatched
  float grasp_margin_m = 0.05f;       // the palm this close to the knob holds it (fingers close the gap)
  float goal_reward = 1.0f;
  float illegal_reward = -1.0f;       // forbidden state, collision, leaving the route
  float step_reward = 0.0f;
};

// What a state looks like to the task, memoised per (state, door).
enum class Outcome : std::uint8_t { kUnknown = 0, kFree, kCollision, kTouch, kGoal, kForbidden };

struct StepResult {
  int next = 0;
  float reward = 0.0f;
  bool terminal = false;
  Outcome outcome = Outcome::kFree;
  bool door_opened = false;  // this step unlatched the door
};

// Which contact rules hold: the door closed (the knob a sensor for the palm, which may rest
// on the panel while it senses the knob), the closed door during a walking step (the knob
// ignored, the palm may rest on the panel), the door swinging after the touch (the palm may
// stay on the knob and the panel) and the door open (everything an obstacle).
enum class DoorPhase { kClosed, kClosedSweep, kSwinging, kOpen };

// Throws std::invalid_argument naming the option when it is outside its range (step_degrees
// (0, 90], walk_step_m (0, 2], palm_step_m (0, 0.5], walk_positions 0 or 5-64, palm_grid
// 4-64, grasp_margin_m [0, 0.3], open_degrees (0, the scene's max_open_degrees]).
void validate(const DoorTaskOptions& options, const DoorSceneOptions& scene = {});
// The options with every "per control" default made a value (walk_positions 0: 6 for fk, 8
// for ik, 10 for fk6); the one place those defaults live.
DoorTaskOptions resolved(const DoorTaskOptions& options);

struct TaskAction {
  std::string name;  // "arm up", "walk forward", "palm left", ...
  int dimension = 0;
  int delta = 0;     // +1 or -1
};

class DoorTask {
 public:
  // Throws std::invalid_argument for options out of range or a skeleton without the arm
  // chain (root_name + " R UpperArm" ...).
  DoorTask(const Skeleton& skeleton, const DoorTaskOptions& options, const DoorSceneOptions& scene = {});

  const DoorTaskOptions& options() const { return options_; }
  const Skeleton& skeleton() const { return skeleton_; }
  const CollisionWorld& world() const { return world_; }
  const StateSpace& space() const { return space_; }
  int stateCount() const { return space_.size(); }
  int actionCount() const { return static_cast<int>(actions_.size()); }
  const TaskAction& action(int a) const { return actions_[a]; }
  int startState() const { return start_state_; }
  const TwoBoneChain& arm() const { return arm_; }
  int knob() const { return knob_; }
  int door() const { return door_; }
  int doorDimension() const { return door_dim_; }  // -1 when the door is external
  int walkDimension() const { return walk_dim_; }
  int goalWalkIndex() const { return goal_walk_; }
  // World position of the knob with the door closed.
  glm::vec3 knobPosition() const;
  float doorOpenRadians() const;

  // Sets `pose` (sized from skeleton()) to the character in `state`: arm joints from the
  // state's coordinates (or the IK grid), the other arm hanging, the root on the route.
  // Returns false for an IK grid point the arm cannot reach (a forbidden state).
  bool poseFor(int state, Pose& pose) const;
  // The DOF angles (radians) poseFor gives the acting arm's upper arm, forearm and hand in
  // `state` (three, one and three angles, in the skeleton's DOF order).
  void armAngles(int state, float (&upper)[3], float& middle, float (&hand)[3]) const;
  // The root's world position in `state`.
  glm::vec3 rootPosition(int state) const;
  // The palm (IK end joint) target in the world for an IK state.
  glm::vec3 palmTarget(int state) const;

  // Body boxes that count as the palm touching the knob (hand and fingers of the arm).
  bool isPalmBox(int box) const { return palm_box_[box] != 0; }
  // The contact rules of a phase (kine/contact.h), and the sensor bit of the knob in them.
  const ContactRules& contactRules(DoorPhase phase) const { return rules_[static_cast<int>(phase)]; }
  std::uint64_t knobSensed() const { return knob_bit_; }

 private:
  friend struct TaskData;
  void buildIkGrid();
  void buildContactRules();

  Skeleton skeleton_;
  DoorTaskOptions options_;
  CollisionWorld world_;
  StateSpace space_;
  std::vector<TaskAction> actions_;
  TwoBoneChain arm_;
  int other_upper_arm_ = -1;
  int abduction_acting_ = 0, abduction_other_ = 0;  // indices of the upper arms' abduction DOF
  std::vector<int> dim_joint_;   // per dimension: joint whose DOF it drives (-1 otherwise)
  std::vector<int> dim_dof_;     // per dimension: index of that DOF within the joint
  int walk_dim_ = -1, door_dim_ = -1, palm_dim_ = -1;  // palm_dim_: first of x, y, z
  int start_state_ = 0;
  int goal_walk_ = 0;
  int start_walk_ = 0;
  int knob_ = -1;
  int door_ = -1;
  std::vector<unsigned char> palm_box_;
  ContactRules rules_[4];
  std::uint64_t knob_bit_ = 0;
  glm::vec3 root_start_{0.0f};
  glm::vec3 palm_origin_{0.0f};                 // IK grid point (0,0,0), relative to the root
  std::vector<float> ik_angles_;                // per grid point: upper DOFs (3) + hinge
  std::vector<unsigned char> ik_reachable_;
  float back_margin_ = 0.0f;                    // body depth behind the root at rest
  float wall_far_z_ = 0.0f;
};

// Per-learner data: sized from the task, reused across epochs; step() does not allocate.
struct TaskData {
  explicit TaskData(const DoorTask& task);
  bool door_open = false;  // the external door variable (kExternal); mirrors the bit otherwise
  Pose pose;
  CollisionState closed, open;
  std::vector<Outcome> memo;        // 2 * states: [door][state]
  std::vector<Outcome> sweep_memo;  // 2 * states: [door][state at the lower end of a walking step]
  std::vector<int> coords;
  std::size_t evaluations = 0;  // uncached state evaluations, for statistics
};

// Starts an epoch in `state` (the task's start, or another legal state) with the door closed;
// returns the state index to use (the door bit cleared in markov mode).
int reset(const DoorTask& task, TaskData& data, int state);
// One low-level action. Illegal moves (forbidden value, leaving the route, collision) end the
// epoch with the illegal reward; passing the wall with the door open ends it with the goal
// reward. The palm touching the knob while the door is closed unlatches it.
StepResult step(const DoorTask& task, TaskData& data, int state, int action);
// The outcome of being in `state` with the door open or closed, evaluated from scratch
// (FK, boxes, SAT), without the memo: the independent check used to validate solutions.
Outcome evaluateState(const DoorTask& task, TaskData& data, int state, bool door_open);
// Whether the body, in `lower`'s pose, hits the scene anywhere strictly between `lower`'s walk
// position and the next one (sampled every 5 cm), evaluated from scratch; and its memoised
// form used by step(). The palm may rest on the closed door, as in evaluateState.
Outcome evaluateWalkSweep(const DoorTask& task, TaskData& data, int lower, bool door_open);
bool sweepCollides(const DoorTask& task, TaskData& data, int lower, bool door_open);
// A legal, collision-free state with the door closed, uniformly drawn (for random starts).
int randomStartState(const DoorTask& task, TaskData& data, std::mt19937_64& rng);

}  // namespace kine::learn
