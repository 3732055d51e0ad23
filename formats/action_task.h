// An action.json made ready to bake: the file as a value (formats/action_json.h) and the task
// its options make (learn::makeTask: the skeleton, the scene, the contact rules and the timing
// the bake needs). A version-1 file is re-simulated here, on that task (learn::replayActions,
// checked against the file by checkVersion1), so its poses are the simulation's. Every command
// that reads an action, and formats::readMotion, load it through loadAction.
#pragma once

#include <memory>
#include <string>

#include "formats/action_json.h"
#include "learn/task.h"

namespace kine::formats {

struct LoadedAction {
  ActionFile file;
  std::unique_ptr<learn::Task> task;  // made from file.options
};

// Throws InputError as readActionFile (and, version 1, checkVersion1) does.
LoadedAction loadAction(const std::string& path);

}  // namespace kine::formats
