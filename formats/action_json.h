// action.json, the learned action as a file ("format": "kine-action", "version": 2): what was
// learned (control, character, scene with the knob's world position, seed, options) and the
// actions in order, each with the pose it leads to (joint values, root, the event, grab: the
// object), written so that they read back to the same floats. No elapsed times, so the same
// inputs and seed give the same bytes. Documented field by field in docs/action-json.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "kine/biped.h"
#include "kine/scene.h"
#include "learn/door_scene.h"
#include "learn/door_task.h"
#include "learn/grab_task.h"
#include "learn/recorded.h"
#include "learn/trainer.h"

namespace kine::formats {

inline constexpr int kActionFormatVersion = 2;

// Degrees as action.json holds them to the float radians the bake uses (the writer picks the
// decimals this gives back exactly).
float radiansFromDegrees(double degrees);

struct ActionRecord {
  const learn::Task* task = nullptr;  // a DoorTask or a GrabTask
  const BipedOptions* character = nullptr;
  const learn::DoorSceneOptions* scene = nullptr;
  const learn::TrainingOptions* training = nullptr;
  const learn::TrainingResult* result = nullptr;
  int variant = 1;          // 1 for action.json, 2 for action-2.json, ...
  int shortest_length = -1; // the breadth-first optimum, when known
};

nlohmann::ordered_json actionToJson(const ActionRecord& record);

// An action.json read back: its options as written, the task they make (the model the bake
// needs: skeleton, scene, contact rules, the actions' timing) and the recorded poses.
// Version 2: the poses as the file has them, each within its joints' limits; nothing is
// re-simulated (learn::verifyRecorded does that, for kine inspect --verify), so an edited pose
// is baked as edited. Version 1 (rounded angles): the actions re-simulated by name, each
// recorded pose checked against the simulation, and the simulation's poses kept, so that a
// version-1 file exports to the same bytes as it always did.
struct LoadedAction {
  int version = kActionFormatVersion;
  BipedOptions character;
  learn::DoorSceneOptions scene;
  learn::TaskOptions task_options;
  std::unique_ptr<learn::Task> task;  // a DoorTask or a GrabTask (task_options.kind)
  learn::RecordedAction recorded;
  bool solved = false;
  std::uint64_t seed = 0;
};
// Throws InputError ("file:line:column: expected X, found Y") for anything that is not a
// kine-action version 1 or 2 file of this program's tasks (the door; grab, with "task":
// {"type": "grab"}).
LoadedAction readActionJson(const std::string& path);

}  // namespace kine::formats
