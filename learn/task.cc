#include "learn/task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kine/rig/biped_names.h"
#include "learn/perform.h"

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

// The largest distance between corresponding corners of a box in two placements: how far its
// farthest-moving point went (a rigid move is affine, so that point is a corner).
float cornerTravel(const Obb& a, const Obb& b) {
  float travel = 0.0f;
  for (int c = 0; c < 8; ++c) {
    glm::vec3 pa = a.center, pb = b.center;
    for (int i = 0; i < 3; ++i) {
      const float sign = (c >> i) & 1 ? 1.0f : -1.0f;
      pa += a.axes[i] * (sign * a.half_extents[i]);
      pb += b.axes[i] * (sign * b.half_extents[i]);
    }
    travel = std::max(travel, glm::distance(pa, pb));
  }
  return travel;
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

  legs_[0] = legChain(skeleton_, Side::kLeft, o.root_name);
  legs_[1] = legChain(skeleton_, Side::kRight, o.root_name);
  measureReach();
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
  measureWalk();
}

void Task::measureWalk() {
  // The baked step cycle, forward and back, either foot leading, from the start (the arms ride
  // along with the root, whatever their pose): how far each box's points move between fine
  // samples, per unit of the step's time, with a margin for what falls between them; and near
  // the ends, where the knees bend from straight (no speed bounds that), how far each box gets
  // from the end's pose within 2^-5 ... 2^-12 of it.
  const std::size_t boxes = world_.bodyBoxes().size();
  constexpr int kPerBin = 8, kEndSamples = 128;  // the end tables sample [0, 2^-5] every 2^-12
  const int samples = kWalkSpeedBins * kPerBin;
  walk_speed_.assign(4 * kWalkSpeedBins * boxes, 0.0f);
  walk_end_.assign(4 * 2 * kWalkEndLevels * boxes, 0.0f);
  Pose pose(skeleton_);
  CollisionState cs(world_);
  std::vector<Obb> last, end;
  std::vector<float> far(boxes, 0.0f);
  const TwoBoneChain (&legs)[2] = legs_;
  poseFor(-1, pose);
  const glm::vec3 feet[2] = {pose.world[legs[0].end].translation, pose.world[legs[1].end].translation};
  auto frame = [&](float d, int lead, float u) {
    const StepFrame f = stepFrame(root_start_, d, feet, lead, u, kStepPelvisDropM, kStepHeightM);
    poseFor(-1, pose);
    pose.local_translations[0] = f.root;
    forwardKinematics(skeleton_, pose);
    placeFeet(skeleton_, pose, legs, f.feet);
    updateBodyBoxes(world_, pose, cs);
  };
  for (int combo = 0; combo < 4; ++combo) {
    const float d = combo >= 2 ? -options_.walk_step_m : options_.walk_step_m;
    const int lead = combo % 2;
    float* speed = &walk_speed_[static_cast<std::size_t>(combo) * kWalkSpeedBins * boxes];
    for (int k = 0; k <= samples; ++k) {
      frame(d, lead, static_cast<float>(k) / samples);
      if (k > 0) {
        float* bin = speed + static_cast<std::size_t>((k - 1) / kPerBin) * boxes;
        for (std::size_t b = 0; b < boxes; ++b) bin[b] = std::max(bin[b], 1.5f * samples * cornerTravel(last[b], cs.body[b]));
      }
      last = cs.body;
    }
    for (int side = 0; side < 2; ++side) {
      float* table = &walk_end_[(static_cast<std::size_t>(combo) * 2 + side) * kWalkEndLevels * boxes];
      frame(d, lead, side == 0 ? 0.0f : 1.0f);
      end = cs.body;
      std::fill(far.begin(), far.end(), 0.0f);
      for (int j = 1; j <= kEndSamples; ++j) {
        const float w = static_cast<float>(j) / (kEndSamples << 5);
        frame(d, lead, side == 0 ? w : 1.0f - w);
        for (std::size_t b = 0; b < boxes; ++b) far[b] = std::max(far[b], cornerTravel(end[b], cs.body[b]));
        // Level k covers the widths up to 2^-(5+k): the samples j <= 128 >> k.
        for (int k = 0; k < kWalkEndLevels; ++k) {
          if (j != (kEndSamples >> k)) continue;
          for (std::size_t b = 0; b < boxes; ++b) table[static_cast<std::size_t>(k) * boxes + b] = 1.2f * far[b] + 0.0005f;
        }
      }
    }
  }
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

std::string Task::stepNote(EventStage was, EventStage is) const {
  return was == EventStage::kBefore && is != EventStage::kBefore ? " (" + eventName() + ")" : std::string();
}

Task::EventWordRead Task::readEventWord(EventStage was, const std::string& word, bool start) const {
  const std::string before = eventWord(EventStage::kBefore, EventStage::kBefore, start);
  const std::string happens = eventWord(EventStage::kBefore, EventStage::kAfter, false);
  const std::string after = eventWord(EventStage::kAfter, EventStage::kAfter, false);
  EventWordRead r;
  if (start) {
    r.expected = "\"" + before + "\"";
    r.ok = word == before;
    return r;
  }
  if (was == EventStage::kBefore && word != before && word != happens) {
    r.expected = "\"" + before + "\" or \"" + happens + "\"";
    return r;
  }
  if (was != EventStage::kBefore && word != after) {
    r.expected = "\"" + after + "\" once it has happened";
    return r;
  }
  r.ok = true;
  r.stage = word != before ? EventStage::kAfter : EventStage::kBefore;
  return r;
}

int Task::palmGridPoint(StateIndex state) const {
  const int n = options_.palm_grid;
  return space_.coordinate(state, palm_dim_) + n * (space_.coordinate(state, palm_dim_ + 1) + n * space_.coordinate(state, palm_dim_ + 2));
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
    const int p = palmGridPoint(state);
    const float* cached = &ik_angles_[static_cast<std::size_t>(p) * 4];
    std::copy(cached, cached + 3, upper);
    middle = cached[3];
  }
}

glm::vec3 Task::rootPosition(StateIndex state) const {
  if (state < 0) return root_start_;
  return root_start_ + glm::vec3(0.0f, 0.0f, static_cast<float>(space_.dimension(walk_dim_).value(space_.coordinate(state, walk_dim_))));
}

void Task::placeArms(Pose& pose, const Angles& acting, const Angles* other, const glm::vec3& root) const {
  setRestPose(skeleton_, pose);
  if (other) {
    const TwoBoneChain& c = other_arm_;
    pose.local_rotations[c.upper] = dofRotation(skeleton_, c.upper, std::span<const float>(other->upper, skeleton_.dofs(c.upper).size()));
    pose.local_rotations[c.middle] = dofRotation(skeleton_, c.middle, std::span<const float>(&other->middle, 1));
    pose.local_rotations[c.end] = dofRotation(skeleton_, c.end, std::span<const float>(other->hand, skeleton_.dofs(c.end).size()));
  } else {
    // The other arm hangs relaxed.
    float otherUpper[3], otherMiddle, otherHand[3];
    chainAngles(-1, other_arm_, abduction_other_, otherUpper, otherMiddle, otherHand);
    pose.local_rotations[other_upper_arm_] =
        dofRotation(skeleton_, other_upper_arm_, std::span<const float>(otherUpper, skeleton_.dofs(other_upper_arm_).size()));
  }
  pose.local_rotations[arm_.upper] = dofRotation(skeleton_, arm_.upper, std::span<const float>(acting.upper, skeleton_.dofs(arm_.upper).size()));
  pose.local_rotations[arm_.middle] = dofRotation(skeleton_, arm_.middle, std::span<const float>(&acting.middle, 1));
  pose.local_rotations[arm_.end] = dofRotation(skeleton_, arm_.end, std::span<const float>(acting.hand, skeleton_.dofs(arm_.end).size()));
  pose.local_translations[0] = root;
  forwardKinematics(skeleton_, pose);
}

bool Task::poseFor(StateIndex state, Pose& pose) const {
  Angles acting, other;
  armAngles(state, acting.upper, acting.middle, acting.hand);
  if (options_.both_arms) otherArmAngles(state, other.upper, other.middle, other.hand);
  bool legal = true;
  if (state >= 0 && palm_dim_ >= 0) {
    const int p = palmGridPoint(state);
    legal = ik_reachable_[p] != 0;
  }
  placeArms(pose, acting, options_.both_arms ? &other : nullptr, rootPosition(state));
  return legal;
}

namespace {
void mixAngles(const float* a, const float* b, int n, float t, float* out) {
  for (int k = 0; k < n; ++k) out[k] = a[k] + (b[k] - a[k]) * t;
}
float angleChange(const float* a, const float* b, int n) {
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) sum += std::fabs(b[k] - a[k]);
  return sum;
}
}  // namespace

bool Task::poseBetween(StateIndex from, StateIndex to, float t, Pose& pose) const {
  // The ends' legality (an IK grid point the arm cannot reach) as poseFor says it.
  bool legal = true;
  if (palm_dim_ >= 0) {
    for (StateIndex s : {from, to}) legal = legal && ik_reachable_[palmGridPoint(s)] != 0;
  }
  Angles a0, a1, acting, o0, o1, other;
  armAngles(from, a0.upper, a0.middle, a0.hand);
  armAngles(to, a1.upper, a1.middle, a1.hand);
  mixAngles(a0.upper, a1.upper, 3, t, acting.upper);
  mixAngles(&a0.middle, &a1.middle, 1, t, &acting.middle);
  mixAngles(a0.hand, a1.hand, 3, t, acting.hand);
  if (options_.both_arms) {
    otherArmAngles(from, o0.upper, o0.middle, o0.hand);
    otherArmAngles(to, o1.upper, o1.middle, o1.hand);
    mixAngles(o0.upper, o1.upper, 3, t, other.upper);
    mixAngles(&o0.middle, &o1.middle, 1, t, &other.middle);
    mixAngles(o0.hand, o1.hand, 3, t, other.hand);
  }
  const glm::vec3 r0 = rootPosition(from), r1 = rootPosition(to);
  placeArms(pose, acting, options_.both_arms ? &other : nullptr, r0 + (r1 - r0) * t);
  return legal;
}

void Task::poseTowardHanging(StateIndex state, float t, Pose& pose) const {
  Angles a0, a1, acting, other;
  armAngles(state, a0.upper, a0.middle, a0.hand);
  armAngles(-1, a1.upper, a1.middle, a1.hand);
  mixAngles(a0.upper, a1.upper, 3, t, acting.upper);
  mixAngles(&a0.middle, &a1.middle, 1, t, &acting.middle);
  mixAngles(a0.hand, a1.hand, 3, t, acting.hand);
  if (options_.both_arms) otherArmAngles(state, other.upper, other.middle, other.hand);
  placeArms(pose, acting, options_.both_arms ? &other : nullptr, rootPosition(state));
}

float Task::moveSpeeds(StateIndex from, StateIndex to, std::vector<float>& speed) const {
  // A joint turning by angles of its DOFs turns by at most their sum (the axes compose), so a
  // point below it moves at most that times its distance from the joint; the root's move adds.
  const float root = glm::length(rootPosition(to) - rootPosition(from));
  speed.assign(world_.bodyBoxes().size(), root);
  float fastest = root;
  for (int c = 0; c < (options_.both_arms ? 2 : 1); ++c) {
    Angles a0, a1;
    if (c == 0) {
      armAngles(from, a0.upper, a0.middle, a0.hand);
      armAngles(to, a1.upper, a1.middle, a1.hand);
    } else {
      otherArmAngles(from, a0.upper, a0.middle, a0.hand);
      otherArmAngles(to, a1.upper, a1.middle, a1.hand);
    }
    const float turn[3] = {angleChange(a0.upper, a1.upper, 3), std::fabs(a1.middle - a0.middle), angleChange(a0.hand, a1.hand, 3)};
    for (std::size_t b = 0; b < speed.size(); ++b) {
      for (int k = 0; k < 3; ++k) speed[b] += turn[k] * reach_[c][k][b];
      fastest = std::max(fastest, speed[b]);
    }
  }
  return fastest;
}

int Task::leadFoot(const glm::vec3& root) const {
  const long i = std::lround((root.z - root_start_.z) / options_.walk_step_m);
  return static_cast<int>(((i % 2) + 2) % 2);
}

void Task::measureReach() {
  // Each arm joint's reach to each box below it: the farthest any point of the box can be from
  // the joint, along the chain (the bones' lengths) and across the box (its corner farthest
  // from its own joint), at rest.
  const Pose rest(skeleton_);
  CollisionState cs(world_);
  updateBodyBoxes(world_, rest, cs);
  const TwoBoneChain* chains[2] = {&arm_, &other_arm_};
  for (int c = 0; c < 2; ++c) {
    const int joints[3] = {chains[c]->upper, chains[c]->middle, chains[c]->end};
    for (int k = 0; k < 3; ++k) {
      std::vector<float>& r = reach_[c][k];
      r.assign(cs.body.size(), 0.0f);
      for (std::size_t b = 0; b < cs.body.size(); ++b) {
        const int jb = world_.bodyBoxes()[b].joint;
        float along = 0.0f;
        int j = jb;
        for (; j >= 0 && j != joints[k]; j = skeleton_.parent(j)) along += glm::length(skeleton_.restOffset(j));
        if (j != joints[k]) continue;
        const Obb& box = cs.body[b];
        r[b] = along + glm::distance(box.center, rest.world[jb].translation) + glm::length(box.half_extents);
      }
    }
  }
}

TaskData::TaskData(const Task& task)
    : pose(task.skeleton()),
      before(task.world()),
      after(task.world()),
      moving(task.world()),
      memo(task.stateCount() * 2),
      // Few of the (state, action) pairs are ever tried: dense only while small.
      move_memo(task.stateCount() * 2 * (task.actionCount() + 1), StateIndex{1} << 22),
      coords(task.space().dimensionCount(), 0),
      box_speed(task.world().bodyBoxes().size(), 0.0f),
      rotations(task.skeleton().jointCount()) {
  before.body_body = false;
  after.body_body = false;
  moving.body_body = false;
  task.prepare(*this);
}

Outcome evaluateState(const Task& task, TaskData& data, StateIndex state, bool event) {
  ++data.evaluations;
  return task.evaluate(data, state, event);
}

Outcome memoisedState(const Task& task, TaskData& data, StateIndex state, bool event) {
  const StateIndex index = (event ? task.stateCount() : 0) + state;
  Outcome o = data.memo.get(index);
  if (o == Outcome::kUnknown) {
    o = evaluateState(task, data, state, event);
    data.memo.set(index, o);
  }
  return o;
}

Outcome Task::evaluateMove(TaskData& data, StateIndex from, int action, bool event) const {
  if (action == kEventPlay) return evaluateEventPlay(data, from);
  const TaskAction& a = actions_[action];
  if (a.dimension == event_dim_) return Outcome::kFree;  // the event action: its frames are the bake's (the hand closing)
  const int c = space_.coordinate(from, a.dimension) + a.delta;
  if (c < 0 || c >= space_.dimension(a.dimension).count) return Outcome::kFree;  // no move: step() says why
  const StateIndex to = space_.moved(from, a.dimension, a.delta);
  if (space_.forbidden(from) || space_.forbidden(to)) return Outcome::kFree;
  if (playsOwnMove(from, to)) return evaluateOwnMove(data, from, to, action);
  // The move that ends touching may meet what it touches before it ends (the palm the knob and
  // its panel): the bake plays it so.
  const bool touchEnd = !event && memoisedState(*this, data, to, false) == Outcome::kTouch;
  if (a.dimension != walk_dim_) {
    const float fastest = moveSpeeds(from, to, data.box_speed);
    const bool clear = sweptClear(
        [&](float t, float h) {
          poseBetween(from, to, t, data.pose);
          return frameClear(data, h, event, touchEnd);
        },
        fastest);
    return clear ? Outcome::kFree : Outcome::kCollision;
  }
  // A walking step as the bake plays it: the hips sinking, the feet swinging, the foot the
  // route's position gives leading.
  const TwoBoneChain (&legs)[2] = legs_;
  poseFor(from, data.pose);
  const glm::vec3 feet[2] = {data.pose.world[legs[0].end].translation, data.pose.world[legs[1].end].translation};
  data.rotations = data.pose.local_rotations;  // the state's pose, the legs at rest: each frame starts from it
  const glm::vec3 r0 = rootPosition(from);
  const float d = rootPosition(to).z - r0.z;
  const int lead = leadFoot(r0);
  const std::size_t boxes = data.box_speed.size();
  const int combo = (d < 0.0f ? 2 : 0) + lead;
  const float* speeds = &walk_speed_[static_cast<std::size_t>(combo) * kWalkSpeedBins * boxes];
  auto clearAt = [&](float u, float h) {
    const StepFrame f = stepFrame(r0, d, feet, lead, u, kStepPelvisDropM, kStepHeightM);
    std::copy(data.rotations.begin(), data.rotations.end(), data.pose.local_rotations.begin());
    data.pose.local_translations[0] = f.root;
    forwardKinematics(skeleton_, data.pose);
    placeFeet(skeleton_, data.pose, legs, f.feet);
    return frameClear(data, h, event, touchEnd);
  };
  constexpr float kEndWidth = 1.0f / 32.0f;  // one bin
  const bool clear = sweptClear(
      [&](float a, float b) {
        const float width = b - a;
        if ((a == 0.0f || b == 1.0f) && width <= kEndWidth * 1.0001f) {
          // At an end: its pose, each box grown by how far it gets from there within the interval.
          const int level = std::clamp(static_cast<int>(std::lround(std::log2(kEndWidth / width))), 0, kWalkEndLevels - 1);
          const int side = a == 0.0f ? 0 : 1;
          std::copy_n(&walk_end_[((static_cast<std::size_t>(combo) * 2 + side) * kWalkEndLevels + level) * boxes], boxes, data.box_speed.begin());
          return clearAt(side == 0 ? 0.0f : 1.0f, 1.0f);
        }
        // Each box's speed: the fastest of the bins the interval meets.
        const int lo = std::clamp(static_cast<int>(std::floor(a * kWalkSpeedBins)), 0, kWalkSpeedBins - 1);
        const int hi = std::clamp(static_cast<int>(std::ceil(b * kWalkSpeedBins)) - 1, lo, kWalkSpeedBins - 1);
        std::copy_n(speeds + static_cast<std::size_t>(lo) * boxes, boxes, data.box_speed.begin());
        for (int bin = lo + 1; bin <= hi; ++bin) {
          const float* v = speeds + static_cast<std::size_t>(bin) * boxes;
          for (std::size_t k = 0; k < boxes; ++k) data.box_speed[k] = std::max(data.box_speed[k], v[k]);
        }
        return clearAt(0.5f * (a + b), 0.5f * width);
      },
      [&](float u) { return clearAt(u, 0.0f); }, 1.0f / 4096.0f, {kEndWidth, 1.0f - kEndWidth});
  return clear ? Outcome::kFree : Outcome::kCollision;
}

void growBodyBoxes(CollisionState& state, const std::vector<float>& speed, float h) {
  if (h <= 0.0f) return;
  for (std::size_t b = 0; b < state.body.size(); ++b) state.body[b].half_extents += glm::vec3(h * speed[b]);
}

bool moveCollides(const Task& task, TaskData& data, StateIndex from, int action, bool event) {
  if (!task.options().check_frames) return false;
  const StateIndex slot = action == Task::kEventPlay ? task.actionCount() : action;
  const StateIndex index = ((event ? task.stateCount() : 0) + from) * (task.actionCount() + 1) + slot;
  Outcome o = data.move_memo.get(index);
  if (o == Outcome::kUnknown) {
    o = task.evaluateMove(data, from, action, event);
    data.move_memo.set(index, o);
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
    if (memoisedState(task, data, state, false) != Outcome::kTouch) return illegal(Outcome::kForbidden);
    // The hand closing on the object as the bake plays it, clear of everything else.
    if (moveCollides(task, data, state, Task::kEventPlay, false)) return illegal(Outcome::kCollision);
    data.event = true;
    r.event = true;
    r.outcome = memoisedState(task, data, r.next, true);
  } else {
    r.outcome = memoisedState(task, data, r.next, event);
    // Every frame the bake plays between the two states (the arm's move, the walking step with
    // its sinking hips and swinging feet) clear of the scene: a thin body must not slip through
    // the closed door, nor a finger through the wall.
    const bool legal = r.outcome != Outcome::kForbidden && r.outcome != Outcome::kCollision;
    if (legal && moveCollides(task, data, state, action, event)) return illegal(Outcome::kCollision);
    if (r.outcome == Outcome::kTouch && !event && task.eventOnTouch()) {
      // The palm on the knob unlatches the door; it swings away past the body, which must be
      // clear of it all the way and once it is open.
      if (moveCollides(task, data, r.next, Task::kEventPlay, false)) return illegal(Outcome::kCollision);
      data.event = true;
      r.event = true;
      if (task.eventDimension() >= 0) r.next = space.moved(r.next, task.eventDimension(), +1);
      r.outcome = memoisedState(task, data, r.next, true);
    }
    if (r.outcome == Outcome::kRelease) {
      // A pulled door the hand lets go of once the rest of its swing is clear: it swings open.
      r.next = space.moved(r.next, task.eventDimension(), +1);
      r.outcome = memoisedState(task, data, r.next, true);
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
    if (memoisedState(task, data, s, false) == Outcome::kFree) return s;
  }
  return task.startState();
}
}  // namespace kine::learn
