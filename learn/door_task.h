// The paper's task: open the closed door and walk through it. The palm touching the knob
// while the door is closed unlatches it (the event); it swings away; passing the wall with the
// door open is the goal. The body control, the state space and the transitions are Task's.
//
// A door that swings toward the character (the scene's swing_toward) is pulled open. Its
// state is a dimension of three values: closed, held, open (the door model is always markov).
// The palm touching the knob unlatches the door and takes hold of it. While held, the door
// stands at the angle that brings the knob nearest the hand (stepping back pulls it), and the
// arm holds the knob by two-bone IK: a held state is forbidden where the knob is out of reach,
// and collides where the body (the holding hand excepted) meets the door or anything else. Once
// the rest of the swing, from that angle to open_degrees, is clear of the body, the hand lets
// go and the door swings open: the character has to step back, pulling, before it can pass.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kine/fk.h"
#include "kine/scene.h"
#include "learn/door_scene.h"
#include "learn/task.h"

namespace kine::learn {

using DoorTaskOptions = TaskOptions;

// Which contact rules hold: the door closed (the knob a sensor for the palm, which may rest
// on the panel while it senses the knob), the closed door during a walking step (the knob
// ignored, the palm may rest on the panel), the door swinging after the touch (the palm may
// stay on the knob and the panel), the door open (everything an obstacle), and a pulled door
// held (the hand holds the knob: the hand and the forearm may rest on the knob and the panel).
enum class DoorPhase { kClosed, kClosedSweep, kSwinging, kOpen, kHeld };

// The task's options checked against the scene's (open_degrees within max_open_degrees).
void validate(const DoorTaskOptions& options, const DoorSceneOptions& scene);

class DoorTask final : public Task {
 public:
  // Throws std::invalid_argument for options out of range or a skeleton without the arm
  // chain (root_name + " R UpperArm" ...).
  DoorTask(const Skeleton& skeleton, const DoorTaskOptions& options, const DoorSceneOptions& scene = {});

  TaskKind kind() const override { return TaskKind::kDoor; }
  std::string eventName() const override { return "door opens"; }
  Outcome evaluate(TaskData& data, StateIndex state, bool door_open) const override;
  bool frameClear(TaskData& data, float h, bool door_open, bool touch_end) const override;
  // The door swinging open from the touch, the body standing in the touching pose (a pulled door
  // held: nothing moves, but where the touch lets go of it at once, as letGoClear plays it).
  Outcome evaluateEventPlay(TaskData& data, StateIndex state) const override;
  // A pulled door held: the door follows the hand. The move's frames as the bake plays them at
  // its default timing (learn/perform.h), the hand holding the knob by IK and the door where it
  // pulls it; the first held move blends the wrist from where the touch left it (the state is
  // then checked both ways: entered by the touch or by another held move). A move into a state
  // that lets go (kRelease) adds the letting go (letGoClear).
  bool playsOwnMove(StateIndex from, StateIndex to) const override;
  Outcome evaluateOwnMove(TaskData& data, StateIndex from, StateIndex to, int action) const override;
  bool eventOnTouch() const override { return true; }
  void prepare(TaskData& data) const override;

  // Pulled: closed, held, open (the door's level); otherwise closed or open.
  EventStage eventStage(StateIndex state, bool door_open) const override;
  const char* eventField() const override { return "door"; }
  // "closed", "opens", "open"; pulled: "opens" (unlatched and taken hold of), "held", "swings
  // open" (let go of), "open".
  std::string eventWord(EventStage was, EventStage is, bool start) const override;
  EventWordRead readEventWord(EventStage was, const std::string& word, bool start) const override;
  std::string stepNote(EventStage was, EventStage is) const override;
  std::string unsolvableHint() const override;
  std::string reachReason(const DoorSceneOptions& scene) const override;
  bool eventHeld() const override { return pulled_; }
  int eventHinge() const override { return 0; }
  float eventHingeRadians() const override { return doorOpenRadians(); }
  glm::vec3 heldPoint() const override { return knobPosition(); }
  glm::vec3 heldGrip() const override { return grip_; }
  // The door closed (the knob a sensor), swinging (the hand may stay on the knob), held (a
  // pulled door: the hand and the forearm may rest on it) or open.
  bool bakedFrameCollides(CollisionState& cs, const BakeContact& contact, const glm::vec3& object_offset,
                          std::string& what) const override;

  int knob() const { return knob_; }
  int door() const { return door_; }
  int doorDimension() const { return eventDimension(); }  // -1 when the door is external
  // World position of the knob with the door closed.
  glm::vec3 knobPosition() const;
  float doorOpenRadians() const;
  // The door swings toward the character and is pulled open (three door states).
  bool pulled() const { return pulled_; }
  // The door's state in `state`: 0 closed, then (pulled) 1 held and 2 open, or 1 open.
  int doorLevel(StateIndex state) const;
  // Held (pulled doors): `pose` (FK up to date) with the acting arm moved by two-bone IK to hold
  // the knob, and the door's angle, the one that brings the knob nearest the hand of `pose`
  // (0 to open_degrees). Returns false when the knob there is out of the arm's reach. No
  // allocation.
  bool holdDoor(Pose& pose, float& radians) const;
  // The door's angle held by the wrist of `pose` (FK up to date): its angle about the hinge
  // from where the wrist holds the closed door's knob (`grip`, default the fixed grip), 0 to
  // open_degrees. holdDoorAt(pose, a) then heldAngle(pose) gives a back.
  float heldAngle(const Pose& pose, const glm::vec3* grip = nullptr) const;
  // The same with the door at `radians`: the arm moved to hold its knob there; with `reach` below
  // 1, the wrist only that part of the way from where `pose` has it (taking hold, letting go).
  // `grip`: where the wrist holds the knob, from the knob's centre with the door closed (default:
  // a fixed grip in front of it); the bake takes the one the touch ended in.
  bool holdDoorAt(Pose& pose, float radians, float reach = 1.0f, const glm::vec3* grip = nullptr) const;
  // The fixed grip: the wrist's place from the knob's centre, the door closed.
  const glm::vec3& grip() const { return grip_; }
  // Held: whether the door can swing from `radians` to open_degrees without meeting the body
  // standing at `root` with the arm let go, hanging (`pose` and `cs` are scratch).
  bool swingClear(Pose& pose, CollisionState& cs, const glm::vec3& root, float radians) const;
  // One frame of the door held, as the bake plays it: `pose` (FK up to date) with the arm moved
  // `hold` of the way (1 fully; less: letting go) to hold the knob with the wrist at `grip`
  // from the knob's centre. The door stands at `fixed` radians when that is >= 0; otherwise
  // where the hand pulls it (heldAngle), but opening past `previous` only as far as it clears
  // the body but the holding arm (a foot still planted where it swings; by bisection). Returns
  // the door's angle. `cs`: scratch (its body boxes may be overwritten). No allocation.
  float holdFrame(Pose& pose, CollisionState& cs, const glm::vec3& grip, float hold, float previous, float fixed = -1.0f) const override;
  // A pulled door held at `radians` by the wrist at `grip`, let go of in `state` (whose root and
  // arm the bake plays) as the bake plays it at its default timing: the arm dropping from the
  // knob to hang, the door swinging on to open_degrees past it, the arm taking the state's pose
  // again. Whether every frame is clear (the door's swing by conservative advancement).
  bool letGoClear(TaskData& data, StateIndex state, float radians, const glm::vec3& grip) const;
  // Whether the door and its knob at `radians` meet none of the body boxes of `cs` (up to
  // date), but those flagged in `except` (one flag per body box; null: none excepted).
  bool doorClearOf(const CollisionState& cs, float radians, const std::vector<unsigned char>* except = nullptr) const;
  // The contact rules of a phase (kine/contact.h), and the sensor bit of the knob in them.
  const ContactRules& contactRules(DoorPhase phase) const { return rules_[static_cast<int>(phase)]; }
  std::uint64_t knobSensed() const { return knob_bit_; }

 private:
  void buildContactRules();

  int knob_ = -1;
  int door_ = -1;
  ContactRules rules_[5];
  std::uint64_t knob_bit_ = 0;
  float wall_far_z_ = 0.0f;
  float hinge_reach_ = 0.0f;  // the farthest point of the door and its knob from the hinge's axis
  bool pulled_ = false;
  glm::vec3 grip_{0.0f};  // pulled: the hand joint's place relative to the knob's centre, closed
  std::vector<unsigned char> holding_arm_;  // the holding arm's boxes (upper arm and below): they go with the knob
};

}  // namespace kine::learn
