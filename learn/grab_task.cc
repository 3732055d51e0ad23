#include "learn/grab_task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "learn/perform.h"

namespace kine::learn {

namespace {
// The scene of the room with the object to take given a mover.
Scene grabScene(const DoorSceneOptions& options, const TaskOptions& task) {
  const std::string& objectName = task.object;
  if (objectName.empty()) throw std::invalid_argument("--object: expected the name of a scene obstacle to take, got an empty name");
  if (options.goal) {
    throw std::invalid_argument("scene goal: expected none for the grab task, whose goal is the lift (--lift); a goal region is the door task's");
  }
  Scene scene = makeDoorScene(options);
  const int object = scene.findObject(objectName);
  // The obstacles come last, after the door's objects and the walls.
  const int firstUser = static_cast<int>(scene.objects.size() - options.obstacles.size());
  if (object < 0 || object < firstUser) {
    std::string names;
    for (std::size_t o = firstUser; o < scene.objects.size(); ++o) names += (names.empty() ? "" : ", ") + scene.objects[o].name;
    throw std::invalid_argument("grab task: expected an obstacle named '" + objectName + "' in the scene to take, found " +
                                (names.empty() ? std::string("no obstacles") : "only " + names) +
                                " (add it to the scene's obstacles, or name another with --object)");
  }
  const Obb& box = scene.objects[object].box;
  const float across = 2.0f * std::max({box.half_extents.x, box.half_extents.y, box.half_extents.z});
  if (across > 0.3f) {
    throw std::invalid_argument("grab task: '" + objectName + "' is " + std::to_string(across) +
                                " m across; expected an object a hand can hold, at most 0.3 m");
  }
  // Closing the hand moves the object by up to half its height and the margin upward
  // (canClose): a lift must be more than that, so that the arm does some of it.
  const float jump = std::fabs(box.axes[0].y) * box.half_extents.x + std::fabs(box.axes[1].y) * box.half_extents.y +
                     std::fabs(box.axes[2].y) * box.half_extents.z + task.grasp_margin_m;
  if (!(task.lift_m > jump + 0.01f)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "--lift: expected more than %.2f m for '%s' (closing the hand alone may raise it %.2f m: half its height and the grasp margin), got %.2f m",
                  jump + 0.01f, objectName.c_str(), jump, task.lift_m);
    throw std::invalid_argument(buf);
  }
  scene.objects[object].mover = static_cast<int>(scene.movers.size());
  scene.movers.push_back({objectName + " carrier"});
  return scene;
}

constexpr float kRestingContact = 0.002f;

// The joint a body box rides on, from the box in the world and in the joint's frame.
glm::vec3 wristOf(const Obb& world, const Obb& local) {
  const glm::mat3 r = world.axes * glm::transpose(local.axes);
  return world.center - r * local.center;
}  // the object stands on the table: touching is not hitting
}  // namespace

GrabTask::GrabTask(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& sceneOptions)
    : Task(skeleton, options, grabScene(sceneOptions, options), sceneOptions.max_open_degrees) {
  const TaskOptions& o = options_;
  if (o.both_arms) throw std::invalid_argument("both_arms (--arm both): expected the door task, got grab (the grab task closes one hand)");
  object_ = world_.scene().findObject(o.object);
  hand_box_ = world_.bodyBoxOf(arm_.end);
  if (hand_box_ >= 0) {
    // The grip is 1.5 times as far from the wrist as the hand box's centre; a joint above
    // turning moves it at most (along + 1.5 c) per radian, where the box's bound has
    // (along + c + its half diagonal): the ratio, at least 1, bounds the grip by the box.
    const Obb& local = world_.bodyBoxes()[hand_box_].local;
    const float c = glm::length(local.center), half = glm::length(local.half_extents);
    grip_speed_ = std::max(1.0f, 1.5f * c / std::max(c + half, 1e-6f));
  }
  // The fingers that curl when the hand closes (as the bake curls them): up to 50 degrees.
  for (int j = 0; j < skeleton_.jointCount(); ++j) {
    bool below = false;
    for (int p = skeleton_.parent(j); p >= 0 && !below; p = skeleton_.parent(p)) below = p == arm_.end;
    if (!below || skeleton_.dofs(j).size() != 1 || skeleton_.dofs(j)[0].name != "flexion") continue;
    fingers_.push_back(j);
    curl_.push_back(std::min(skeleton_.dofs(j)[0].max_radians, 50.0f * 3.14159265358979f / 180.0f));
  }
  if (hand_box_ < 0) throw std::invalid_argument("grab task: expected a collision box on the hand '" + skeleton_.name(arm_.end) + "'");
  // What the object stands on: the object under the middle of its base.
  {
    const Obb& box = world_.scene().objects[object_].box;
    glm::vec3 base = box.center;
    for (int i = 0; i < 3; ++i) base.y -= std::fabs(box.axes[i].y) * box.half_extents[i];
    support_top_ = base.y;
    for (std::size_t o = 0; o < world_.scene().objects.size(); ++o) {
      if (static_cast<int>(o) != object_ && world_.scene().objects[o].hinge < 0 &&
          contains(world_.scene().objects[o].box, base - glm::vec3(0.0f, 1e-3f, 0.0f), 2e-3f)) {
        support_ = static_cast<int>(o);
        break;
      }
    }
    // How far the object reaches across, from its centre (upright, as it is carried).
    float ex = 0.0f, ez = 0.0f;
    for (int i = 0; i < 3; ++i) ex += std::fabs(box.axes[i].x) * box.half_extents[i], ez += std::fabs(box.axes[i].z) * box.half_extents[i];
    carry_radius_ = std::sqrt(ex * ex + ez * ez);
  }

  // Reaching: the object is a thing to grasp, sensing the hand's box within the margin; the
  // hand and fingers may touch it while they do. Holding: it is an obstacle the hand may
  // touch, and it must keep clear of everything else (contacts()).
  for (ContactRules& r : rules_) r = obstacleRules(world_);
  ObjectRule& reach = rules_[static_cast<int>(GrabPhase::kReaching)].objects[object_];
  reach.role = ContactRole::kGrasp;
  reach.sensing.assign(world_.bodyBoxes().size(), 0);
  reach.sensing[hand_box_] = 1;
  reach.bodies = palm_box_;
  reach.margin = o.grasp_margin_m;
  // Held, the object sits in the palm against the wrist: the forearm may touch it too.
  std::vector<unsigned char> holders = palm_box_;
  if (world_.bodyBoxOf(arm_.middle) >= 0) holders[world_.bodyBoxOf(arm_.middle)] = 1;
  rules_[static_cast<int>(GrabPhase::kHolding)].objects[object_].bodies = holders;
  rules_[static_cast<int>(GrabPhase::kTouching)].objects[object_].bodies = palm_box_;
  for (const ContactRules& r : rules_) validate(world_, r);
  object_bit_ = std::uint64_t{1} << sensorBit(rules_[static_cast<int>(GrabPhase::kReaching)], object_);

  // The route: the positions behind the start, the start, and enough ahead to come within an
  // arm of the object (at least 3).
  if (o.walk_ahead == 0) {
    const float gap = objectRest().z - root_start_.z - 0.35f;
    const int steps = gap > 0.0f ? static_cast<int>(std::ceil(gap / o.walk_step_m)) + 1 : 0;
    options_.walk_ahead = std::max(3, steps);
    if (options.walk_positions == 0) options_.walk_positions += options_.walk_ahead - 3;
  }
  if (o.walk_positions > 64) {
    throw std::invalid_argument("scene obstacle '" + o.object + "': too far ahead to take (" + std::to_string(o.walk_positions) +
                                " walking positions needed, at most 64): bring it nearer or take longer steps");
  }
  if (o.walk_ahead >= o.walk_positions) {
    throw std::invalid_argument("walk_ahead: expected fewer than the " + std::to_string(o.walk_positions) + " walking positions, got " +
                                std::to_string(o.walk_ahead));
  }
  const int W = o.walk_positions;
  buildSpace(W, W - 1 - o.walk_ahead, "holding", "grasp");
  checkStartClear(rules_[static_cast<int>(GrabPhase::kReaching)], "scene", static_cast<int>(world_.scene().objects.size() - sceneOptions.obstacles.size()));
}

glm::vec3 GrabTask::objectRest() const { return world_.scene().objects[object_].box.center; }

glm::vec3 GrabTask::grip(const CollisionState& state) const {
  // The hand's box centre, half as far again from the wrist (the palm's middle, where a cup
  // sits clear of the wrist).
  const Obb& hand = state.body[hand_box_];
  return hand.center + 0.5f * (hand.center - wristOf(hand, world_.bodyBoxes()[hand_box_].local));
}

bool GrabTask::canClose(const CollisionState& state) const {
  // The grip beside the object or over it: within the margin of its sides, between its base
  // and the margin above its top, so that closing the hand moves it by at most that much.
  const Obb& box = world_.scene().objects[object_].box;
  const glm::vec3 d = glm::transpose(box.axes) * (grip(state) - box.center);
  const float m = options_.grasp_margin_m;
  return std::fabs(d.x) <= box.half_extents.x + m && std::fabs(d.z) <= box.half_extents.z + m && d.y >= -box.half_extents.y &&
         d.y <= box.half_extents.y + m;
}

glm::vec3 GrabTask::carriedOffset(const CollisionState& state) const {
  const glm::vec3 grip = this->grip(state);
  glm::vec3 offset = grip - objectRest();
  if (support_ >= 0) {
    // Over what it stood on, and as long as it still overlaps it (the grip within the object's
    // reach across of the top's edge), the object slides on it: never lower than where it
    // stood. Past that it comes down as far as the grip is beyond (at 45 degrees), so that it
    // follows the grip without a jump: no faster than sqrt(2) times the grip (carriedSpeed).
    const Obb& top = world_.scene().objects[support_].box;
    const glm::vec3 local = glm::transpose(top.axes) * (grip - top.center);
    int up = 0;
    for (int i = 1; i < 3; ++i) up = std::fabs(top.axes[i].y) > std::fabs(top.axes[up].y) ? i : up;
    float beyond = 0.0f;
    for (int i = 0; i < 3; ++i) {
      if (i == up) continue;
      const float e = std::max(0.0f, std::fabs(local[i]) - (top.half_extents[i] + carry_radius_));
      beyond += e * e;
    }
    offset.y = std::max(offset.y, -std::sqrt(beyond));
  }
  return offset;
}

glm::vec3 GrabTask::objectAt(TaskData& data, StateIndex state, bool held) const {
  if (!held) return objectRest();
  poseFor(state, data.pose);
  updateBodyBoxes(world_, data.pose, data.after);
  return objectRest() + carriedOffset(data.after);
}

void GrabTask::prepare(TaskData&) const {}

GrabTask::Contacts GrabTask::contacts(CollisionState& cs, GrabPhase phase, const glm::vec3* offset, float grow) const {
  const Scene& scene = world_.scene();
  if (phase == GrabPhase::kHolding) {
    cs.mover_offsets[0] = offset ? *offset : carriedOffset(cs);
    cs.scene[object_] = worldBox(scene, object_, cs.hinge_angles, cs.mover_offsets);
    cs.scene[object_].half_extents += glm::vec3(grow);
  } else {
    cs.mover_offsets[0] = glm::vec3(0.0f);
    cs.scene[object_] = scene.objects[object_].box;
  }
  Contacts c;
  c.lifted = cs.mover_offsets[0].y;
  const ContactReport r = queryContacts(world_, cs, contactRules(phase));
  c.sensed = (r.sensed & object_bit_) != 0 && phase == GrabPhase::kReaching && canClose(cs);
  if (r.collision) {
    c.collision = c.body_hit = true;
    c.first = r.first;
    return c;
  }
  if (phase == GrabPhase::kHolding) {
    Obb held = cs.scene[object_];
    held.half_extents = glm::max(held.half_extents - glm::vec3(kRestingContact), glm::vec3(0.0f));
    for (std::size_t o = 0; o < cs.scene.size(); ++o) {
      if (static_cast<int>(o) != object_ && cs.scene_enabled[o] && overlaps(held, cs.scene[o])) {
        c.collision = true;
        c.object_hit = static_cast<int>(o);
        return c;
      }
    }
  }
  return c;
}

std::string GrabTask::describe(const Contacts& c) const {
  if (!c.collision) return {};
  if (c.body_hit) return kine::describe(world_, c.first);
  return options_.object + " / " + world_.scene().objects[c.object_hit].name;
}

Outcome GrabTask::evaluate(TaskData& data, StateIndex state, bool holding) const {
  if (space_.forbidden(state)) return Outcome::kForbidden;
  if (!poseFor(state, data.pose)) return Outcome::kForbidden;
  CollisionState& cs = holding ? data.after : data.before;
  if (holding) curlFingers(data.pose, 1.0f);  // the hand closed on the object, as the bake has it
  updateBodyBoxes(world_, data.pose, cs);
  const Contacts c = contacts(cs, holding ? GrabPhase::kHolding : GrabPhase::kReaching);
  if (c.collision) return Outcome::kCollision;
  if (holding) return c.lifted >= options_.lift_m - 1e-4f ? Outcome::kGoal : Outcome::kFree;
  return c.sensed ? Outcome::kTouch : Outcome::kFree;
}

void GrabTask::curlFingers(Pose& pose, float amount) const {
  if (fingers_.empty()) return;
  for (std::size_t k = 0; k < fingers_.size(); ++k) {
    const float a = amount * curl_[k];
    pose.local_rotations[fingers_[k]] = dofRotation(skeleton_, fingers_[k], std::span<const float>(&a, 1));
  }
  forwardKinematics(skeleton_, pose);
}

Outcome GrabTask::evaluateEventPlay(TaskData& data, StateIndex state) const {
  if (!poseFor(state, data.pose)) return Outcome::kFree;
  CollisionState& cs = data.after;
  updateBodyBoxes(world_, data.pose, cs);
  const glm::vec3 carryFrom = carriedOffset(cs);  // where the hand closes, open
  for (int k = 1; k <= 64; ++k) {
    const float u = static_cast<float>(k) / 64.0f;
    curlFingers(data.pose, ease(u));
    updateBodyBoxes(world_, data.pose, cs);
    const glm::vec3 offset = k < 64 ? carryFrom * ease(u) : carriedOffset(cs);
    if (contacts(cs, GrabPhase::kHolding, &offset).collision) return Outcome::kCollision;
  }
  return Outcome::kFree;
}

bool GrabTask::frameClear(TaskData& data, float h, bool holding, bool touchEnd) const {
  // Reaching, the hand may touch the cup only where it may close on it; on the move that ends
  // there it may touch it on the way; held, the cup goes with the hand: upright, carried by the
  // grip (a point fixed to the hand) or sliding on the table, so its points move no farther
  // than the grip within the interval, and it grows by as much.
  CollisionState& cs = holding ? data.after : data.before;
  if (holding) curlFingers(data.pose, 1.0f);  // the hand closed on the object
  updateBodyBoxes(world_, data.pose, cs);
  growBodyBoxes(cs, data.box_speed, h);
  const float grow = holding && h > 0.0f ? h * carriedSpeed(data.box_speed) : 0.0f;
  return !contacts(cs, holding ? GrabPhase::kHolding : touchEnd ? GrabPhase::kTouching : GrabPhase::kReaching, nullptr, grow).collision;
}

}  // namespace kine::learn

namespace kine::learn {

std::string GrabTask::eventWord(EventStage was, EventStage is, bool start) const {
  if (start || is == EventStage::kBefore) return "open";
  return was == EventStage::kBefore ? "closes" : "holding";
}

std::string GrabTask::unsolvableHint() const {
  return "Try another --control, or a --scene with the " + options_.object + " within reach and room above it to lift it";
}

bool GrabTask::bakedFrameCollides(CollisionState& cs, const BakeContact& contact, const glm::vec3& object_offset, std::string& what) const {
  updateSceneBoxes(world_, cs);
  // Reaching, the hand may touch the object where it then closes on it: the frames of the move
  // that brings it there (kTouching).
  const GrabPhase phase = contact.holding ? GrabPhase::kHolding : contact.may_touch ? GrabPhase::kTouching : GrabPhase::kReaching;
  const Contacts c = contacts(cs, phase, &object_offset);
  if (c.collision) what = describe(c);
  return c.collision;
}

}  // namespace kine::learn
