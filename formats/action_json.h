// action.json, the learned action as a file ("format": "kine-action", "version": 1): what was
// learned (control, character, scene with the knob's world position, seed, options) and the
// actions in order, each with the joint values it leads to. No elapsed times, so the same
// inputs and seed give the same bytes. Documented field by field in docs/action-json.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "kine/biped.h"
#include "kine/scene.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"
#include "learn/trainer.h"

namespace kine::formats {

inline constexpr int kActionFormatVersion = 1;

struct ActionRecord {
  const learn::Task* task = nullptr;  // a DoorTask or a GrabTask
  const BipedOptions* character = nullptr;
  const DoorSceneOptions* scene = nullptr;
  const learn::TrainingOptions* training = nullptr;
  const learn::TrainingResult* result = nullptr;
  int variant = 1;          // 1 for action.json, 2 for action-2.json, ...
  int shortest_length = -1; // the breadth-first optimum, when known
};

nlohmann::ordered_json actionToJson(const ActionRecord& record);

// An action.json read back: the task rebuilt from its options and the solution re-simulated
// from its action names (each recorded pose is checked against the simulation).
struct LoadedAction {
  BipedOptions character;
  DoorSceneOptions scene;
  learn::TaskOptions task_options;
  std::unique_ptr<learn::Task> task;  // a DoorTask or a GrabTask (task_options.kind)
  learn::Solution solution;
  bool solved = false;
  std::uint64_t seed = 0;
};
// Throws InputError ("file:line:column: expected X, found Y") for anything that is not a
// kine-action version 1 file of this program's tasks (the door; grab, with "task": {"type": "grab"}).
LoadedAction readActionJson(const std::string& path);

}  // namespace kine::formats
