// action.json, the learned action as a file ("format": "kine-action", "version": 2): what was
// learned (control, character, scene with the knob's world position, seed, options) and the
// actions in order, each with the pose it leads to (joint values, root, the event, grab: the
// object), written so that they read back to the same floats. No elapsed times, so the same
// inputs and seed give the same bytes. Documented field by field in docs/action-json.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kine/biped.h"
#include "kine/scene.h"
#include "learn/door_scene.h"
#include "learn/exploration.h"
#include "learn/task.h"
#include "learn/recorded.h"
#include "learn/trainer.h"

namespace kine::formats {

inline constexpr int kActionFormatVersion = 2;

// Degrees as action.json holds them to the float radians the bake uses (the writer picks the
// decimals this gives back exactly).
float radiansFromDegrees(double degrees);

// How it was learned ("learning" and "seed"): the training options as the trainer resolved them.
struct ActionLearning {
  std::uint64_t seed = 1;
  float gamma = 0.95f;
  float alpha = 1.0f;
  learn::EpsilonGreedy exploration;
  int max_epochs = 20000;
  int step_cap = 200;
  int random_start_epochs = 0;  // resolved: never -1
  int stable_epochs = 20;
};

// What the learning found ("stats"); -1 where the file has null.
struct ActionStats {
  learn::StateIndex states = 0;
  int actions_per_state = 0;
  int epochs_to_solution = -1;  // -1 unless solved
  int epochs_run = 0;
  int solution_length = -1;     // -1 unless solved
  int shortest_possible = -1;   // the breadth-first optimum, when known
  std::size_t states_visited = 0;
};

// An action.json as a plain value: what was learned on (the task's options, the character, the
// scene and where its knob and hinge are), how, what it found, and the recorded poses with the
// names and event words the file gives them. The writer serialises it; the reader returns it.
// No task inside: tools/ makes the task from `options` (learn::makeTask) to bake the poses.
struct ActionFile {
  int version = kActionFormatVersion;
  // Version 1 (angles rounded): the recorded poses are the file's; the caller re-simulates the
  // actions on the task and checks them against the file (tools/action_file.h), and bakes the
  // simulation's poses, so that a version-1 file exports to the same bytes as it always did.
  bool resimulate = false;
  learn::TaskOptions options;  // as the task has them (walk_positions: the route's length)
  BipedOptions character;
  learn::DoorSceneOptions scene;
  glm::vec3 knob{0.0f};         // the knob's world position (the scene's, checked on reading)
  glm::vec3 hinge_pivot{0.0f};  // the door's hinge
  glm::vec3 hinge_axis{0.0f, 1.0f, 0.0f};
  ActionLearning learning;
  ActionStats stats;
  int variant = 1;  // 1 for action.json, 2 for action-2.json, ...
  bool solved = false;
  learn::RecordedAction recorded;
  std::vector<std::string> action_names;  // per recorded action, the task's name for it
  std::string event_field;                // "door", "hand"
  std::vector<std::string> event_words;   // per recorded pose (the start first): "closed", "opens", ...
};

// The value of a learned result on `task`: the poses from learn::recordSolution, the names and
// event words from the task. `training` with its seed; `shortest_length` -1 when unknown.
ActionFile actionFileOf(const learn::Task& task, const BipedOptions& character, const learn::DoorSceneOptions& scene,
                        const learn::TrainingOptions& training, const learn::TrainingResult& result, int variant = 1,
                        int shortest_length = -1);

nlohmann::ordered_json actionToJson(const ActionFile& file);

// Throws InputError ("file:line:column: expected X, found Y") for anything that is not a
// kine-action version 1 or 2 file of this program's tasks (the door; grab, with "task":
// {"type": "grab"}). The options are checked by making the task they describe (the actions'
// names, the event's words, the knob where the scene puts it); version 2's poses are read as
// the file has them, each within its joints' limits; nothing is re-simulated (learn::verifyRecorded
// does that, for kine inspect --verify), so an edited pose is baked as edited.
ActionFile readActionFile(const std::string& path);

// Version 1, re-simulated: `simulated` is the task's replay of the file's actions
// (learn::replayActions); each recorded pose of the file is checked against it (InputError
// at the value that differs, or at the action that is not a legal move), and file.recorded
// becomes the simulation's poses. `task` is the one file.options make.
void checkVersion1(const std::string& path, const learn::Task& task, const learn::Replay& simulated, ActionFile& file);

}  // namespace kine::formats
