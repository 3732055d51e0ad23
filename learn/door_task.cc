#include "learn/door_task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

#include "kine/ik.h"
#include "learn/body_grid.h"
#include "learn/perform.h"

namespace kine::learn {

namespace {
constexpr float kPi = 3.14159265358979323846f;
std::string metres(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}
}  // namespace

void validate(const DoorTaskOptions& options, const DoorSceneOptions& scene) { validate(options, scene.max_open_degrees); }

DoorTask::DoorTask(const Skeleton& skeleton, const DoorTaskOptions& options, const DoorSceneOptions& sceneOptions)
    : Task(skeleton, options, makeDoorScene(sceneOptions), sceneOptions.max_open_degrees) {
  const DoorTaskOptions& o = options_;
  knob_ = world_.scene().findObject("knob");
  door_ = world_.scene().findObject("door");
  pulled_ = sceneOptions.swing_toward;
  if (pulled_ && o.both_arms) {
    throw std::invalid_argument("both_arms (--arm both): expected a door that swings away; one that swings toward the character is pulled open with one hand");
  }
  // Holding the knob, the wrist stands in front of it, the hand reaching it.
  grip_ = glm::vec3(0.0f, 0.0f, -(0.5f * sceneOptions.knob_size + 0.05f));
  buildContactRules();
  holding_arm_ = boxesBelow(arm_.upper);
  // How far the door's farthest point is from its hinge: how fast it moves as the door turns.
  {
    const SceneHinge& h = world_.scene().hinges[0];
    for (int object : {door_, knob_}) {
      const Obb& b = world_.scene().objects[object].box;
      const glm::vec3 v = b.center - h.pivot;
      hinge_reach_ = std::max(hinge_reach_, glm::length(v - h.axis * glm::dot(v, h.axis)) + glm::length(b.half_extents));
    }
  }

  // What passing the wall means: the character's centre past the wall's far face by the depth
  // of the body behind the centre.
  const Obb wall = world_.scene().objects[world_.scene().findObject("wall left")].box;
  wall_far_z_ = wall.center.z + wall.half_extents.z;
  // Without a goal region, the goal is through the last doorway: past the far face of the
  // farthest wall ahead (the door's, or one of the scene's walls).
  float passZ = wall_far_z_;
  for (const SceneWall& w : sceneOptions.walls) passZ = std::max(passZ, w.distance + w.thickness);
  // The route: positions behind the start, the start, and walk_ahead positions ahead (the
  // doorway, through, beyond). Ahead of the start by default are as many as passing the wall
  // takes, and one more (at least 3: the paper's room); the positions behind stay.
  // With a goal region, its near side.
  const std::optional<Obb> goal = inCharacterFrame(sceneOptions).goal;  // in the character's frame
  float goalNear = 0.0f;
  if (goal) {
    float reach = 0.0f;
    for (int i = 0; i < 3; ++i) reach += std::fabs(goal->axes[i].z) * goal->half_extents[i];
    goalNear = goal->center.z - reach;
    if (goalNear < wall_far_z_) {
      throw std::invalid_argument("door scene goal: expected the region beyond the wall (from z = " + metres(wall_far_z_) +
                                  " on), found it from z = " + metres(goalNear));
    }
  }
  if (o.walk_ahead == 0) {
    const float pass = (passZ + back_margin_ - root_start_.z) / o.walk_step_m;
    int steps = std::max(0, static_cast<int>(std::floor(pass + 1e-4f)) + 1);
    // With a goal region: as far as the first position inside it (its near side, rounded up).
    if (goal) steps = std::max(steps, static_cast<int>(std::ceil((goalNear - root_start_.z) / o.walk_step_m - 1e-4f)));
    options_.walk_ahead = std::max(3, steps + 1);
    if (options.walk_positions == 0) options_.walk_positions += options_.walk_ahead - 3;
  }
  if (o.walk_positions > 64) {
    throw std::invalid_argument(std::string(goal ? "door scene goal: the region is" : "door scene: the wall is") + " too far ahead (" +
                                std::to_string(o.walk_positions) + " walking positions needed, at most 64): bring it nearer or take longer steps");
  }
  if (o.walk_ahead >= o.walk_positions) {
    throw std::invalid_argument("walk_ahead: expected fewer than the " + std::to_string(o.walk_positions) + " walking positions, got " +
                                std::to_string(o.walk_ahead));
  }
  const int W = o.walk_positions;
  if (pulled_) options_.door = DoorModel::kMarkov;  // closed, held, open: in the state
  buildSpace(W, W - 1 - o.walk_ahead, o.door == DoorModel::kMarkov ? "door" : "", "", pulled_ ? 3 : 2);

  goal_walk_ = -1;
  for (int i = start_walk_; i < W && goal_walk_ < 0; ++i) {
    const glm::vec3 root = root_start_ + glm::vec3(0.0f, 0.0f, static_cast<float>(space_.dimension(walkDimension()).value(i)));
    if (root.z - back_margin_ <= (goal ? wall_far_z_ : passZ)) continue;
    // In the goal region: the root's point on the floor, at the region's height.
    if (goal && !contains(*goal, glm::vec3(root.x, goal->center.y, root.z), 1e-4f)) continue;
    goal_walk_ = i;
  }
  if (goal_walk_ < 0) {
    throw std::invalid_argument(goal ? "door scene goal: expected the character's way (x = " + metres(root_start_.x) + ", a position every " +
                                           metres(o.walk_step_m) + ") to pass through the region, found no position inside it"
                                     : "door task: the route ends before the character is through the door");
  }
  // The obstacles come last, after the door's objects and the walls.
  checkStartClear(rules_[static_cast<int>(DoorPhase::kClosed)], "door scene", static_cast<int>(world_.scene().objects.size() - sceneOptions.obstacles.size()));
}

void DoorTask::buildContactRules() {
  for (ContactRules& r : rules_) r = obstacleRules(world_);
  // Closed: the palm within the grasp margin of the knob touches it (the fingers close the
  // rest) and may rest on the panel while it does: a hand on a knob touches the door too.
  ObjectRule& knob = rules_[static_cast<int>(DoorPhase::kClosed)].objects[knob_];
  knob.role = ContactRole::kSensor;
  knob.bodies = palm_box_;
  knob.margin = options_.grasp_margin_m;
  ObjectRule& door = rules_[static_cast<int>(DoorPhase::kClosed)].objects[door_];
  door.bodies = palm_box_;
  door.only_while_sensing = knob_;
  // A walking step with the door closed: the knob is a target, not an obstacle, and the palm
  // may rest on the panel.
  rules_[static_cast<int>(DoorPhase::kClosedSweep)].objects[knob_].role = ContactRole::kIgnored;
  rules_[static_cast<int>(DoorPhase::kClosedSweep)].objects[door_].bodies = palm_box_;
  // Swinging: the palm goes with the knob and the panel.
  rules_[static_cast<int>(DoorPhase::kSwinging)].objects[knob_].bodies = palm_box_;
  rules_[static_cast<int>(DoorPhase::kSwinging)].objects[door_].bodies = palm_box_;
  // Held (a pulled door): the hand on the knob, the forearm along it may rest on the knob and the panel.
  const std::vector<unsigned char> forearm = boxesBelow(arm_.middle);
  rules_[static_cast<int>(DoorPhase::kHeld)].objects[knob_].bodies = forearm;
  rules_[static_cast<int>(DoorPhase::kHeld)].objects[door_].bodies = forearm;
  for (const ContactRules& r : rules_) validate(world_, r);
  knob_bit_ = std::uint64_t{1} << sensorBit(rules_[static_cast<int>(DoorPhase::kClosed)], knob_);
}

glm::vec3 DoorTask::knobPosition() const { return world_.scene().objects[knob_].box.center; }

float DoorTask::doorOpenRadians() const { return static_cast<float>(static_cast<double>(options_.open_degrees) * kPi / 180.0); }

void DoorTask::prepare(TaskData& data) const {
  data.after.hinge_angles[0] = doorOpenRadians();
  updateSceneBoxes(world_, data.after);
}

int DoorTask::doorLevel(StateIndex state) const {
  return doorDimension() >= 0 ? space_.coordinate(state, doorDimension()) : 0;
}

float DoorTask::heldAngle(const Pose& pose, const glm::vec3* wristGrip) const {
  const SceneHinge& h = world_.scene().hinges[0];
  // The angle about the hinge from where the wrist holds the knob of the closed door to the
  // wrist, in the plane of the swing: holding the knob at an angle gives that angle back.
  const glm::vec3 held0 = knobPosition() + (wristGrip ? *wristGrip : grip_) - h.pivot;
  const glm::vec3 v0 = held0 - h.axis * glm::dot(held0, h.axis);
  const glm::vec3 wrist = pose.world[arm_.end].translation - h.pivot;
  const glm::vec3 v = wrist - h.axis * glm::dot(wrist, h.axis);
  const float angle = std::atan2(glm::dot(h.axis, glm::cross(v0, v)), glm::dot(v0, v));
  return std::clamp(angle, 0.0f, doorOpenRadians());
}

bool DoorTask::holdDoor(Pose& pose, float& radians) const {
  radians = heldAngle(pose);
  return holdDoorAt(pose, radians);
}

bool DoorTask::holdDoorAt(Pose& pose, float radians, float reach, const glm::vec3* wristGrip) const {
  const SceneHinge& h = world_.scene().hinges[0];
  const glm::vec3 knob0 = knobPosition() - h.pivot;
  const glm::quat turn = glm::angleAxis(radians, h.axis);
  const glm::vec3 grip = h.pivot + turn * (knob0 + (wristGrip ? *wristGrip : grip_));
  const glm::vec3 target = reach >= 1.0f ? grip : pose.world[arm_.end].translation + (grip - pose.world[arm_.end].translation) * reach;
  // The elbow keeps its side: the pole is where it points in `pose` (out and down if straight).
  const glm::vec3 shoulder = pose.world[arm_.upper].translation, elbow = pose.world[arm_.middle].translation;
  const glm::vec3 line = pose.world[arm_.end].translation - shoulder;
  glm::vec3 pole = (elbow - shoulder) - line * (glm::dot(elbow - shoulder, line) / std::max(glm::dot(line, line), 1e-12f));
  if (glm::dot(pole, pole) < 1e-6f) pole = glm::vec3(options_.arm == Side::kLeft ? 1.0f : -1.0f, -1.0f, 0.0f);
  const IkResult r = solveTwoBoneIk(skeleton_, pose, arm_, target, pole);
  return r.residual <= options_.grasp_margin_m;
}

bool DoorTask::swingClear(Pose& pose, CollisionState& cs, const glm::vec3& root, float radians) const {
  poseFor(-1, pose);
  pose.local_translations[0] = root;
  forwardKinematics(skeleton_, pose);
  updateBodyBoxes(world_, pose, cs);
  const float open = doorOpenRadians();
  const int samples = std::max(1, static_cast<int>(std::ceil((open - radians) / (5.0f * kPi / 180.0f))));
  for (int k = 1; k <= samples; ++k) {
    if (!doorClearOf(cs, radians + (open - radians) * static_cast<float>(k) / static_cast<float>(samples))) return false;
  }
  return true;
}

bool DoorTask::doorClearOf(const CollisionState& cs, float radians, const std::vector<unsigned char>* except) const {
  const float angles[1] = {radians};
  for (int object : {door_, knob_}) {
    const Obb box = worldBox(world_.scene(), object, std::span<const float>(angles, 1));
    for (std::size_t b = 0; b < cs.body.size(); ++b) {
      if (!(except && (*except)[b]) && overlaps(box, cs.body[b])) return false;
    }
  }
  return true;
}

Outcome DoorTask::evaluate(TaskData& data, StateIndex state, bool doorOpen) const {
  if (space_.forbidden(state)) return Outcome::kForbidden;
  if (!poseFor(state, data.pose)) return Outcome::kForbidden;
  if (pulled_ && doorLevel(state) == 1) {
    // Held: the arm on the knob, the door where the hand has pulled it. The body holding it
    // stays on this side of the door's plane (so a step cannot slip it through the door).
    if (rootPosition(state).z >= world_.scene().hinges[0].pivot.z) return Outcome::kForbidden;
    float angle = 0.0f;
    if (!holdDoor(data.pose, angle)) return Outcome::kForbidden;
    CollisionState& cs = data.moving;
    cs.hinge_angles[0] = angle;
    updateSceneBoxes(world_, cs);
    updateBodyBoxes(world_, data.pose, cs);
    if (queryContacts(world_, cs, contactRules(DoorPhase::kHeld)).collision) return Outcome::kCollision;
    return swingClear(data.pose, cs, rootPosition(state), angle) ? Outcome::kRelease : Outcome::kFree;
  }
  CollisionState& cs = doorOpen ? data.after : data.before;
  updateBodyBoxes(world_, data.pose, cs);
  // The door's rules (contactRules): closed, the knob is a target for the palm, which may rest
  // on the panel while it touches the knob; once open the knob is part of the door. Anything
  // else touching the scene is a collision.
  const ContactReport r = queryContacts(world_, cs, contactRules(doorOpen ? DoorPhase::kOpen : DoorPhase::kClosed));
  if (r.collision) return Outcome::kCollision;
  const bool touch = !doorOpen && (r.sensed & knob_bit_) != 0;
  if (space_.coordinate(state, walkDimension()) >= goal_walk_) return Outcome::kGoal;
  return touch ? Outcome::kTouch : Outcome::kFree;
}

float DoorTask::holdFrame(Pose& pose, CollisionState& cs, const glm::vec3& wristGrip, float hold, float previous, float fixed) const {
  float angle = fixed;
  if (angle < 0.0f) {
    angle = heldAngle(pose, &wristGrip);  // the angle the hand has pulled the door to
    // Between two states the door comes only as far as the body lets it (a foot still planted
    // where the door swings): the largest angle toward that clears it, by bisection.
    if (angle > previous) {
      updateBodyBoxes(world_, pose, cs);
      auto clear = [&](float a) { return doorClearOf(cs, a, &holding_arm_); };
      if (!clear(angle)) {
        float lo = previous, hi = angle;
        for (int i = 0; i < 12; ++i) (clear(0.5f * (lo + hi)) ? lo : hi) = 0.5f * (lo + hi);
        angle = lo;
      }
    }
  }
  holdDoorAt(pose, angle, hold, &wristGrip);
  return angle;
}

bool DoorTask::playsOwnMove(StateIndex from, StateIndex to) const { return pulled_ && (doorLevel(from) == 1 || doorLevel(to) == 1); }

Outcome DoorTask::evaluateOwnMove(TaskData& data, StateIndex from, StateIndex to, int action) const {
  // Both ends legal, or the move is not made (step() says why).
  if (memoisedState(*this, data, from, true) == Outcome::kForbidden) return Outcome::kFree;
  const Outcome end = memoisedState(*this, data, to, true);
  if (end == Outcome::kForbidden || end == Outcome::kCollision) return Outcome::kFree;
  // The held state the touch enters (its closed twin touches the knob): the first held move
  // blends the wrist from where the touch left it to the grip.
  const bool touched = memoisedState(*this, data, space_.moved(from, doorDimension(), -1), false) == Outcome::kTouch;
  const Dimension& dim = space_.dimension(actions_[action].dimension);
  const int frames = moveFrames(dim.kind, dim.step, kBakeFps, kJointStepSeconds, kPalmStepSeconds, kWalkStepSeconds);
  const bool walk = dim.kind == DimensionKind::kWalk;
  const glm::vec3 r0 = rootPosition(from);
  const float d = rootPosition(to).z - r0.z;
  const int lead = leadFoot(r0);
  CollisionState& cs = data.moving;
  for (int variant = touched ? 0 : 1; variant < 2; ++variant) {
    const bool blend = variant == 0;
    poseFor(from, data.pose);
    data.rotations = data.pose.local_rotations;
    const glm::vec3 feet[2] = {data.pose.world[legs_[0].end].translation, data.pose.world[legs_[1].end].translation};
    const glm::vec3 touchGrip = data.pose.world[arm_.end].translation - knobPosition();
    float previous = blend ? 0.0f : heldAngle(data.pose, &grip_);
    glm::vec3 wristGrip = grip_;
    for (int k = 1; k <= frames; ++k) {
      const float u = static_cast<float>(k) / static_cast<float>(frames);
      wristGrip = blend ? touchGrip + (grip_ - touchGrip) * ease(u) : grip_;
      if (walk) {
        // Stepping back holding the door, the feet step first and the body follows, pulling.
        const StepFrame f = stepFrame(r0, d, feet, lead, u, kStepPelvisDropM, kStepHeightM, d < 0.0f);
        std::copy(data.rotations.begin(), data.rotations.end(), data.pose.local_rotations.begin());
        data.pose.local_translations[0] = f.root;
        forwardKinematics(skeleton_, data.pose);
        placeFeet(skeleton_, data.pose, legs_, f.feet);
      } else {
        poseBetween(from, to, ease(u), data.pose);
      }
      previous = holdFrame(data.pose, cs, wristGrip, 1.0f, previous);
      cs.hinge_angles[0] = previous;
      updateSceneBoxes(world_, cs);
      updateBodyBoxes(world_, data.pose, cs);
      if (queryContacts(world_, cs, contactRules(DoorPhase::kHeld)).collision) return Outcome::kCollision;
    }
    if (end == Outcome::kRelease && !letGoClear(data, to, previous, wristGrip)) return Outcome::kCollision;
  }
  return Outcome::kFree;
}

bool DoorTask::letGoClear(TaskData& data, StateIndex state, float radians, const glm::vec3& wristGrip) const {
  CollisionState& cs = data.moving;
  const int frames = letGoFrames(kBakeFps, kJointStepSeconds);
  // The hand lets go of the knob where it held it and drops to hang; the door waits.
  cs.hinge_angles[0] = radians;
  updateSceneBoxes(world_, cs);
  for (int k = 1; k <= frames; ++k) {
    const float u = static_cast<float>(k) / static_cast<float>(frames);
    const float hold = 1.0f - ease(u);
    poseTowardHanging(state, ease(u), data.pose);
    if (hold > 0.0f) holdFrame(data.pose, cs, wristGrip, hold, radians, radians);
    updateBodyBoxes(world_, data.pose, cs);
    if (queryContacts(world_, cs, contactRules(DoorPhase::kHeld)).collision) return false;
  }
  // The door swings on, past the arm hanging (every body box an obstacle); its points move at
  // most its reach from the hinge per radian.
  const float open = doorOpenRadians();
  std::fill(data.box_speed.begin(), data.box_speed.end(), (open - radians) * hinge_reach_);
  const bool swing = sweptClear(
      [&](float t, float h) {
        cs.hinge_angles[0] = radians + (open - radians) * t;
        updateSceneBoxes(world_, cs);
        updateBodyBoxes(world_, data.pose, cs);
        growBodyBoxes(cs, data.box_speed, h);
        return !queryContacts(world_, cs, contactRules(DoorPhase::kOpen)).collision;
      },
      (open - radians) * hinge_reach_);
  if (!swing) return false;
  // The door open, the arm takes the pose the state records.
  for (int k = 1; k < frames; ++k) {
    poseTowardHanging(state, 1.0f - ease(static_cast<float>(k) / static_cast<float>(frames)), data.pose);
    updateBodyBoxes(world_, data.pose, data.after);
    if (queryContacts(world_, data.after, contactRules(DoorPhase::kOpen)).collision) return false;
  }
  return true;
}

bool DoorTask::frameClear(TaskData& data, float h, bool doorOpen, bool touchEnd) const {
  // The door closed, a move that ends touching the knob may meet the knob and its panel on the
  // way (the bake's swinging rules; a pulled door's: the forearm along the knob); any other
  // frame has every object an obstacle, the knob too.
  CollisionState& cs = doorOpen ? data.after : data.before;
  updateBodyBoxes(world_, data.pose, cs);
  growBodyBoxes(cs, data.box_speed, h);
  const DoorPhase phase = !doorOpen && touchEnd ? (pulled_ ? DoorPhase::kHeld : DoorPhase::kSwinging) : DoorPhase::kOpen;
  return !queryContacts(world_, cs, contactRules(phase)).collision;
}

Outcome DoorTask::evaluateEventPlay(TaskData& data, StateIndex state) const {
  if (!poseFor(state, data.pose)) return Outcome::kFree;
  if (pulled_) {
    // Held, nothing moves; but where the rest of the swing is clear at once, the hand lets go
    // of it where the touch left it, the door closed.
    const glm::vec3 touchGrip = data.pose.world[arm_.end].translation - knobPosition();
    const StateIndex held = space_.moved(state, doorDimension(), +1);
    if (memoisedState(*this, data, held, true) != Outcome::kRelease) return Outcome::kFree;
    return letGoClear(data, held, 0.0f, touchGrip) ? Outcome::kFree : Outcome::kCollision;
  }
  CollisionState& cs = data.moving;
  const float open = doorOpenRadians();
  // The body stands; the door's points move at most its reach from the hinge per radian.
  std::fill(data.box_speed.begin(), data.box_speed.end(), open * hinge_reach_);
  const bool clear = sweptClear(
      [&](float t, float h) {
        cs.hinge_angles[0] = open * t;
        updateSceneBoxes(world_, cs);
        updateBodyBoxes(world_, data.pose, cs);
        growBodyBoxes(cs, data.box_speed, h);
        return !queryContacts(world_, cs, contactRules(DoorPhase::kSwinging)).collision;
      },
      open * hinge_reach_);
  return clear ? Outcome::kFree : Outcome::kCollision;
}

}  // namespace kine::learn

namespace kine::learn {

EventStage DoorTask::eventStage(StateIndex state, bool door_open) const {
  if (!pulled_) return Task::eventStage(state, door_open);
  const int level = doorLevel(state);
  return level == 0 ? EventStage::kBefore : level == 1 ? EventStage::kHeld : EventStage::kAfter;
}

std::string DoorTask::eventWord(EventStage was, EventStage is, bool start) const {
  if (start || is == EventStage::kBefore) return "closed";
  if (pulled_ && is == EventStage::kHeld) return was == EventStage::kBefore ? "opens" : "held";
  if (pulled_) return was != EventStage::kAfter ? "swings open" : "open";
  return was == EventStage::kBefore ? "opens" : "open";
}

Task::EventWordRead DoorTask::readEventWord(EventStage was, const std::string& v, bool start) const {
  if (!pulled_ || start) return Task::readEventWord(was, v, start);
  // "opens" and "swings open" where the door's state changes, "closed", "held", "open" where it stays.
  const int level = was == EventStage::kBefore ? 0 : was == EventStage::kHeld ? 1 : 2;
  EventWordRead r;
  r.expected = level == 0 ? "\"closed\", \"opens\" or \"swings open\"" : level == 1 ? "\"held\" or \"swings open\"" : "\"open\"";
  r.note = ", the door pulled open";
  const int next = v == "closed" ? 0 : v == "opens" || v == "held" ? 1 : v == "swings open" || v == "open" ? 2 : -1;
  const bool changes = v == "opens" || v == "swings open";
  if (next < 0 || next < level || (next != level) != changes || (v == "opens" && level != 0)) return r;
  r.ok = true;
  r.stage = next == 0 ? EventStage::kBefore : next == 1 ? EventStage::kHeld : EventStage::kAfter;
  return r;
}

std::string DoorTask::stepNote(EventStage was, EventStage is) const {
  if (!pulled_) return Task::stepNote(was, is);
  // Pulled open: the touch takes hold of the door, a later move lets go of it.
  if (was == EventStage::kBefore && is == EventStage::kHeld) return " (takes hold of the door)";
  if (was != EventStage::kAfter && is == EventStage::kAfter) {
    return was == EventStage::kBefore ? " (door opens, let go of)" : " (lets go, the door swings open)";
  }
  return {};
}

std::string DoorTask::unsolvableHint() const {
  return pulled_ ? "The door swings toward the character: the hand must hold its knob from where the body is clear of its swing "
                   "(the paper's Biped pulls open a 0.9 m door with its knob at 1.1 m; docs/scene-file.md says why others fail)"
                 : "Try another --control, or a --scene with the knob within reach and the way through the door clear";
}

std::string DoorTask::reachReason(const DoorSceneOptions& scene) const {
  return learn::reachReason(skeleton_, options_, scene, knobPosition());
}

bool DoorTask::bakedFrameCollides(CollisionState& cs, const BakeContact& contact, const glm::vec3& /*object_offset*/,
                                  std::string& what) const {
  updateSceneBoxes(world_, cs);
  // A pulled door: the hand reaching for, holding or letting go of the knob, the forearm along it may rest on it.
  const DoorPhase phase = pulled_ && (contact.holding || contact.may_touch) ? DoorPhase::kHeld
                          : contact.may_touch                              ? DoorPhase::kSwinging
                                                                           : DoorPhase::kOpen;
  const ContactReport r = queryContacts(world_, cs, contactRules(phase));
  if (r.collision) what = describe(world_, r.first);
  return r.collision;
}

}  // namespace kine::learn
