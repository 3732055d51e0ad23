#include "learn/task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kine::learn {

namespace {
constexpr float kPi = 3.14159265358979323846f;
float radians(double degrees) { return static_cast<float>(degrees * kPi / 180.0); }

int dofIndex(const Skeleton& s, int joint, const char* name) {
  const std::span<const Dof> dofs = s.dofs(joint);
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (dofs[k].name == name) return static_cast<int>(k);
  }
  throw std::invalid_argument("task: expected joint '" + s.name(joint) + "' to have a '" + name + "' degree of freedom");
}

// A joint dimension: the grid anchor + k * step inside the DOF's limits, one forbidden value
// past each end.
Dimension jointDimension(const std::string& name, const Dof& dof, double anchor_degrees, double step_degrees) {
  const double lo = dof.min_radians * 180.0 / kPi, hi = dof.max_radians * 180.0 / kPi;
  const int kmin = static_cast<int>(std::ceil((lo - anchor_degrees) / step_degrees - 1e-6));
  const int kmax = static_cast<int>(std::floor((hi - anchor_degrees) / step_degrees + 1e-6));
  if (kmax < kmin) throw std::invalid_argument("task: the range of '" + name + "' holds no grid value");
  Dimension d;
  d.name = name;
  d.kind = DimensionKind::kJoint;
  d.count = kmax - kmin + 3;
  d.forbidden_ends = true;
  d.first = anchor_degrees + (kmin - 1) * step_degrees;
  d.step = step_degrees;
  return d;
}

int nearestIndex(const Dimension& d, double value) {
  const int i = static_cast<int>(std::lround((value - d.first) / d.step));
  return std::clamp(i, 0, d.count - 1);
}
}  // namespace

const char* taskKindName(TaskKind k) { return k == TaskKind::kDoor ? "door" : "grab"; }

TaskKind parseTaskKind(std::string_view name) {
  if (name == "door") return TaskKind::kDoor;
  if (name == "grab") return TaskKind::kGrab;
  throw std::invalid_argument("task: expected door or grab, got '" + std::string(name) + "'");
}

const char* controlName(Control c) {
  switch (c) {
    case Control::kFk: return "fk";
    case Control::kIk: return "ik";
    case Control::kFk6: return "fk6";
  }
  return "?";
}

Control parseControl(std::string_view name) {
  if (name == "fk") return Control::kFk;
  if (name == "ik") return Control::kIk;
  if (name == "fk6") return Control::kFk6;
  throw std::invalid_argument("control: expected fk, ik or fk6, got '" + std::string(name) + "'");
}

const char* doorModelName(DoorModel m) { return m == DoorModel::kExternal ? "external" : "markov"; }

DoorModel parseDoorModel(std::string_view name) {
  if (name == "external") return DoorModel::kExternal;
  if (name == "markov") return DoorModel::kMarkov;
  throw std::invalid_argument("door: expected external or markov, got '" + std::string(name) + "'");
}

void validate(const TaskOptions& o, float maxOpenDegrees) {
  if (!(o.step_degrees > 0.0f && o.step_degrees <= 90.0f)) {
    throw std::invalid_argument("step_degrees: expected (0, 90], got " + std::to_string(o.step_degrees));
  }
  if (!(o.walk_step_m > 0.0f && o.walk_step_m <= 2.0f)) {
    throw std::invalid_argument("walk_step_m: expected (0, 2] metres, got " + std::to_string(o.walk_step_m));
  }
  if (!(o.palm_step_m > 0.0f && o.palm_step_m <= 0.5f)) {
    throw std::invalid_argument("palm_step_m: expected (0, 0.5] metres, got " + std::to_string(o.palm_step_m));
  }
  if (o.walk_positions != 0 && (o.walk_positions < 5 || o.walk_positions > 64)) {
    throw std::invalid_argument("walk_positions: expected 0 (default) or 5 to 64, got " + std::to_string(o.walk_positions));
  }
  if (o.walk_ahead < 0 || o.walk_ahead > 63) {
    throw std::invalid_argument("walk_ahead: expected 0 (default) or 1 to 63, got " + std::to_string(o.walk_ahead));
  }
  if (o.palm_grid < 4 || o.palm_grid > 64) {
    throw std::invalid_argument("palm_grid: expected 4 to 64, got " + std::to_string(o.palm_grid));
  }
  if (!(o.grasp_margin_m >= 0.0f && o.grasp_margin_m <= 0.3f)) {
    throw std::invalid_argument("grasp_margin_m: expected [0, 0.3] metres, got " + std::to_string(o.grasp_margin_m));
  }
  if (!(o.lift_m > 0.0f && o.lift_m <= 1.0f)) throw std::invalid_argument("lift_m: expected (0, 1] metres, got " + std::to_string(o.lift_m));
  if (o.object.empty()) throw std::invalid_argument("object: expected the name of a scene object to grab, got an empty name");
  if (o.both_arms && o.control == Control::kIk) {
    throw std::invalid_argument("both_arms (--arm both): expected fk or fk6 control, got ik (the IK grid places one arm)");
  }
  if (o.both_arms && o.kind != TaskKind::kDoor) {
    throw std::invalid_argument(std::string("both_arms (--arm both): expected the door task, got ") + taskKindName(o.kind) +
                                " (the grab task closes one hand)");
  }
  if (!(o.open_degrees > 0.0f && o.open_degrees <= maxOpenDegrees)) {
    throw std::invalid_argument("open_degrees: expected (0, " + std::to_string(maxOpenDegrees) + "], got " +
                                std::to_string(o.open_degrees));
  }
}

TaskOptions resolved(const TaskOptions& options) {
  TaskOptions r = options;
  if (r.walk_positions == 0) r.walk_positions = r.control == Control::kFk ? 6 : r.control == Control::kIk ? 8 : 10;
  return r;
}

Task::Task(const Skeleton& skeleton, const TaskOptions& options, Scene scene, float maxOpenDegrees)
    : skeleton_(skeleton), options_(resolved(options)), world_(skeleton, std::move(scene)) {
  const TaskOptions& o = options_;
  validate(o, maxOpenDegrees);
  arm_ = armChain(skeleton_, o.arm, o.root_name);
  other_arm_ = armChain(skeleton_, o.arm == Side::kLeft ? Side::kRight : Side::kLeft, o.root_name);
  other_upper_arm_ = other_arm_.upper;
  // Looked up once: poseFor runs for every state evaluation.
  abduction_acting_ = dofIndex(skeleton_, arm_.upper, "abduction");
  abduction_other_ = dofIndex(skeleton_, other_upper_arm_, "abduction");

  // Palm boxes: the hand and everything below it (both hands when both arms are driven).
  palm_box_ = boxesBelow(arm_.end);
  if (o.both_arms) {
    const std::vector<unsigned char> other = boxesBelow(other_arm_.end);
    for (std::size_t b = 0; b < palm_box_.size(); ++b) palm_box_[b] |= other[b];
  }
  // Where the character stands, and the depth of its body behind the root.
  const Pose rest(skeleton_);
  root_start_ = rest.local_translations[0];
  Pose hang = rest;
  poseFor(-1, hang);
  CollisionState cs(world_);
  updateBodyBoxes(world_, hang, cs);
  for (const Obb& b : cs.body) {
    float zmin = b.center.z;
    for (int i = 0; i < 3; ++i) zmin -= std::fabs(b.axes[i].z) * b.half_extents[i];
    back_margin_ = std::max(back_margin_, root_start_.z - zmin);
  }
}

std::vector<unsigned char> Task::boxesBelow(int joint) const {
  std::vector<unsigned char> below(world_.bodyBoxes().size(), 0);
  for (std::size_t b = 0; b < below.size(); ++b) {
    for (int j = world_.bodyBoxes()[b].joint; j >= 0 && !below[b]; j = skeleton_.parent(j)) below[b] = j == joint;
  }
  return below;
}

void Task::buildSpace(int W, int startWalk, const std::string& eventDimension, const std::string& eventAction, int eventValues) {
  const TaskOptions& o = options_;
  start_walk_ = startWalk;
  std::vector<Dimension> dims;
  std::vector<std::string> plusNames, minusNames;  // per dimension: its actions (empty: the walk, palm or event's)
  std::vector<int> startCoords;                    // per dimension: its value in the start state
  auto addJoint = [&](const std::string& name, int joint, const char* dof, double anchor, const std::string& plus, const std::string& minus,
                      bool hangs) {
    const int k = dofIndex(skeleton_, joint, dof);
    dims.push_back(jointDimension(name, skeleton_.dofs(joint)[k], anchor, o.step_degrees));
    dim_joint_.push_back(joint);
    dim_dof_.push_back(k);
    plusNames.push_back(plus);
    minusNames.push_back(minus);
    // The arm starts hanging: abduction at its lower limit (the first legal value), the rest at zero.
    startCoords.push_back(hangs ? nearestIndex(dims.back(), dims.back().first + dims.back().step) : nearestIndex(dims.back(), 0.0));
  };
  auto addOther = [&](Dimension d) {
    dims.push_back(std::move(d));
    dim_joint_.push_back(-1);
    dim_dof_.push_back(-1);
    plusNames.emplace_back();
    minusNames.emplace_back();
    startCoords.push_back(0);
  };
  if (o.control == Control::kIk) {
    palm_dim_ = 0;
    for (const char* axis : {"palm x", "palm y", "palm z"}) {
      Dimension d;
      d.name = axis;
      d.kind = DimensionKind::kPalm;
      d.count = o.palm_grid;
      d.first = 0.0;
      d.step = o.palm_step_m;
      addOther(d);
    }
  } else {
    // Each arm's joints: the acting arm's, then (both_arms) the other's, their dimensions and
    // actions named by side ("left arm up/down", "left arm up"); one arm keeps the paper's names.
    auto addArm = [&](const TwoBoneChain& chain, const std::string& prefix) {
      const Dof& abduction = skeleton_.dofs(chain.upper)[dofIndex(skeleton_, chain.upper, "abduction")];
      addJoint(prefix + "arm up/down", chain.upper, "abduction", abduction.min_radians * 180.0 / kPi, prefix + "arm up", prefix + "arm down", true);
      addJoint(prefix + "arm forward/backward", chain.upper, "flexion", 0.0, prefix + "arm forward", prefix + "arm backward", false);
      addJoint(prefix + "forearm", chain.middle, "flexion", 0.0, prefix + "forearm bend", prefix + "forearm straighten", false);
      if (o.control == Control::kFk6) {
        addJoint(prefix + "arm rotation", chain.upper, "twist", 0.0, prefix + "arm rotate in", prefix + "arm rotate out", false);
        addJoint(prefix + "hand", chain.end, "flexion", 0.0, prefix + "hand flex", prefix + "hand extend", false);
      }
    };
    auto sideName = [](Side side) { return std::string(side == Side::kLeft ? "left " : "right "); };
    addArm(arm_, o.both_arms ? sideName(o.arm) : "");
    if (o.both_arms) addArm(other_arm_, sideName(o.arm == Side::kLeft ? Side::kRight : Side::kLeft));
  }
  Dimension walk;
  walk.name = "walk";
  walk.kind = DimensionKind::kWalk;
  walk.count = W;
  walk.first = -start_walk_ * static_cast<double>(o.walk_step_m);
  walk.step = o.walk_step_m;
  walk_dim_ = static_cast<int>(dims.size());
  addOther(walk);
  if (!eventDimension.empty()) {
    Dimension event;
    event.name = eventDimension;
    event.kind = DimensionKind::kEvent;
    event.count = eventValues;
    event.first = 0;
    event.step = 1;
    event_dim_ = static_cast<int>(dims.size());
    addOther(event);
  }
  space_ = StateSpace(dims);

  const char* palmNames[][2] = {{"palm left", "palm right"}, {"palm up", "palm down"}, {"palm forward", "palm back"}};
  for (int d = 0; d < space_.dimensionCount(); ++d) {
    const Dimension& dim = space_.dimension(d);
    if (dim.kind == DimensionKind::kEvent) {
      if (!eventAction.empty()) actions_.push_back({eventAction, d, +1});
      continue;
    }
    std::string plus = "walk forward", minus = "walk backward";
    if (dim.kind == DimensionKind::kPalm) plus = palmNames[d - palm_dim_][0], minus = palmNames[d - palm_dim_][1];
    if (dim.kind == DimensionKind::kJoint) plus = plusNames[d], minus = minusNames[d];
    actions_.push_back({plus, d, +1});
    actions_.push_back({minus, d, -1});
  }

  // IK grid: a cube of palm positions around the hand, centred on the shoulder in x, from
  // well below the shoulder to just above it, from behind the body to arm's length ahead.
  const Pose rest(skeleton_);
  if (o.control == Control::kIk) {
    const glm::vec3 shoulder = rest.world[arm_.upper].translation - root_start_;
    const float span = o.palm_step_m * static_cast<float>(o.palm_grid - 1);
    palm_origin_ = glm::vec3(shoulder.x - 0.5f * span, shoulder.y - 0.9f * span, -0.15f * span);
    buildIkGrid();
  }

  std::vector<int> coords = startCoords;
  coords[walk_dim_] = start_walk_;
  if (o.control == Control::kIk) {
    // The palm starts raised in front of the body, forearm forward, as a hand that is about to
    // reach: 20 cm ahead of the shoulder line and 35 cm below the shoulder.
    const glm::vec3 shoulder = rest.world[arm_.upper].translation - root_start_;
    const glm::vec3 startPalm = shoulder + glm::vec3(0.0f, -0.35f, 0.20f);
    for (int k = 0; k < 3; ++k) {
      coords[palm_dim_ + k] = std::clamp(static_cast<int>(std::lround((startPalm[k] - palm_origin_[k]) / o.palm_step_m)), 0,
                                         o.palm_grid - 1);
    }
  }
  start_state_ = space_.pack(coords);
  goal_walk_ = W;
}

void Task::checkStartClear(const ContactRules& rules, const std::string& what, int firstUserObject) const {
  // The character must start clear of everything (an obstacle placed where it stands is a
  // mistake in the scene, not a task to learn).
  Pose at(skeleton_);
  poseFor(start_state_, at);
  CollisionState cs(world_);
  updateSceneBoxes(world_, cs);
  updateBodyBoxes(world_, at, cs);
  const ContactReport r = queryContacts(world_, cs, rules);
  if (r.collision) {
    const std::string& object = world_.scene().objects[r.first.other].name;
    const bool user = r.first.other >= firstUserObject;
    throw std::invalid_argument((user ? what + " obstacle '" + object + "'" : what) + ": expected the character's start clear of " +
                                (user ? "it" : "'" + object + "'") + ", found " + world_.bodyName(r.first.body) + " inside it");
  }
}

void Task::buildIkGrid() {
  const int n = options_.palm_grid;
  const int points = n * n * n;
  ik_angles_.assign(static_cast<std::size_t>(points) * 4, 0.0f);
  ik_reachable_.assign(points, 0);
  Pose pose(skeleton_);
  poseFor(-1, pose);
  const float side = options_.arm == Side::kLeft ? 1.0f : -1.0f;
  const glm::vec3 pole(side, -1.0f, 0.0f);  // elbow out and down
  for (int p = 0; p < points; ++p) {
    const glm::vec3 local(palm_origin_.x + options_.palm_step_m * static_cast<float>(p % n),
                          palm_origin_.y + options_.palm_step_m * static_cast<float>((p / n) % n),
                          palm_origin_.z + options_.palm_step_m * static_cast<float>(p / (n * n)));
    const IkResult r = solveTwoBoneIk(skeleton_, pose, arm_, root_start_ + local, pole);
    ik_reachable_[p] = r.reached ? 1 : 0;
    std::copy(r.upper_radians, r.upper_radians + 3, &ik_angles_[static_cast<std::size_t>(p) * 4]);
    ik_angles_[static_cast<std::size_t>(p) * 4 + 3] = r.middle_radians;
  }
}

glm::vec3 Task::palmTarget(StateIndex state) const {
  glm::vec3 local(0.0f);
  for (int k = 0; k < 3; ++k) {
    local[k] = palm_origin_[k] + options_.palm_step_m * static_cast<float>(space_.coordinate(state, palm_dim_ + k));
  }
  return root_start_ + local + glm::vec3(0, 0, static_cast<float>(space_.dimension(walk_dim_).value(space_.coordinate(state, walk_dim_))));
}

void Task::chainAngles(StateIndex state, const TwoBoneChain& chain, int abduction, float (&upper)[3], float& middle,
                       float (&hand)[3]) const {
  // The arm hangs by default: abduction at its lower limit, everything else at zero.
  upper[0] = upper[1] = upper[2] = 0.0f;
  hand[0] = hand[1] = hand[2] = 0.0f;
  middle = 0.0f;
  upper[abduction] = skeleton_.dofs(chain.upper)[abduction].min_radians;
  if (state < 0) return;
  for (int d = 0; d < space_.dimensionCount(); ++d) {
    const Dimension& dim = space_.dimension(d);
    if (dim.kind != DimensionKind::kJoint) continue;
    const int joint = dim_joint_[d];
    if (joint != chain.upper && joint != chain.middle && joint != chain.end) continue;
    const float a = radians(dim.value(space_.coordinate(state, d)));
    if (joint == chain.upper) upper[dim_dof_[d]] = a;
    else if (joint == chain.middle) middle = a;
    else hand[dim_dof_[d]] = a;
  }
}

void Task::otherArmAngles(StateIndex state, float (&upper)[3], float& middle, float (&hand)[3]) const {
  chainAngles(options_.both_arms ? state : -1, other_arm_, abduction_other_, upper, middle, hand);
}

void Task::armAngles(StateIndex state, float (&upper)[3], float& middle, float (&hand)[3]) const {
  chainAngles(state, arm_, abduction_acting_, upper, middle, hand);
  if (state < 0) return;
  if (palm_dim_ >= 0) {
    const int n = options_.palm_grid;
    const int p = space_.coordinate(state, palm_dim_) +
                  n * (space_.coordinate(state, palm_dim_ + 1) + n * space_.coordinate(state, palm_dim_ + 2));
    const float* cached = &ik_angles_[static_cast<std::size_t>(p) * 4];
    std::copy(cached, cached + 3, upper);
    middle = cached[3];
  }
}

glm::vec3 Task::rootPosition(StateIndex state) const {
  if (state < 0) return root_start_;
  return root_start_ + glm::vec3(0.0f, 0.0f, static_cast<float>(space_.dimension(walk_dim_).value(space_.coordinate(state, walk_dim_))));
}

bool Task::poseFor(StateIndex state, Pose& pose) const {
  setRestPose(skeleton_, pose);
  if (options_.both_arms) {
    float upper[3], middle, hand[3];
    otherArmAngles(state, upper, middle, hand);
    const TwoBoneChain& c = other_arm_;
    pose.local_rotations[c.upper] = dofRotation(skeleton_, c.upper, std::span<const float>(upper, skeleton_.dofs(c.upper).size()));
    pose.local_rotations[c.middle] = dofRotation(skeleton_, c.middle, std::span<const float>(&middle, 1));
    pose.local_rotations[c.end] = dofRotation(skeleton_, c.end, std::span<const float>(hand, skeleton_.dofs(c.end).size()));
  } else {
    // The other arm hangs relaxed.
    float otherUpper[3] = {0, 0, 0};
    otherUpper[abduction_other_] = skeleton_.dofs(other_upper_arm_)[abduction_other_].min_radians;
    pose.local_rotations[other_upper_arm_] =
        dofRotation(skeleton_, other_upper_arm_, std::span<const float>(otherUpper, skeleton_.dofs(other_upper_arm_).size()));
  }
  float upper[3], middle, hand[3];
  armAngles(state, upper, middle, hand);
  bool legal = true;
  if (state >= 0 && palm_dim_ >= 0) {
    const int n = options_.palm_grid;
    const int p = space_.coordinate(state, palm_dim_) +
                  n * (space_.coordinate(state, palm_dim_ + 1) + n * space_.coordinate(state, palm_dim_ + 2));
    legal = ik_reachable_[p] != 0;
  }
  pose.local_rotations[arm_.upper] = dofRotation(skeleton_, arm_.upper, std::span<const float>(upper, skeleton_.dofs(arm_.upper).size()));
  pose.local_rotations[arm_.middle] = dofRotation(skeleton_, arm_.middle, std::span<const float>(&middle, 1));
  pose.local_rotations[arm_.end] = dofRotation(skeleton_, arm_.end, std::span<const float>(hand, skeleton_.dofs(arm_.end).size()));
  pose.local_translations[0] = rootPosition(state);
  forwardKinematics(skeleton_, pose);
  return legal;
}

TaskData::TaskData(const Task& task)
    : pose(task.skeleton()),
      before(task.world()),
      after(task.world()),
      moving(task.world()),
      memo(task.stateCount() * 2),
      sweep_memo(task.stateCount() * 2),
      coords(task.space().dimensionCount(), 0) {
  before.body_body = false;
  after.body_body = false;
  moving.body_body = false;
  task.prepare(*this);
}

Outcome evaluateState(const Task& task, TaskData& data, StateIndex state, bool event) {
  ++data.evaluations;
  return task.evaluate(data, state, event);
}

Outcome evaluateWalkSweep(const Task& task, TaskData& data, StateIndex lower, bool event) { return task.evaluateSweep(data, lower, event); }

namespace {
Outcome memoised(const Task& task, TaskData& data, StateIndex state, bool event) {
  const StateIndex index = (event ? task.stateCount() : 0) + state;
  Outcome o = data.memo.get(index);
  if (o == Outcome::kUnknown) {
    o = evaluateState(task, data, state, event);
    data.memo.set(index, o);
  }
  return o;
}
}  // namespace

bool sweepCollides(const Task& task, TaskData& data, StateIndex lower, bool event) {
  const StateIndex index = (event ? task.stateCount() : 0) + lower;
  Outcome o = data.sweep_memo.get(index);
  if (o == Outcome::kUnknown) {
    o = evaluateWalkSweep(task, data, lower, event);
    data.sweep_memo.set(index, o);
  }
  return o == Outcome::kCollision;
}

StateIndex reset(const Task& task, TaskData& data, StateIndex state) {
  data.event = false;
  if (task.eventDimension() >= 0) {
    const int level = task.space().coordinate(state, task.eventDimension());
    if (level > 0) state = task.space().moved(state, task.eventDimension(), -level);
  }
  return state;
}

StepResult step(const Task& task, TaskData& data, StateIndex state, int action) {
  const TaskAction& a = task.action(action);
  const StateSpace& space = task.space();
  const TaskOptions& o = task.options();
  StepResult r;
  auto illegal = [&](Outcome why) {
    r.reward = o.illegal_reward;
    r.terminal = true;
    r.outcome = why;
    return r;
  };
  const int c = space.coordinate(state, a.dimension) + a.delta;
  if (c < 0 || c >= space.dimension(a.dimension).count) {
    // Off the represented route or palm grid (or the event action twice): as illegal as a
    // forbidden joint value.
    r.next = state;
    return illegal(Outcome::kForbidden);
  }
  r.next = space.moved(state, a.dimension, a.delta);
  bool event = task.eventDimension() >= 0 ? space.coordinate(r.next, task.eventDimension()) >= 1 : data.event;
  if (a.dimension == task.eventDimension() && a.delta > 0) {
    // The event action (closing the hand): only where the state touches its target.
    if (memoised(task, data, state, false) != Outcome::kTouch) return illegal(Outcome::kForbidden);
    data.event = true;
    r.event = true;
    r.outcome = memoised(task, data, r.next, true);
  } else {
    // A walking step sweeps the body through the positions between: a thin body must not slip
    // through the closed door between two states.
    if (a.dimension == task.walkDimension() && sweepCollides(task, data, a.delta > 0 ? state : r.next, event)) {
      return illegal(Outcome::kCollision);
    }
    r.outcome = memoised(task, data, r.next, event);
    if (r.outcome == Outcome::kTouch && !event && task.eventOnTouch()) {
      // The palm on the knob unlatches the door; it swings away. The character must still be
      // clear of the opened door.
      data.event = true;
      r.event = true;
      if (task.eventDimension() >= 0) r.next = space.moved(r.next, task.eventDimension(), +1);
      r.outcome = memoised(task, data, r.next, true);
    }
    if (r.outcome == Outcome::kRelease) {
      // A pulled door the hand lets go of once the rest of its swing is clear: it swings open.
      r.next = space.moved(r.next, task.eventDimension(), +1);
      r.outcome = memoised(task, data, r.next, true);
    }
  }
  switch (r.outcome) {
    case Outcome::kForbidden:
    case Outcome::kCollision:
      r.reward = o.illegal_reward;
      r.terminal = true;
      break;
    case Outcome::kGoal:
      r.reward = o.goal_reward;
      r.terminal = true;
      break;
    default:
      r.reward = o.step_reward;
      r.terminal = false;
  }
  return r;
}

StateIndex randomStartState(const Task& task, TaskData& data, std::mt19937_64& rng) {
  const StateSpace& space = task.space();
  for (int attempt = 0; attempt < 1000; ++attempt) {
    for (int d = 0; d < space.dimensionCount(); ++d) {
      const Dimension& dim = space.dimension(d);
      int lo = dim.forbidden_ends ? 1 : 0, hi = dim.forbidden_ends ? dim.count - 2 : dim.count - 1;
      if (dim.kind == DimensionKind::kWalk) hi = task.goalWalkIndex() - 1;
      if (dim.kind == DimensionKind::kEvent) hi = 0;
      data.coords[d] = std::uniform_int_distribution<int>(lo, std::max(lo, hi))(rng);
    }
    const StateIndex s = space.pack(data.coords);
    if (memoised(task, data, s, false) == Outcome::kFree) return s;
  }
  return task.startState();
}
}  // namespace kine::learn
