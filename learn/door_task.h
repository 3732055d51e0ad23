// The paper's task: open the closed door and walk through it. The palm touching the knob
// while the door is closed unlatches it (the event); it swings away; passing the wall with the
// door open is the goal. The body control, the state space and the transitions are Task's.
#pragma once

#include <cstdint>
#include <string>

#include "kine/scene.h"
#include "learn/task.h"

namespace kine::learn {

using DoorTaskOptions = TaskOptions;

// Which contact rules hold: the door closed (the knob a sensor for the palm, which may rest
// on the panel while it senses the knob), the closed door during a walking step (the knob
// ignored, the palm may rest on the panel), the door swinging after the touch (the palm may
// stay on the knob and the panel) and the door open (everything an obstacle).
enum class DoorPhase { kClosed, kClosedSweep, kSwinging, kOpen };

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
  Outcome evaluateSweep(TaskData& data, StateIndex lower, bool door_open) const override;
  bool eventOnTouch() const override { return true; }
  void prepare(TaskData& data) const override;

  int knob() const { return knob_; }
  int door() const { return door_; }
  int doorDimension() const { return eventDimension(); }  // -1 when the door is external
  // World position of the knob with the door closed.
  glm::vec3 knobPosition() const;
  float doorOpenRadians() const;
  // The contact rules of a phase (kine/contact.h), and the sensor bit of the knob in them.
  const ContactRules& contactRules(DoorPhase phase) const { return rules_[static_cast<int>(phase)]; }
  std::uint64_t knobSensed() const { return knob_bit_; }

 private:
  void buildContactRules();

  int knob_ = -1;
  int door_ = -1;
  ContactRules rules_[4];
  std::uint64_t knob_bit_ = 0;
  float wall_far_z_ = 0.0f;
};

}  // namespace kine::learn
