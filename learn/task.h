// What every task is: states, actions and transitions (reset, step -> {next, reward,
// terminal}) over one body control, and nothing of learning. Task is the immutable model: the
// skeleton, the scene as a collision world, the state space of the body control (arm joints
// or an IK palm grid, a walking route) plus the task's event (one bit; a pulled door's three
// states, closed, held, open), the action set, the IK grid. The tasks differ in what a state
// means (evaluate: a collision, a touch, a release, the goal) and in their event (the door
// unlatching on a touch, a pulled door let go of once its swing is clear; the hand closing on
// a cup when asked).
// TaskData is one learner's mutable data (the event, pose, collision states and the memo of
// what each state is). The trainer, the breadth-first search, validation and baking work on
// any Task.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "kine/collision_world.h"
#include "kine/contact.h"
#include "kine/fk.h"
#include "kine/ik.h"
#include "kine/scene.h"
#include "kine/side.h"
#include "kine/skeleton.h"
#include "learn/door_scene.h"
#include "learn/state_memo.h"
#include "learn/state_space.h"

namespace kine::learn {

// door: open the closed door and walk through it (the paper's task). grab: reach the cup on
// the table, close the hand on it and lift it.
enum class TaskKind { kDoor, kGrab };
const char* taskKindName(TaskKind kind);
// Throws std::invalid_argument("task: expected door or grab, got 'X'").
TaskKind parseTaskKind(std::string_view name);

// fk: upper arm up/down and forward/backward, forearm, walk (8 actions).
// ik: palm x, y, z on a grid in the body frame (two-bone IK places the arm), walk (8 actions).
// fk6: fk plus upper-arm twist and hand flexion, the rotation about the hand's z (12 actions).
// With TaskOptions::both_arms, fk and fk6 drive both arms: the joint dimensions (and actions)
// of each arm, then the walk (fk 14 actions, fk6 22).
enum class Control { kFk, kIk, kFk6 };
const char* controlName(Control control);
// Throws std::invalid_argument("control: expected fk, ik or fk6, got X").
Control parseControl(std::string_view name);

// external: the door is a variable outside the agent's state, as in the paper (states are
// aliased before and after the door opens; the deterministic update copes because the
// states that matter are visited in one door state only). markov: the door bit is a state
// dimension, doubling the states and making the process Markov. The grab task always keeps
// its event (holding the cup) in the state.
enum class DoorModel { kExternal, kMarkov };
const char* doorModelName(DoorModel model);
DoorModel parseDoorModel(std::string_view name);

struct TaskOptions {
  Control control = Control::kFk;
  DoorModel door = DoorModel::kExternal;
  Side arm = Side::kRight;            // the knob is on the character's right in the default scene
  std::string root_name = "Bip01";    // prefix of the Biped joint names
  float step_degrees = 20.0f;         // joint step (paper: 20)
  float walk_step_m = 0.35f;          // one walking step (paper: 35 cm)
  float palm_step_m = 0.05f;          // IK palm step (paper: 5 cm)
  int walk_positions = 0;             // route positions; 0 = per control (fk 6, ik 8, fk6 10), and more when
                                      // walk_ahead needs them (the positions behind the start stay)
  int walk_ahead = 0;                 // of them, ahead of the start; 0 = what the task needs (the door: passing
                                      // the wall and one more, at least 3; grab: reaching the cup, at least 3)
  int palm_grid = 16;                 // IK grid values per axis
  float open_degrees = 90.0f;         // door: how far the door swings once unlatched
  float grasp_margin_m = 0.05f;       // the palm this close to the knob holds it (fingers close the gap); grab:
                                      // the hand's centre this close to the cup may close on it
  float goal_reward = 1.0f;
  float illegal_reward = -1.0f;       // forbidden state, collision, leaving the route
  float step_reward = 0.0f;
  TaskKind kind = TaskKind::kDoor;    // which task these options are for
  std::string object = "cup";         // grab: the scene object to take
  float lift_m = 0.20f;               // grab: how far to lift it, (0, 1] metres (more than the hand's
                                      // closing moves it: half its height and the margin)
  bool both_arms = false;             // door with fk or fk6 control only: both arms are driven, `arm`'s
                                      // dimensions first, and either palm on the knob unlatches the door;
                                      // false: the other arm hangs
  bool check_frames = true;           // every frame the bake plays between two states is checked (a solution is
                                      // a clean motion); false: the states only (what the check costs, measured)
};

struct StepResult {
  StateIndex next = 0;
  float reward = 0.0f;
  bool terminal = false;
  Outcome outcome = Outcome::kFree;
  bool event = false;  // this step made the task's event happen (the door unlatched, the hand closed on the cup)
};

// How far the hips sink mid-step in the baked walk (BakeOptions::pelvis_drop_m's default); the
// grab task's walking check follows it, its hand being near the table.
inline constexpr float kStepPelvisDropM = 0.04f;

struct TaskAction {
  std::string name;  // "arm up", "walk forward", "palm left", "grasp", ...
  int dimension = 0;
  int delta = 0;     // +1 or -1
};

struct TaskData;

// Where the task's event stands: not happened, held (a pulled door unlatched and held, the door
// following the hand), happened.
enum class EventStage { kBefore, kHeld, kAfter };

// A frame the bake plays, as the task's contact rules see it: the hand may touch what the event
// is about (the knob and its panel, the object it closes on), or it holds it (a pulled door held,
// the object in the hand).
struct BakeContact {
  bool may_touch = false;  // the frames of a move that ends touching, or of the event playing
  bool holding = false;    // a pulled door held by the hand, an object closed on
};

class Task {
 public:
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  virtual TaskKind kind() const = 0;
  // How the event reads in an action list ("door opens", "hand closes on the cup").
  virtual std::string eventName() const = 0;
  // The outcome of `state` with the event not yet happened or happened, from scratch (FK,
  // boxes, SAT), without the memo: the independent check used to validate solutions.
  virtual Outcome evaluate(TaskData& data, StateIndex state, bool event) const = 0;
  // Whether a frame the bake plays is clear of the scene: data.pose (FK up to date) with each
  // body box b grown by h * data.box_speed[b] (growBodyBoxes), under the rules of the move:
  // `event` happened or not, and whether the move ends in a touching state (`touch_end`: the
  // palm may meet the knob and the panel it is on; grab: the hand may meet the cup).
  virtual bool frameClear(TaskData& data, float h, bool event, bool touch_end) const = 0;
  // What the event plays in the touching `state` (the door swinging open past the body), every
  // frame of it checked; kFree where the event plays nothing that moves (a grasp, a pulled door).
  virtual Outcome evaluateEventPlay(TaskData& /*data*/, StateIndex /*state*/) const { return Outcome::kFree; }
  // A move between two states the bake plays by the task's own rules (a pulled door held, the
  // door following the hand), and what its frames meet (kCollision or kFree), checked by
  // evaluateOwnMove instead of the arm's and the walk's frames.
  virtual bool playsOwnMove(StateIndex /*from*/, StateIndex /*to*/) const { return false; }
  virtual Outcome evaluateOwnMove(TaskData& /*data*/, StateIndex /*from*/, StateIndex /*to*/, int /*action*/) const { return Outcome::kFree; }
  // True when a touch makes the event happen by itself (the door); false when it takes the
  // event action, allowed only in a touching state (closing the hand on the cup).
  virtual bool eventOnTouch() const = 0;
  // Sets up one learner's collision states (the door's open angle).
  virtual void prepare(TaskData& data) const = 0;

  // The event as callers describe it (the recording, action.json, the learn summary).
  // Its stage in `state` with the event flag `event`: kHeld only where the task holds (a pulled door).
  virtual EventStage eventStage(StateIndex /*state*/, bool event) const { return event ? EventStage::kAfter : EventStage::kBefore; }
  // The field action.json gives the event ("door", "hand") and its word for a step from stage
  // `was` to `is` ("closed", "opens", "open"; the start: `start`, was == is == kBefore).
  virtual const char* eventField() const = 0;
  virtual std::string eventWord(EventStage was, EventStage is, bool start) const = 0;
  // A word read back: the stage it says after `was` (the start: `start`), or ok false and what
  // the task writes there (`expected`, quoted words) with a note for the message.
  struct EventWordRead {
    bool ok = false;
    EventStage stage = EventStage::kBefore;
    std::string expected;  // "\"closed\" or \"opens\""
    std::string note;      // ", the door pulled open"
  };
  // By default from eventWord's three words: before, happening, after.
  virtual EventWordRead readEventWord(EventStage was, const std::string& word, bool start) const;
  // What the learn summary adds after a step's action name: "" or " (door opens)".
  virtual std::string stepNote(EventStage was, EventStage is) const;
  // The scene object the task moves (grab: the object), or -1: recorded poses say where it is.
  virtual int movedObject() const { return -1; }
  // Where the moved object's centre is in `state` (poses the body in data.pose and data.after).
  virtual glm::vec3 objectAt(TaskData& /*data*/, StateIndex /*state*/, bool /*held*/) const { return glm::vec3(0.0f); }
  // kine learn, no solution: the hint that ends the message, and a line on what the body cannot
  // reach in `scene` (empty: none).
  virtual std::string unsolvableHint() const = 0;
  virtual std::string reachReason(const DoorSceneOptions& /*scene*/) const { return {}; }

  // What the bake (learn/bake.cc) plays of the event. The hand's contact lasts from the touch
  // until the event has played (the door swung open), unless the event is held (a pulled door's
  // knob moves with the hand: the contact is the touch alone).
  // The event has a held stage (a pulled door): the hand holds it by IK, then lets go.
  virtual bool eventHeld() const { return false; }
  // The scene hinge the event swings open (the door), or -1, and how far (radians).
  virtual int eventHinge() const { return -1; }
  virtual float eventHingeRadians() const { return 0.0f; }
  // Held events: where the hand holds (the knob's centre, the door closed), the task's grip
  // from it, and one frame held (DoorTask::holdFrame).
  virtual glm::vec3 heldPoint() const { return glm::vec3(0.0f); }
  virtual glm::vec3 heldGrip() const { return glm::vec3(0.0f); }
  virtual float holdFrame(Pose& /*pose*/, CollisionState& /*cs*/, const glm::vec3& /*grip*/, float /*hold*/, float previous,
                          float /*fixed*/ = -1.0f) const {
    return previous;
  }
  // A moved object's offset when held, from world body boxes that are up to date.
  virtual glm::vec3 carriedOffset(const CollisionState& /*state*/) const { return glm::vec3(0.0f); }
  // Whether a baked frame collides: `cs` with the body boxes up to date (and the hinge angle
  // set); the task updates the scene's boxes, places a moved object (`object_offset`) and
  // queries its rules for `contact`; `what` names the first contact ("Bip01 R Forearm / door").
  virtual bool bakedFrameCollides(CollisionState& cs, const BakeContact& contact, const glm::vec3& object_offset,
                                  std::string& what) const = 0;

  const TaskOptions& options() const { return options_; }
  const Skeleton& skeleton() const { return skeleton_; }
  const CollisionWorld& world() const { return world_; }
  const StateSpace& space() const { return space_; }
  StateIndex stateCount() const { return space_.size(); }
  int actionCount() const { return static_cast<int>(actions_.size()); }
  const TaskAction& action(int a) const { return actions_[a]; }
  StateIndex startState() const { return start_state_; }
  const TwoBoneChain& arm() const { return arm_; }
  // The other arm: hanging, or driven too when options().both_arms.
  const TwoBoneChain& otherArm() const { return other_arm_; }
  int walkDimension() const { return walk_dim_; }
  // The dimension of the event bit, or -1 when the event is outside the state (the door,
  // external). An action on it (grab's "grasp") is the event action.
  int eventDimension() const { return event_dim_; }
  // The first walking position that is the goal, or the route's length when walking is not.
  int goalWalkIndex() const { return goal_walk_; }

  // Sets `pose` (sized from skeleton()) to the character in `state`: arm joints from the
  // state's coordinates (or the IK grid), the other arm hanging (or from the state's
  // coordinates too, both_arms), the root on the route. Returns false for an IK grid point
  // the arm cannot reach (a forbidden state).
  bool poseFor(StateIndex state, Pose& pose) const;
  // The DOF angles (radians) poseFor gives the acting arm's upper arm, forearm and hand in
  // `state` (three, one and three angles, in the skeleton's DOF order); state -1: hanging.
  void armAngles(StateIndex state, float (&upper)[3], float& middle, float (&hand)[3]) const;
  // The same for the other arm: hanging unless both_arms.
  void otherArmAngles(StateIndex state, float (&upper)[3], float& middle, float (&hand)[3]) const;
  // The root's world position in `state`.
  glm::vec3 rootPosition(StateIndex state) const;
  // The palm (IK end joint) target in the world for an IK state.
  glm::vec3 palmTarget(StateIndex state) const;
  // The pose between two states of an arm move, at t in [0, 1]: every driven joint angle mixed
  // linearly, the root too (FK up to date), as the bake plays the move. Returns false as
  // poseFor does for either end.
  bool poseBetween(StateIndex from, StateIndex to, float t, Pose& pose) const;
  // The pose of `state` with the acting arm `t` of the way to hanging (0: the state's arm, 1:
  // hanging; its angles mixed linearly), FK up to date: a pulled door let go of, as the bake
  // plays it.
  void poseTowardHanging(StateIndex state, float t, Pose& pose) const;
  // For each body box, a bound on how far any of its points moves per unit of t along
  // poseBetween(from, to, t) (the sum over the moved joints above it of their angle change times
  // their reach to it, and the root's move), into `speed` (one per body box); returns the largest.
  float moveSpeeds(StateIndex from, StateIndex to, std::vector<float>& speed) const;
  // The same bounds for a baked walking step (the hips, the swinging feet, the body carried):
  // per step (forward, back) and lead foot, per bin of the step's time (kWalkSpeedBins), per box.
  static constexpr int kWalkSpeedBins = 32;
  static constexpr int kWalkEndLevels = 8;  // the ends' tables: intervals of 2^-5 ... 2^-12
  const std::vector<float>& walkSpeeds() const { return walk_speed_; }
  // Which foot leads a walking step from `root` (0 left, 1 right): they alternate along the
  // route, so consecutive steps swap feet and the learner knows the bake's step.
  int leadFoot(const glm::vec3& root) const;
  // Whether the frames the bake plays for `action` from `from` (both ends included), or for
  // the event in `from` (action kEventPlay), meet the scene, every frame checked by
  // conservative advancement (learn/perform.h): kCollision or kFree. From scratch, no memo.
  Outcome evaluateMove(TaskData& data, StateIndex from, int action, bool event) const;
  static constexpr int kEventPlay = -1;
  // Body boxes of the acting hand and its fingers (and of the other hand, both_arms).
  bool isPalmBox(int box) const { return palm_box_[box] != 0; }
  // One flag per body box: 1 for the boxes of `joint` and of every joint below it.
  std::vector<unsigned char> boxesBelow(int joint) const;

 protected:
  // The body control: the skeleton's arm chains, palm boxes, where the character stands.
  // Throws std::invalid_argument for a skeleton without the arm chain.
  Task(const Skeleton& skeleton, const TaskOptions& options, Scene scene, float max_open_degrees);
  // The state space: the control's dimensions, the walk with `walk_positions` positions of
  // which the start is `start_walk`, then the event bit if `event_dimension` is not empty,
  // with one action `event_action` on it unless that is empty; the actions; the IK grid; the
  // start state.
  // The event dimension has `event_values` values (2: before and after; 3: a pulled door's
  // closed, held, open), stepped through one at a time by the transitions.
  void buildSpace(int walk_positions, int start_walk, const std::string& event_dimension, const std::string& event_action,
                  int event_values = 2);
  // Throws std::invalid_argument naming the object when the start state collides under `rules`.
  void checkStartClear(const ContactRules& rules, const std::string& what, int first_user_object) const;

  Skeleton skeleton_;
  TaskOptions options_;
  CollisionWorld world_;
  StateSpace space_;
  std::vector<TaskAction> actions_;
  TwoBoneChain arm_;
  int goal_walk_ = 0;
  int start_walk_ = 0;
  std::vector<unsigned char> palm_box_;
  glm::vec3 root_start_{0.0f};
  float back_margin_ = 0.0f;  // body depth behind the root at rest, arm hanging
  TwoBoneChain legs_[2];      // left, right

 private:
  void buildIkGrid();
  void measureReach();
  void measureWalk();
  struct Angles {
    float upper[3], middle, hand[3];
  };
  void placeArms(Pose& pose, const Angles& acting, const Angles* other, const glm::vec3& root) const;
  // The IK grid point of an IK state (palm_dim_ >= 0).
  int palmGridPoint(StateIndex state) const;

  // Per arm (acting, other), per joint of its chain (upper, middle, end), per body box: how far
  // the box's points can be from the joint (0 for a box not below it).
  std::vector<float> reach_[2][3];
  // Per step (forward, back) and lead foot, per bin, per body box: metres per unit of a walking
  // step's time; and per end (start, finish) and level, how far each box gets from the end's pose.
  std::vector<float> walk_speed_, walk_end_;
  void chainAngles(StateIndex state, const TwoBoneChain& chain, int abduction, float (&upper)[3], float& middle, float (&hand)[3]) const;

  TwoBoneChain other_arm_;
  int other_upper_arm_ = -1;
  int abduction_acting_ = 0, abduction_other_ = 0;  // indices of the upper arms' abduction DOF
  std::vector<int> dim_joint_;   // per dimension: joint whose DOF it drives (-1 otherwise)
  std::vector<int> dim_dof_;     // per dimension: index of that DOF within the joint
  int walk_dim_ = -1, event_dim_ = -1, palm_dim_ = -1;  // palm_dim_: first of x, y, z
  StateIndex start_state_ = 0;
  glm::vec3 palm_origin_{0.0f};                 // IK grid point (0,0,0), relative to the root
  std::vector<float> ik_angles_;                // per grid point: upper DOFs (3) + hinge
  std::vector<unsigned char> ik_reachable_;
};

// Per-learner data: sized from the task, reused across epochs; step() does not allocate
// (but for a sparse memo's amortised growth).
struct TaskData {
  explicit TaskData(const Task& task);
  bool event = false;  // the event outside the state (the door, external); mirrors the bit otherwise
  Pose pose;
  CollisionState before, after;  // the scene before and after the event
  CollisionState moving;         // the scene with the door between (a pulled door, held)
  // Indexed event * states + state: dense up to kDenseMemoMaxIndices (fk, ik, fk6), sparse
  // above (two arms), so memory follows the states visited, not the nominal count.
  StateMemo memo;        // what each (state, event) is
  StateMemo move_memo;   // per ((event, state), action or the event's play): whether its frames hit the scene
  std::vector<int> coords;
  std::vector<float> box_speed;  // per body box: how fast it moves in the move being checked
  std::vector<glm::quat> rotations;  // a pose's local rotations, kept while a move is checked
  std::size_t evaluations = 0;  // uncached state evaluations, for statistics
};

// Starts an epoch in `state` (the task's start, or another legal state) before the event;
// returns the state index to use (the event bit cleared).
StateIndex reset(const Task& task, TaskData& data, StateIndex state);
// One low-level action. Illegal moves (forbidden value, leaving the route, collision, the
// event action where it cannot happen) end the epoch with the illegal reward; the goal ends
// it with the goal reward.
StepResult step(const Task& task, TaskData& data, StateIndex state, int action);
// task.evaluate(), counted in data.evaluations.
Outcome evaluateState(const Task& task, TaskData& data, StateIndex state, bool event);
// evaluateState(), memoised in data.memo: what step() sees of a state.
Outcome memoisedState(const Task& task, TaskData& data, StateIndex state, bool event);
// Grows each body box of `state` by h * speed[box] on every side.
void growBodyBoxes(CollisionState& state, const std::vector<float>& speed, float h);
// task.evaluateMove(), memoised: whether the frames the bake plays for `action` (or the event's
// play, Task::kEventPlay) from (`from`, `event`) hit the scene. What step() checks.
bool moveCollides(const Task& task, TaskData& data, StateIndex from, int action, bool event);
// A legal, collision-free state before the event, uniformly drawn over the joint ranges and
// the route before the goal (for random starts); at most 1000 draws, then the start.
StateIndex randomStartState(const Task& task, TaskData& data, std::mt19937_64& rng);

// Throws std::invalid_argument naming the option when it is outside its range (step_degrees
// (0, 90], walk_step_m (0, 2], palm_step_m (0, 0.5], walk_positions 0 or 5-64, walk_ahead
// 0-63, palm_grid 4-64, grasp_margin_m [0, 0.3], open_degrees (0, max_open_degrees], lift_m
// (0, 1], object not empty, both_arms only for the door with fk or fk6 control).
void validate(const TaskOptions& options, float max_open_degrees = 100.0f);
// The options with every "per control" default made a value (walk_positions 0: 6 for fk, 8
// for ik, 10 for fk6); the one place those defaults live.
TaskOptions resolved(const TaskOptions& options);

}  // namespace kine::learn
