// The paper's next task: reach the cup on the table, close the hand on it and lift it by
// lift_m without a collision. The cup is the scene object named options.object (an obstacle
// of the scene file); the task gives it a mover. Closing the hand (the "grasp" action, the
// event) is allowed only while the grip (the palm's middle) is beside the cup, within
// grasp_margin_m of its sides and between its base and top; from then
// on the cup goes with the hand, upright, its centre in the palm (over the table it stands on,
// never below where it stood: it slides on the table until the hand rises), and must stay
// clear of the body and the scene. The goal: the cup held and raised by lift_m.
#pragma once

#include <string>

#include "kine/scene.h"
#include "learn/door_scene.h"
#include "learn/task.h"

namespace kine::learn {

// kReaching: the hand may touch the cup only where it may close on it; kTouching (the bake's
// frames of the move that brings the hand there): the hand may touch it; kHolding: it is held.
enum class GrabPhase { kReaching, kTouching, kHolding };

class GrabTask final : public Task {
 public:
  // Throws std::invalid_argument for options out of range, a skeleton without the arm chain,
  // a scene without the object (or one a hand cannot hold, or one of the door's own), or a
  // start inside an obstacle.
  GrabTask(const Skeleton& skeleton, const TaskOptions& options, const DoorSceneOptions& scene = {});

  TaskKind kind() const override { return TaskKind::kGrab; }
  std::string eventName() const override { return "hand closes on the " + options_.object; }
  Outcome evaluate(TaskData& data, StateIndex state, bool holding) const override;
  bool frameClear(TaskData& data, float h, bool holding, bool touch_end) const override;
  // The hand closing on the object in the touching `state`, the object sliding into it, as the
  // bake plays it (64 frames, each exact).
  Outcome evaluateEventPlay(TaskData& data, StateIndex state) const override;
  // How fast a held object's points move (per unit of a move's t, as Task::moveSpeeds gives
  // the body boxes' `box_speed`): as fast as the grip, a point fixed to the hand, at most
  // grip_speed_ times the hand box's bound; sqrt(2) times that sliding on its support.
  float carriedSpeed(const std::vector<float>& box_speed) const {
    return (support_ >= 0 ? 1.41422f : 1.0f) * grip_speed_ * box_speed[hand_box_];  // sliding on its support: sqrt(2) (carriedOffset)
  }
  // Curls the fingers of `pose` by `amount` (0 open, 1 closed on the object), FK after.
  void curlFingers(Pose& pose, float amount) const;
  bool eventOnTouch() const override { return false; }
  void prepare(TaskData& data) const override;
  const char* eventField() const override { return "hand"; }
  // "open", "closes", "holding".
  std::string eventWord(EventStage was, EventStage is, bool start) const override;
  std::string unsolvableHint() const override;
  int movedObject() const override { return object_; }
  // Reaching (the hand may touch the object only where it may close on it), touching (the
  // frames of the move that brings the hand there) or holding, the object at `object_offset`.
  bool bakedFrameCollides(CollisionState& cs, const BakeContact& contact, const glm::vec3& object_offset,
                          std::string& what) const override;

  int object() const { return object_; }
  int handBox() const { return hand_box_; }
  // Where the object stands (its box centre) before it is taken.
  glm::vec3 objectRest() const;
  // The grip, the middle of the palm, from world body boxes that are up to date.
  glm::vec3 grip(const CollisionState& state) const;
  // Whether the hand may close on the object: the grip beside it, within the margin of its
  // sides and between its base and top.
  bool canClose(const CollisionState& state) const;
  // The mover's offset for a held object, from world body boxes that are up to date.
  glm::vec3 carriedOffset(const CollisionState& state) const override;
  // Where the object's centre is in `state`: where it stands, or in the hand when held (poses
  // the body in data.pose and data.after).
  glm::vec3 objectAt(TaskData& data, StateIndex state, bool held) const override;
  const ContactRules& contactRules(GrabPhase phase) const { return rules_[static_cast<int>(phase)]; }
  std::uint64_t objectSensed() const { return object_bit_; }
  struct Contacts {
    bool collision = false;
    Contact first;         // a body box against a scene object, when body_hit
    bool body_hit = false;
    int object_hit = -1;   // else the scene object the held object hits
    bool sensed = false;   // the hand is where it may close on the object
    float lifted = 0.0f;   // how far the object is above where it stood
  };
  // With the body boxes of `state` up to date: places the object (held or where it stands)
  // and queries the phase's rules, the held object against the rest of the scene included.
  // `offset`, if given, places a held object instead of the hand (the bake's object sliding
  // into the hand). `grow`: metres the held object grows by on every side (the most the grip
  // moves within the interval a frame of a move covers). Does not allocate.
  Contacts contacts(CollisionState& state, GrabPhase phase, const glm::vec3* offset = nullptr, float grow = 0.0f) const;
  // "Bip01 R Forearm / table" or "cup / wall left".
  std::string describe(const Contacts& contacts) const;

 private:
  int object_ = -1;
  int hand_box_ = -1;
  float grip_speed_ = 1.0f;   // the grip's speed bound over the hand box's (frameClear)
  int support_ = -1;          // the object it stands on (a table), or -1
  float support_top_ = 0.0f;  // the height of its base
  float carry_radius_ = 0.0f;  // how far the object reaches across from its centre
  ContactRules rules_[3];
  std::uint64_t object_bit_ = 0;
  std::vector<int> fingers_;     // the one-DOF flexion joints below the hand: they curl when it closes
  std::vector<float> curl_;      // how far each curls, closed (radians)
};

}  // namespace kine::learn
